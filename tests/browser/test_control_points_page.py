"""Control-point spacetime in the studio: a bspline solution's control points on the coordinate plot,
dragged with the mouse into keyframes (pose constraints) that the re-solved curve passes through; a
spacetime window selected on the timeline and re-solved (the motion outside it unchanged); a
composed motion's seams and ghosts drawn (a crafted Motion, a transition job's, a closed-loop replay's); and the packed
Motion carrying the new fields to the page."""

import json
import shutil
import subprocess
import urllib.request
from pathlib import Path

import numpy as np
import pytest
from playwright.sync_api import Page, expect
from studio_page import side_tab, solve_in_page, state, submit_and_wait, unexpected, wait_for_new_motion

from physanim.motion.packing import pack_motion

PENDULUM = {"kind": "spacetime", "model": "pendulum", "transcription": "bspline",
            "phases": [{"name": "swing", "steps": 30, "duration": 2.0}],
            "constraints": [{"type": "pose", "at": "start", "q": {"hinge": 0}, "v": {"hinge": 0}},
                            {"type": "pose", "at": "end", "q": {"hinge": 3.14159}, "v": {"hinge": 0}}]}
MARKERS = "[data-plot=coordinates] .cp-marker"
KEY_TIME = 1.0  # a knot of the 30 steps over 2 s, where a keyframe is met exactly
# A job superseded by a Solve is cancelled: if it has just finished, the server answers the cancel
# with 409. (Picking the kind in solve_in_page solves nothing since issue 21.)
RACE = ("409",)


def at(motion: dict, name: str, t: float) -> float:
    return float(np.interp(t, motion["times"], motion["coordinates"][name]))


def marker_at(page: Page, t: float) -> int:
    times = state(page, "motion.control_points.times")
    return int(np.argmin(np.abs(np.array(times) - t)))


def drag_marker(page: Page, index: int, dy: float, before_release=None) -> None:
    """As a person drags a control point: press on its marker, move up (dy < 0) or down in steps, release."""
    box = page.locator(MARKERS).nth(index).bounding_box()
    x, y = box["x"] + box["width"] / 2, box["y"] + box["height"] / 2
    page.mouse.move(x, y)
    page.mouse.down()
    for k in range(1, 9):
        page.mouse.move(x, y + dy * k / 8)
    if before_release:
        before_release()
    page.mouse.up()


def drag_window(page: Page, t0: float, t1: float) -> None:
    """Drags across the timeline's window track from t0 to t1 (the track spans the motion's times)."""
    box = page.locator(".window-track").bounding_box()
    end = state(page, "motion.times.at(-1)")
    x = lambda t: box["x"] + box["width"] * t / end  # noqa: E731
    y = box["y"] + box["height"] / 2
    page.mouse.move(x(t0), y)
    page.mouse.down()
    for k in range(1, 11):
        page.mouse.move(x(t0 + (t1 - t0) * k / 10), y)
    page.mouse.up()


def keyframes(spec: dict) -> list[dict]:
    return [c for c in spec["constraints"] if str(c.get("name", "")).startswith("keyframe")]


