// Playback is a clip: the Motion's sampled body poses become keyframe tracks of one
// AnimationClip, played by an AnimationMixer on the group that holds the bodies. Nothing
// here knows a task kind: a particle and an articulated figure play the same way.
// Pure (no DOM), so node's test runner checks it directly.

import {
  AnimationClip,
  AnimationMixer,
  InterpolateLinear,
  LoopOnce,
  PropertyBinding,
  QuaternionKeyframeTrack,
  VectorKeyframeTrack,
} from 'three';

// The name an Object3D for a body must carry for the clip's tracks to bind to it.
// PropertyBinding reserves '.', ':', '/', '[', ']' in track names.
export function trackNodeName(bodyName) {
  return `body_${PropertyBinding.sanitizeNodeName(bodyName)}`;
}

export function timeRange(motion) {
  const t = motion?.times ?? [];
  if (t.length === 0) return { start: 0, end: 0 };
  return { start: t[0], end: t[t.length - 1] };
}

// Motion quaternions are [w, x, y, z]; three.js stores (x, y, z, w). q and -q are the same
// rotation, so successive samples are put on the same hemisphere to keep interpolation short.
export function quaternionValues(quaternions) {
  const out = new Float32Array(quaternions.length * 4);
  let prev = null;
  quaternions.forEach(([w, x, y, z], i) => {
    const n = Math.hypot(w, x, y, z) || 1;
    let q = [x / n, y / n, z / n, w / n];
    if (prev && q[0] * prev[0] + q[1] * prev[1] + q[2] * prev[2] + q[3] * prev[3] < 0) q = q.map((v) => -v);
    out.set(q, i * 4);
    prev = q;
  });
  return out;
}

export function motionToClip(motion, name = motion.kind ?? 'motion') {
  const times = motion.times ?? [];
  if (times.length === 0) throw new Error('the motion has no samples (times is empty)');
  for (let i = 1; i < times.length; i++) {
    if (!(times[i] >= times[i - 1])) throw new Error(`the motion's times are not increasing at sample ${i}`);
  }
  const tracks = [];
  for (const [body, track] of Object.entries(motion.bodies ?? {})) {
    const node = trackNodeName(body);
    const { position = [], quaternion = [] } = track;
    if (position.length !== times.length) {
      throw new Error(`body "${body}" has ${position.length} positions for ${times.length} sample times`);
    }
    if (quaternion.length !== 0 && quaternion.length !== times.length) {
      throw new Error(`body "${body}" has ${quaternion.length} quaternions for ${times.length} sample times`);
    }
    tracks.push(new VectorKeyframeTrack(`${node}.position`, times, position.flat(), InterpolateLinear));
    if (quaternion.length) {
      tracks.push(new QuaternionKeyframeTrack(`${node}.quaternion`, times, quaternionValues(quaternion)));
    }
  }
  const { end } = timeRange(motion);
  return new AnimationClip(name, end, tracks);
}

// Plays a clip on `root` (the group whose children are named by trackNodeName). The page
// owns the clock; seek() shows the pose at any time, so play, pause, scrub and single-step
// are all the same call.
export function createPlayer(root, clip) {
  const mixer = new AnimationMixer(root);
  const action = mixer.clipAction(clip);
  action.setLoop(LoopOnce, 1);
  action.clampWhenFinished = true;
  action.play();
  return {
    clip,
    seek(t) {
      action.time = Math.min(Math.max(t, 0), clip.duration);
      mixer.update(0); // zero delta: evaluate at action.time, no looping logic
    },
    dispose() {
      mixer.stopAllAction();
      mixer.uncacheRoot(root);
    },
  };
}

// Index i with times[i] <= t < times[i + 1] (clamped), by bisection.
export function sampleIndex(times, t) {
  let lo = 0;
  let hi = times.length - 1;
  if (hi <= 0 || t <= times[0]) return 0;
  if (t >= times[hi]) return hi;
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if (times[mid] <= t) lo = mid; else hi = mid;
  }
  return lo;
}

// A series (coordinate or force) at time t, linear between samples. A series may be one
// shorter than times (forces on intervals); it is then read on the first times.
export function sampleSeries(times, values, t) {
  const n = Math.min(times.length, values.length);
  if (n === 0) return NaN;
  const ts = n === times.length ? times : times.slice(0, n);
  const i = sampleIndex(ts, t);
  if (i >= n - 1) return values[n - 1];
  const span = ts[i + 1] - ts[i];
  const a = span > 0 ? Math.min(Math.max((t - ts[i]) / span, 0), 1) : 0;
  return values[i] + a * (values[i + 1] - values[i]);
}
