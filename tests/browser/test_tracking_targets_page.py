"""Tracking targets drawn (issue 21: "tracking targets drawn as ghosts"): the formation example solved in
the page shows its `targets` ghost, each particle at its target at the playhead, apart from the particles
that lag behind it, and the ghost is labelled on the plots."""

import json
from pathlib import Path

import numpy as np
from playwright.sync_api import Page, expect
from studio_page import solve_in_page, unexpected

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
TARGET_LOOK = """() => {
  const g = physanim.viewport.scene.getObjectByName('ghost:targets');
  if (!g) return null;
  const meshes = []; g.traverse(o => { if (o.isMesh) meshes.push(o); });
  return { visible: g.visible, meshes: meshes.map(m => ({ opacity: m.material.opacity, body: m.parent.userData.body,
           position: m.parent.getWorldPosition(new m.position.constructor()).toArray() })) };
}"""


def test_the_formations_targets_are_a_ghost_the_particles_follow(page: Page, physanim_server, console_errors,
                                                                 artifacts) -> None:
    spec = json.loads((EXAMPLES / "tracking_formation.json").read_text())
    _, motion = solve_in_page(page, spec, "s.motion.ghosts?.length === 1")
    (ghost,) = motion["ghosts"]
    assert ghost["name"] == "targets"
    k = int(np.argmin(np.abs(np.asarray(motion["times"]) - 1.0)))  # mid-path: the servos lag their targets
    page.evaluate("physanim.pause()")
    page.evaluate(f"physanim.seek({motion['times'][k]})")
    look = page.evaluate(TARGET_LOOK)
    assert look and look["visible"] and len(look["meshes"]) == 4  # the four particles' ghosts
    for mesh in look["meshes"]:
        assert mesh["opacity"] < 0.5
        target, actual = (np.asarray(m[mesh["body"]]["position"][k]) for m in (ghost["bodies"], motion["bodies"]))
        assert np.allclose(mesh["position"], target, atol=1e-5), mesh
        assert np.linalg.norm(target - actual) > 0.02, mesh["body"]  # drawn where the target is, not the particle
    expect(page.locator("[data-plot=coordinates] .u-legend")).to_contain_text("(the targets)")
    page.wait_for_timeout(200)
    page.locator(".app").screenshot(path=str(artifacts / "tracking-targets.png"))
    assert unexpected(console_errors) == []