def test_dragging_a_control_point_adds_a_keyframe_the_curve_passes_through(page: Page, physanim_server, console_errors,
                                                                           artifacts):
    first, motion = solve_in_page(page, PENDULUM, "s.motion.control_points")
    cp = motion["control_points"]
    assert len(cp["times"]) == 33  # steps + 3: a span per collocation interval
    expect(page.locator(MARKERS)).to_have_count(33)
    expect(page.get_by_label("control points of")).to_have_value("hinge")
    # Each marker is drawn at its (time, value) on the plot's scales.
    k = marker_at(page, KEY_TIME)
    drawn = page.evaluate("""([k, sel]) => { const u = physanim.plots.coordinates.chart;
        const m = document.querySelectorAll(sel)[k];
        return [u.posToVal(+m.getAttribute('cx'), 'x'), u.posToVal(+m.getAttribute('cy'), 'y')]; }""", [k, MARKERS])
    assert drawn[0] == pytest.approx(cp["times"][k], abs=0.01)
    assert drawn[1] == pytest.approx(cp["coordinates"]["hinge"][k], abs=0.03)
    page.wait_for_timeout(200)
    page.locator(".app").screenshot(path=str(artifacts / "control_points.png"))

    # Drag it down: one command adds a keyframe at that time, and the page solves again.
    page.evaluate("physanim.pause()")
    drag_marker(page, k, 40, before_release=lambda: page.locator("#plots").screenshot(
        path=str(artifacts / "control_points_dragging.png")))
    second = wait_for_new_motion(page, first["id"])
    assert second["status"] == "succeeded", second
    spec = state(page, "spec")
    assert keyframes(spec) == [{"type": "pose", "name": "keyframe hinge @ 1.000", "at": 1.0,
                                "q": {"hinge": keyframes(spec)[0]["q"]["hinge"]}}]
    dropped = keyframes(spec)[0]["q"]["hinge"]
    assert dropped < cp["coordinates"]["hinge"][k] - 0.2  # it went down
    assert second["spec"]["warm_start"] == first["id"]  # sent; the server solves a new structure cold
    new = state(page, "motion")
    assert at(new, "hinge", KEY_TIME) == pytest.approx(dropped, abs=1e-6)  # the curve passes through it
    assert abs(at(new, "hinge", KEY_TIME) - at(motion, "hinge", KEY_TIME)) > 0.2
    page.wait_for_timeout(200)
    page.locator("#plots").screenshot(path=str(artifacts / "control_points_dragged.png"))

    # Dragging it again changes that keyframe's value only (same structure: warm), up this time.
    drag_marker(page, marker_at(page, KEY_TIME), -25)
    third = wait_for_new_motion(page, second["id"])
    spec = state(page, "spec")
    assert len(spec["constraints"]) == 3 and len(keyframes(spec)) == 1
    again = keyframes(spec)[0]["q"]["hinge"]
    assert again > dropped + 0.1
    assert at(state(page, "motion"), "hinge", KEY_TIME) == pytest.approx(again, abs=1e-6)
    assert third["spec"]["warm_start"] == second["id"]

    # Undo brings back the first drop's value (and solves it again).
    page.locator("body").click(position={"x": 5, "y": 5})
    page.keyboard.press("Control+z")
    assert keyframes(state(page, "spec"))[0]["q"]["hinge"] == dropped
    wait_for_new_motion(page, third["id"])
    assert unexpected(console_errors, allowed=RACE) == []


def test_a_window_re_solves_only_inside_it(page: Page, physanim_server, console_errors, artifacts):
    first, _ = solve_in_page(page, PENDULUM, "s.motion.control_points")
    page.evaluate("physanim.pause()")
    # A keyframe first: a new constraint is a new structure, which only a whole solve builds.
    drag_marker(page, marker_at(page, KEY_TIME), 30)
    second = wait_for_new_motion(page, first["id"])
    before = state(page, "motion")

    # Select [0.6, 1.4] s on the window track: the band and its times show, nothing is solved yet.
    drag_window(page, 0.6, 1.4)
    assert state(page, "window") == {"t0": 0.6, "t1": 1.4}
    expect(page.locator(".window-tools .window-readout")).to_contain_text("window 0.600–1.400 s")
    expect(page.locator("[data-plot=coordinates] .window-band")).to_have_count(1)
    assert state(page, "jobId") == second["id"]

    # An edit while the window is selected re-solves only the window, from the current job.
    drag_marker(page, marker_at(page, KEY_TIME), -30)
    third = wait_for_new_motion(page, second["id"])
    assert third["status"] == "succeeded", third
    assert third["spec"]["window"] == {"t0": 0.6, "t1": 1.4}
    assert third["spec"]["warm_start"] == second["id"]
    after = state(page, "motion")
    t = np.array(after["times"])
    q_before, q_after = np.array(before["coordinates"]["hinge"]), np.array(after["coordinates"]["hinge"])
    outside = (t < 0.6) | (t > 1.4)
    assert np.max(np.abs(q_after[outside] - q_before[outside])) < 1e-6  # held
    assert np.max(np.abs(q_after[~outside] - q_before[~outside])) > 0.1  # moved
    value = keyframes(state(page, "spec"))[0]["q"]["hinge"]
    assert at(after, "hinge", KEY_TIME) == pytest.approx(value, abs=1e-6)  # and meets the keyframe
    expect(page.locator("#jobs .warm")).to_contain_text("window 0.6–1.4 s of job")
    page.wait_for_timeout(200)
    page.locator(".app").screenshot(path=str(artifacts / "window_resolved.png"))

    # Re-solve window: the current spec, inside the window, from the current job.
    page.get_by_role("button", name="Re-solve window").click()
    fourth = wait_for_new_motion(page, third["id"])
    assert fourth["spec"]["window"] == {"t0": 0.6, "t1": 1.4} and fourth["spec"]["warm_start"] == third["id"]
    again = np.array(state(page, "motion.coordinates.hinge"))
    assert np.max(np.abs(again[outside] - q_after[outside])) < 1e-6

    # Solve solves the whole motion even while the window is selected; a window outside the spec's
    # kinds is never sent.
    page.get_by_role("button", name="Solve", exact=True).click()
    fifth = wait_for_new_motion(page, fourth["id"])
    assert fifth["spec"].get("window") is None

    # Clear: later edits solve the whole motion again.
    page.get_by_role("button", name="Clear window").click()
    assert state(page, "window") is None
    expect(page.locator("[data-plot=coordinates] .window-band")).to_have_count(0)
    drag_marker(page, marker_at(page, KEY_TIME), 20)
    sixth = wait_for_new_motion(page, fifth["id"])
    assert sixth["spec"].get("window") is None
    assert unexpected(console_errors, allowed=RACE) == []


