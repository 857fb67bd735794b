"""The player is not particle code: a Motion of an articulated figure (boxes, capsules, a
cylinder, turning links, a handle bound to two axes) plays with the same page, no new code.
The Motion is handed to the page as if a job had returned it."""

import math

from playwright.sync_api import Page, expect
from studio_page import side_tab

N = 41
DURATION = 2.0


def articulated_motion() -> dict:
    """A base that slides along x and a two-link arm whose links turn about z."""
    times = [DURATION * i / (N - 1) for i in range(N)]
    base, upper, lower = [], [], []
    q_upper, q_lower = [], []
    for t in times:
        slide = 0.5 * t / DURATION
        a = 0.8 * math.sin(math.pi * t / DURATION)  # upper link angle about z
        b = 1.2 * a                                  # lower link, absolute
        base.append([slide, 0.05, 0.0])
        top = [slide, 0.1, 0.0]
        mid = [top[0] - 0.4 * math.sin(a), top[1] + 0.4 * math.cos(a), 0.0]
        upper.append([(top[0] + mid[0]) / 2, (top[1] + mid[1]) / 2, 0.0])
        lower.append([mid[0] - 0.2 * math.sin(b), mid[1] + 0.2 * math.cos(b), 0.0])
        q_upper.append([math.cos(a / 2), 0.0, 0.0, math.sin(a / 2)])  # [w, x, y, z]
        q_lower.append([math.cos(b / 2), 0.0, 0.0, math.sin(b / 2)])
    identity = [[1.0, 0.0, 0.0, 0.0]] * N
    return {
        "kind": "synthetic-arm",
        "times": times,
        "coordinates": {"slide": [p[0] for p in base], "shoulder": [2 * math.atan2(q[3], q[0]) for q in q_upper]},
        "forces": {"slide_force": [math.cos(t) for t in times], "shoulder_torque": [math.sin(3 * t) for t in times]},
        "bodies": {
            "base": {"position": base, "quaternion": identity},
            "upper link": {"position": upper, "quaternion": q_upper},
            "lower.link": {"position": lower, "quaternion": q_lower},
        },
        "model": {"name": "synthetic arm", "bodies": [
            {"name": "base", "geometry": [{"type": "box", "size": [0.3, 0.1, 0.3], "position": [0, 0, 0],
                                           "quaternion": [1, 0, 0, 0], "color": "#3a7bd5"}]},
            {"name": "upper link", "geometry": [{"type": "capsule", "size": [0.03, 0.34], "position": [0, 0, 0],
                                                 "quaternion": [1, 0, 0, 0], "color": "#d5d5d5"}]},
            {"name": "lower.link", "geometry": [
                {"type": "cylinder", "size": [0.025, 0.4], "position": [0, 0, 0], "quaternion": [1, 0, 0, 0],
                 "color": "#d5d5d5"},
                {"type": "sphere", "size": [0.06], "position": [0, 0.2, 0], "quaternion": [1, 0, 0, 0],
                 "color": "#ffcc33"}]},
        ]},
        "solver": {"name": "none", "status": "succeeded", "return_status": "synthetic", "iterations": 0,
                   "objective": None, "constraint_violation": None, "wall_time_s": 0.0},
        "validity": {},
        "handles": [{"name": "target", "label": "T", "position": [0.9, 0.3, 0.0],
                     "bind": {"x": "target.x", "y": "target.y"}}],
        "violated_constraints": [],
    }


def max_diff(a, b) -> float:
    return max(abs(x - y) for x, y in zip(a, b, strict=True))


def test_an_articulated_motion_plays_with_the_same_player(page: Page, physanim_server, console_errors, artifacts):
    page.goto("/?autosolve=0")
    page.wait_for_function("window.physanim !== undefined")
    motion = articulated_motion()
    page.evaluate("m => physanim.bus.emit('motion', { motion: m, job: { id: 'synthetic', status: 'succeeded' } })",
                  motion)
    assert page.evaluate("physanim.state.motionJobId") == "synthetic"

    # Every body is built from its display geometry and posed from its samples.
    k = 30
    page.evaluate(f"physanim.seek({motion['times'][k]})")
    for name, track in motion["bodies"].items():
        got = page.evaluate("n => physanim.bodyPosition(n)", name)
        assert got is not None, f"no object for body {name!r}"
        assert max_diff(got, track["position"][k]) < 1e-5, (name, got)
    # The Motion's [w, x, y, z] became three.js's (x, y, z, w).
    q = page.evaluate("""() => {
        const o = physanim.viewport.bodies.children.find(c => c.userData.body === 'upper link');
        return [o.quaternion.w, o.quaternion.x, o.quaternion.y, o.quaternion.z]; }""")
    assert max_diff(q, motion["bodies"]["upper link"]["quaternion"][k]) < 1e-5
    meshes = page.evaluate("physanim.viewport.bodies.children.map(c => c.children.length)")
    assert meshes == [1, 1, 2]

    # A handle bound to x and y gets a gizmo with both arrows; the plots list every series.
    assert page.evaluate("physanim.gizmoArrow('X')") is not None
    assert page.evaluate("physanim.gizmoArrow('Y')") is not None
    plots = page.locator("#plots")
    for series in ("slide_force", "shoulder_torque", "slide", "shoulder"):
        expect(plots).to_contain_text(series)

    # It plays: the lower link moves on screen.
    page.evaluate("physanim.seek(0); physanim.play()")
    y0 = page.evaluate("physanim.project(physanim.bodyPosition('lower.link')).y")
    page.wait_for_function("physanim.state.time > 0.3", timeout=20_000)
    y1 = page.evaluate("physanim.project(physanim.bodyPosition('lower.link')).y")
    assert abs(y1 - y0) > 3
    page.evaluate(f"physanim.seek({DURATION / 2})")
    page.wait_for_timeout(100)
    page.locator(".app").screenshot(path=str(artifacts / "articulated.png"))

    # Trails of chosen bodies: all three at first (a small figure); unticking one removes its trail.
    trails = "physanim.viewport.current.trails.children.map((l) => l.userData.body)"
    assert sorted(set(page.evaluate(trails))) == sorted(motion["bodies"])
    side_tab(page, "View")
    page.locator("#gui .lil-title", has_text="Trails of bodies").click()
    page.locator("#gui .lil-controller", has_text="base").get_by_role("checkbox").uncheck()
    assert sorted(set(page.evaluate(trails))) == ["lower.link", "upper link"]

    # The plots' cursor is the timeline's: pressing on a plot scrubs to that time.
    plot = page.locator("[data-plot=coordinates] .u-over").bounding_box()
    page.mouse.click(plot["x"] + plot["width"] * 0.25, plot["y"] + plot["height"] / 2)
    assert abs(page.evaluate("physanim.state.time") - DURATION * 0.25) < 0.05 * DURATION
    assert not page.evaluate("physanim.state.playing")

    # Orbit: dragging on the empty view turns the camera about its target.
    view = page.locator("#viewport canvas").bounding_box()
    before = page.evaluate("physanim.viewport.camera.position.toArray()")
    page.mouse.move(view["x"] + 60, view["y"] + 60)
    page.mouse.down()
    page.mouse.move(view["x"] + 160, view["y"] + 80, steps=5)
    page.mouse.up()
    after = page.evaluate("physanim.viewport.camera.position.toArray()")
    assert max(abs(a - b) for a, b in zip(after, before, strict=True)) > 0.05
    assert console_errors == []
