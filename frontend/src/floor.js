// The floor: its colour, 10 cm and 1 m grid lines (anti-aliased with screen-space derivatives,
// faded where cells get smaller than a few pixels), darkened where the sun's shadow falls, and
// fog. Built on ShadowMaterial, which samples the shadow map and nothing else: the floor covers
// most of the view, and a fully lit material there costs a software renderer (SwiftShader,
// headless Chromium) about three times the rest of the scene.

import * as THREE from 'three';

function gridFloorMaterial(uniforms) {
  const material = new THREE.ShadowMaterial({ transparent: false, opacity: 1 });
  material.onBeforeCompile = (shader) => {
    Object.assign(shader.uniforms, uniforms);
    shader.vertexShader = shader.vertexShader
      .replace('#include <common>', '#include <common>\nvarying vec3 vGridPos;')
      .replace('#include <begin_vertex>', '#include <begin_vertex>\nvGridPos = (modelMatrix * vec4(transformed, 1.0)).xyz;');
    shader.fragmentShader = shader.fragmentShader
      .replace('#include <common>', `#include <common>
        varying vec3 vGridPos;
        uniform float uGridOpacity;
        uniform vec3 uFloor;
        uniform vec3 uGridMinor;
        uniform vec3 uGridMajor;
        float gridLine(vec2 p, float spacing) {
          vec2 q = p / spacing;
          vec2 w = fwidth(q);
          vec2 g = abs(fract(q - 0.5) - 0.5) / max(w, vec2(1e-4));
          return (1.0 - min(min(g.x, g.y), 1.0)) * (1.0 - smoothstep(0.12, 0.4, max(w.x, w.y)));
        }`)
      // One hardware-filtered lookup of the sun's shadow map (2 x 2 PCF) instead of three's five
      // rotated ones: soft enough on a floor, and a fifth of the work where it matters most.
      .replace('#include <shadowmask_pars_fragment>', `#include <shadowmask_pars_fragment>
        float floorShadow() {
          #if NUM_DIR_LIGHT_SHADOWS > 0 && defined( USE_SHADOWMAP ) && defined( SHADOWMAP_TYPE_PCF )
            vec4 c = vDirectionalShadowCoord[ 0 ];
            c.xyz /= c.w;
            c.z += directionalLightShadows[ 0 ].shadowBias;
            if ( c.x < 0.0 || c.x > 1.0 || c.y < 0.0 || c.y > 1.0 || c.z > 1.0 ) return 1.0;
            return mix( 1.0, texture( directionalShadowMap[ 0 ], c.xyz ), directionalLightShadows[ 0 ].shadowIntensity );
          #else
            return getShadowMask();
          #endif
        }`)
      .replace('gl_FragColor = vec4( color, opacity * ( 1.0 - getShadowMask() ) );', `
        vec3 floorColor = mix(uFloor, uGridMinor, uGridOpacity * gridLine(vGridPos.xz, 0.1));
        floorColor = mix(floorColor, uGridMajor, uGridOpacity * gridLine(vGridPos.xz, 1.0));
        gl_FragColor = vec4(floorColor * mix(1.0, 0.4, 1.0 - floorShadow()), 1.0);`);
  };
  return material;
}

// The ground group (moved down when a motion goes below y = 0) with its floor; setGrid(on).
export function createGround(scene) {
  // The grid is drawn by the floor's own shader rather than with GridHelper lines: lines that
  // pass behind the camera vanish in some software renderers (SwiftShader), triangles do not.
  const uniforms = {
    uGridOpacity: { value: 1 },
    uFloor: { value: new THREE.Color(0x1d2026) },
    uGridMinor: { value: new THREE.Color(0x2b3039) },
    uGridMajor: { value: new THREE.Color(0x434b58) },
  };
  const floor = new THREE.Mesh(new THREE.PlaneGeometry(400, 400), gridFloorMaterial(uniforms));
  floor.name = 'floor';
  floor.rotation.x = -Math.PI / 2;
  floor.receiveShadow = true;
  const ground = new THREE.Group();
  ground.name = 'ground';
  ground.add(floor);
  scene.add(ground);
  return { ground, floor, setGrid(on) { uniforms.uGridOpacity.value = on ? 1 : 0; } };
}