def test_a_window_the_server_refuses_shows_its_reason_by_field(page: Page, physanim_server, console_errors):
    first, _ = solve_in_page(page, PENDULUM, "s.motion.control_points")
    page.evaluate("physanim.pause()")
    # Shift+drag on a plot selects a window too.
    box = page.locator("[data-plot=coordinates] .u-over").bounding_box()
    y = box["y"] + box["height"] / 2
    page.keyboard.down("Shift")
    page.mouse.move(box["x"] + box["width"] * 0.3, y)
    page.mouse.down()
    page.mouse.move(box["x"] + box["width"] * 0.5, y, steps=5)
    page.mouse.up()
    page.keyboard.up("Shift")
    w = state(page, "window")
    assert w is not None and 0.5 < w["t0"] < 0.7 and 0.9 < w["t1"] < 1.1, w
    # A first keyframe inside it changes the problem's structure: the server refuses the window,
    # and the page says why by field (the JSON tab's list, the form's warm_start field).
    drag_marker(page, marker_at(page, 0.8), 30)
    expect(page.locator("#jobs .status-badge")).to_have_text("rejected")
    expect(page.locator(".tab-json .spec-errors")).to_contain_text("another problem structure")
    page.get_by_role("tab", name="Form").click()
    expect(page.locator('[data-field="warm_start"] > .field-error')).to_contain_text("another problem structure")
    page.get_by_role("tab", name="JSON").click()
    assert state(page, "motionJobId") == first["id"]
    # Solve builds the new structure (the whole motion); the next drag of it re-solves the window.
    page.get_by_role("button", name="Solve", exact=True).click()
    second = wait_for_new_motion(page, first["id"])
    assert second["spec"].get("window") is None
    drag_marker(page, marker_at(page, 0.8), -20)
    third = wait_for_new_motion(page, second["id"])
    assert third["spec"]["window"] == w
    assert unexpected(console_errors, allowed=("422", *RACE)) == []


def composed_motion(base: str) -> dict:
    """A solved pendulum swing dressed as a composed motion: two seams, and two ghosts posed from the
    swing's own samples in another order (real poses of the same figure, so they are easy to check)."""
    job = submit_and_wait(base, PENDULUM)
    assert job["status"] == "succeeded", job
    with urllib.request.urlopen(f"{base}/api/jobs/{job['id']}/result", timeout=10) as r:
        motion = json.load(r)
    n = len(motion["times"])

    def reorder(name: str, label: str, order: list[int]) -> dict:
        return {"name": name, "label": label,
                "coordinates": {k: [v[i] for i in order] for k, v in motion["coordinates"].items()},
                "forces": {k: [v[min(i, len(v) - 1)] for i in order] for k, v in motion["forces"].items()},
                "bodies": {b: {"position": [t["position"][i] for i in order],
                               "quaternion": [t["quaternion"][i] for i in order]} for b, t in motion["bodies"].items()}}

    motion["seams"] = [{"time": 0.6, "label": "clip A | transition"}, {"time": 1.4, "label": "transition | clip B"}]
    motion["ghosts"] = [reorder("fade", "cross-fade", list(reversed(range(n)))),
                        reorder("hermite", "", [i // 2 for i in range(n)])]
    return motion


GHOST_LOOK = """name => {
  const g = physanim.viewport.scene.getObjectByName('ghost:' + name);
  if (!g) return null;
  const meshes = []; g.traverse(o => { if (o.isMesh) meshes.push(o); });
  const hsl = {};
  return { visible: g.visible, meshes: meshes.map(m => ({
           opacity: m.material.opacity, transparent: m.material.transparent,
           saturation: m.material.color.getHSL(hsl).s, body: m.parent.userData.body,
           position: m.parent.getWorldPosition(new m.position.constructor()).toArray() })) };
}"""


def test_seams_and_ghosts_of_a_composed_motion(page: Page, physanim_server, console_errors, artifacts):
    motion = composed_motion(physanim_server.url)
    page.goto("/?autosolve=0")
    page.wait_for_function("window.physanim?.state?.ready === true")
    page.evaluate("m => physanim.bus.emit('motion', { motion: m, job: { id: 'composed', status: 'succeeded' } })",
                  motion)
    page.evaluate("physanim.pause()")

    # Seams: labelled marks on the timeline and a line on each plot.
    seams = page.locator(".mark-track .time-mark.seam")
    expect(seams).to_have_count(2)
    expect(seams.nth(0).locator(".mark-label")).to_be_visible()
    expect(seams.nth(0)).to_contain_text("clip A | transition")
    for plot in ("forces", "coordinates"):
        expect(page.locator(f"[data-plot={plot}] .seam-line")).to_have_count(2)

    # Ghosts: a faint, desaturated copy of the figure each, posed from its own tracks at the playhead.
    k = 10
    page.evaluate(f"physanim.seek({motion['times'][k]})")
    figure = page.evaluate("""() => { const hsl = {}; const out = [];
        physanim.viewport.bodies.traverse(o => { if (o.isMesh) out.push(o.material.color.getHSL(hsl).s); });
        return out; }""")
    for ghost in motion["ghosts"]:
        look = page.evaluate(GHOST_LOOK, ghost["name"])
        assert look and look["visible"], ghost["name"]
        assert len(look["meshes"]) == len(figure)
        for mesh in look["meshes"]:
            assert mesh["transparent"] and mesh["opacity"] < 0.5
            assert mesh["saturation"] <= 0.25 * max(figure) + 1e-6
            assert np.allclose(mesh["position"], ghost["bodies"][mesh["body"]]["position"][k], atol=1e-5), mesh
    # ... and dotted series beside the motion's own on the plots.
    coordinates = page.locator("[data-plot=coordinates] .u-legend")
    expect(coordinates).to_contain_text("hinge (cross-fade)")
    expect(coordinates).to_contain_text("hinge (hermite)")
    expect(page.locator("[data-plot=forces] .u-legend")).to_contain_text("hinge_motor (cross-fade)")
    page.wait_for_timeout(200)
    page.locator(".app").screenshot(path=str(artifacts / "seams_and_ghosts.png"))

    # A toggle per ghost (View tab) hides it in the view and on the plots.
    side_tab(page, "View")
    page.locator("#gui .lil-controller", has_text="ghost: cross-fade").get_by_role("checkbox").uncheck()
    assert page.evaluate(GHOST_LOOK, "fade")["visible"] is False
    assert page.evaluate(GHOST_LOOK, "hermite")["visible"] is True
    expect(coordinates).not_to_contain_text("hinge (cross-fade)")
    expect(coordinates).to_contain_text("hinge (hermite)")
    # A motion without ghosts or seams leaves none behind, and hides the ghost folder.
    plain = {k: v for k, v in motion.items() if k not in ("seams", "ghosts")}
    page.evaluate("m => physanim.bus.emit('motion', { motion: m, job: { id: 'plain', status: 'succeeded' } })", plain)
    expect(seams).to_have_count(0)
    assert page.evaluate(GHOST_LOOK, "hermite") is None
    expect(page.locator("#gui .lil-title", has_text="Ghosts")).to_be_hidden()
    assert unexpected(console_errors) == []


TRANSITION = {"kind": "transition", "model": "pendulum", "duration": 1.0,
              "first": {"times": [0, 0.5, 1, 1.5, 2], "coordinates": {"hinge": [0, 0.2, 0.4, 0.6, 0.8]}, "leave": 1.0},
              "second": {"times": [0, 0.5, 1, 1.5, 2], "coordinates": {"hinge": [2.0, 2.0, 2.0, 2.0, 2.0]},
                         "enter": 0.5}}


def test_a_transition_job_shows_its_seams_and_ghosts(page: Page, physanim_server, console_errors, artifacts):
    """End to end: the transition kind's own Motion, read packed by the page."""
    job, motion = solve_in_page(page, TRANSITION, "s.motion.ghosts?.length > 0")
    assert [s["label"] for s in motion["seams"]] == ["leave clip A at 1 s", "enter clip B at 0.5 s"]
    expect(page.locator(".mark-track .time-mark.seam")).to_have_count(2)
    expect(page.locator("[data-plot=coordinates] .seam-line")).to_have_count(2)
    page.evaluate("physanim.pause()")
    page.evaluate("physanim.seek(1.5)")
    for ghost in motion["ghosts"]:
        look = page.evaluate(GHOST_LOOK, ghost["name"])
        assert look and look["visible"] and look["meshes"], ghost["name"]
        expect(page.locator("[data-plot=coordinates] .u-legend")).to_contain_text(f"hinge ({ghost['label']})")
    # Its control points are shown; a transition spec has no constraints to take a keyframe.
    expect(page.locator(MARKERS).first).to_have_class("cp-marker fixed")
    assert not page.evaluate("physanim.session.canWindow()")
    page.wait_for_timeout(200)
    page.locator(".app").screenshot(path=str(artifacts / "transition.png"))
    assert unexpected(console_errors, allowed=RACE) == []


def test_the_packed_motion_carries_control_points_seams_and_ghosts(physanim_server, tmp_path):
    """The page reads results packed (frontend/src/packed.js); these fields stay JSON in the header."""
    node = shutil.which("node")
    if node is None:
        pytest.skip("node is not installed")
    motion = composed_motion(physanim_server.url)
    assert motion["control_points"] and motion["seams"] and motion["ghosts"]
    (tmp_path / "m.packed").write_bytes(pack_motion(motion))
    script = Path(__file__).resolve().parent / "page_logic.mjs"
    run = subprocess.run([node, str(script), "unpack", str(tmp_path / "m.packed")], capture_output=True, text=True,
                         timeout=60)
    assert run.returncode == 0, run.stderr[-2000:]
    read = json.loads(run.stdout)
    for field in ("control_points", "seams", "ghosts"):
        assert read[field] == motion[field], field


def test_a_closed_loop_replay_plays_against_its_reference_and_its_open_loop_ghosts(page: Page, physanim_server,
                                                                                   console_errors, artifacts):
    """`controller: lqr` (the biped squat, heavier and pushed): the replay is the figure, its reference and the
    open-loop replay of the reference's torques are ghosts in the scene and dotted series on the plots."""
    spec = json.loads((Path(__file__).resolve().parents[2] / "examples" / "tracking_biped_squat_replay.json")
                      .read_text())
    # its job (a spacetime squat, then the replays) took 77 s beside the other half of the suite: a bound for a hang
    job, motion = solve_in_page(page, spec, "s.motion.ghosts?.length === 2", timeout=240_000)
    assert [g["name"] for g in motion["ghosts"]] == ["reference", "open_loop"]
    page.evaluate("physanim.pause()")
    page.evaluate("physanim.seek(2.4)")  # the open-loop replay has fallen by now; the replay stands
    for ghost in motion["ghosts"]:
        look = page.evaluate(GHOST_LOOK, ghost["name"])
        assert look and look["visible"] and look["meshes"], ghost["name"]
        expect(page.locator("[data-plot=coordinates] .u-legend")).to_contain_text(f"base_y ({ghost['label']})")
    page.wait_for_timeout(200)
    page.locator(".app").screenshot(path=str(artifacts / "replay.png"))
    assert unexpected(console_errors, allowed=RACE) == []
