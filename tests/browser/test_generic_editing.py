"""Editing is generic: a task kind the page has never heard of, served here with a pydantic schema
(phases with durations, keyframe poses, a target, a model, warm_start), gets its form, its phase
strip on the timeline, its pose sliders and its handles, and every edit re-solves warm-started
from the current job. The server's /api/tasks, /api/models and the kind's jobs are stood in for
by the test (page.route); the Motion is a real Luxo lamp's kinematics from physanim."""

import json
import math
import re
from datetime import UTC, datetime
from typing import Literal

import numpy as np
import pytest
from playwright.sync_api import Page, Route, expect
from pydantic import BaseModel, ConfigDict, Field, ValidationError
from studio_page import drag_arrow, get_json, state, unexpected, wait_for_new_motion

from physanim.dynamics import body_poses
from physanim.models import load_model


class Phase(BaseModel):
    model_config = ConfigDict(extra="forbid")
    name: Literal["stance", "flight"]
    duration: float | None = Field(default=0.3, gt=0, le=2.0, description="s")


class Keyframe(BaseModel):
    model_config = ConfigDict(extra="forbid")
    time: float = Field(ge=0, description="s")
    pose: dict[str, float] = Field(default_factory=dict, description="joint angles (rad)")


class Target(BaseModel):
    model_config = ConfigDict(extra="forbid")
    x: float = Field(default=0.6, ge=-2, le=2, description="landing point (m)")


class HopSpec(BaseModel):
    """A stand-in for a jump: hop to a target through stance, flight and stance."""

    model_config = ConfigDict(extra="forbid")
    kind: Literal["hop"]
    model: str = Field(default="luxo", description="built-in model name")
    target: Target = Field(default_factory=Target)
    phases: list[Phase] = Field(default=[Phase(name="stance", duration=0.4), Phase(name="flight", duration=0.3),
                                         Phase(name="stance", duration=0.3)], min_length=1)
    keyframes: list[Keyframe] = Field(default=[Keyframe(time=0.2, pose={"knee": 0.3})])
    warm_start: str | None = None


LUXO = load_model("luxo")


def hop_motion(spec: HopSpec) -> dict:
    """The lamp slides from 0 to the target while it crouches and stretches: luxo's own kinematics."""
    total = sum(p.duration or 0.3 for p in spec.phases)
    t = np.linspace(0, total, 61)
    s = t / total
    q = np.zeros((len(t), len(LUXO.coordinate_names())))
    names = LUXO.coordinate_names()
    q[:, names.index("base_x")] = spec.target.x * s
    q[:, names.index("ankle")] = 0.4 * np.sin(math.pi * s)
    q[:, names.index("knee")] = -0.8 * np.sin(math.pi * s)
    q[:, names.index("neck")] = 0.4 * np.sin(math.pi * s)
    poses = body_poses(LUXO, q)
    normal = 9.81 * 1.7 * (1 + np.cos(2 * math.pi * s))
    return {
        "kind": "hop", "times": t.tolist(),
        "coordinates": {n: q[:, k].tolist() for k, n in enumerate(names)},
        "forces": {"ankle_motor": np.sin(3 * t).tolist(), "contact:toe:normal": normal.tolist(),
                   "contact:toe:tangent_x": (0.2 * normal).tolist(), "contact:heel:normal": (0.5 * normal).tolist()},
        "bodies": {b: {"position": p.tolist(), "quaternion": r.tolist()} for b, (p, r) in poses.items()},
        # toe: the position is in the Motion; heel: only the model's contact point says where it is
        "contacts": {"toe": {"body": "base", "position": (poses["base"][0] + [0.1, 0, 0]).tolist()}},
        "model": LUXO.display().model_dump(),
        "solver": {"name": "stand-in", "status": "succeeded", "return_status": "-", "iterations": 3, "objective": 1.0,
                   "constraint_violation": 0.0, "wall_time_s": 0.0},
        "validity": {}, "violated_constraints": [],
        "handles": [{"name": "target", "label": "T", "position": [spec.target.x, 0.0, 0.0], "bind": {"x": "target.x"}}],
    }


class StandIn:
    """Serves the hop kind as the server would: schema, 202 + job, result; 422 for a bad spec."""

    def __init__(self, page: Page, base: str):
        self.sent: list[dict] = []
        self.jobs: dict[str, dict] = {}
        self.base = base
        self.running = False  # True: jobs stay running (with three progress events) until cancelled
        page.route("**/api/tasks", self.tasks)
        page.route("**/api/models", lambda r: r.fulfill(json=[{"name": "luxo"}, {"name": "hopper"}]))
        page.route("**/api/models/luxo", lambda r: r.fulfill(json=LUXO.model_dump(mode="json")))
        page.route("**/api/jobs", self.submit)
        page.route(re.compile(r".*/api/jobs/hop\d+.*"), self.job)

    def tasks(self, route: Route) -> None:
        real = get_json(f"{self.base}/api/tasks")
        route.fulfill(json=[*real, {"kind": "hop", "title": "hop", "description": HopSpec.__doc__,
                                    "spec_schema": HopSpec.model_json_schema()}])

    def submit(self, route: Route) -> None:
        if route.request.method != "POST" or route.request.post_data_json.get("kind") != "hop":
            return route.fallback()
        body = route.request.post_data_json
        self.sent.append(body)
        try:
            spec = HopSpec.model_validate(body)
        except ValidationError as err:
            detail = [{"loc": list(e["loc"]), "field": ".".join(map(str, e["loc"])),
                       "msg": e["msg"].replace("Input should be", "must be"), "type": e["type"]} for e in err.errors()]
            return route.fulfill(status=422, json={"message": "; ".join(d["msg"] for d in detail), "detail": detail})
        now = datetime.now(UTC).isoformat()
        status = "running" if self.running else "succeeded"
        job = {"id": f"hop{len(self.jobs) + 1:04d}", "kind": "hop", "status": status, "created_at": now,
               "started_at": now, "finished_at": now,
               "progress": {"iteration": 3, "objective": 10.0 / 3, "constraint_violation": 1e-3},
               "error": None, "spec": body}
        self.jobs[job["id"]] = (job, hop_motion(spec))
        route.fulfill(status=202, json=job)

    def job(self, route: Route) -> None:
        path = route.request.url.split("/api/jobs/")[1].split("?")[0]
        job_id, _, rest = path.partition("/")
        job, motion = self.jobs[job_id]
        if rest == "events":  # progress so far; the stream ends without a status (the page polls on)
            events = "".join(f"id: {i}\nevent: progress\ndata: " + json.dumps(
                {"iteration": i, "objective": 10.0 / i, "constraint_violation": 10.0 ** -i, "message": ""}) + "\n\n"
                for i in (1, 2, 3))
            return route.fulfill(body=events, content_type="text/event-stream")
        if rest == "cancel":
            job.update(status="cancelled", finished_at=datetime.now(UTC).isoformat(),
                       error={"code": "cancelled", "message": "cancelled while running", "details": None})
        route.fulfill(json=motion if rest == "result" else job)


@pytest.fixture
def stand_in(page: Page, physanim_server) -> StandIn:
    return StandIn(page, physanim_server.url)


def test_a_new_kind_gets_form_phases_poses_handles_and_warm_started_resolves(page: Page, stand_in, console_errors,
                                                                            artifacts):
    page.goto("/?autosolve=0")
    expect(page.get_by_label("task kind").locator("option[value=hop]")).to_have_count(1)
    page.get_by_label("task kind").select_option("hop")
    page.wait_for_timeout(300)
    assert stand_in.sent == []  # picking a kind solves nothing
    page.get_by_role("button", name="Solve", exact=True).click()
    first = wait_for_new_motion(page, None)
    assert stand_in.sent[-1] == HopSpec(kind="hop").model_dump(mode="json")  # the schema's defaults, all of them
    assert "warm_start" not in stand_in.sent[-1] or stand_in.sent[-1]["warm_start"] is None  # nothing to warm from

    # The form from the schema, the model picker from GET /api/models.
    expect(page.locator("[data-field='target.x'] label")).to_contain_text("m")
    expect(page.locator("[data-field='phases.1.duration'] input")).to_have_value("0.3")
    expect(page.get_by_label("model", exact=True)).to_have_value("luxo")

    # Phases on the timeline; drag the end of the first stance to the right with the mouse.
    boundaries = page.locator(".phase-boundary")
    expect(boundaries).to_have_count(3)
    expect(page.locator(".phase").first).to_contain_text("stance")
    strip = page.locator(".phase-strip").bounding_box()
    b = boundaries.first.bounding_box()
    x, y = b["x"] + b["width"] / 2, b["y"] + b["height"] / 2
    assert abs((x - strip["x"]) / strip["width"] - 0.4) < 0.02  # 0.4 s of 1.0 s
    page.mouse.move(x, y)
    page.mouse.down()
    page.mouse.move(x + 0.1 * strip["width"], y, steps=6)
    page.mouse.up()
    second = wait_for_new_motion(page, first["id"])
    sent = stand_in.sent[-1]
    assert abs(sent["phases"][0]["duration"] - 0.5) < 0.01, sent["phases"]
    assert [p["duration"] for p in sent["phases"][1:]] == [0.3, 0.3]  # the later phases keep theirs
    assert sent["warm_start"] == first["id"]                          # warm-started from the current job
    assert abs(state(page, "motion")["times"][-1] - (sent["phases"][0]["duration"] + 0.6)) < 1e-9

    # Undo restores the duration and reopens the first job, which holds that spec's answer: no solve.
    page.mouse.click(5, 5)
    page.keyboard.press("Control+z")
    third = wait_for_new_motion(page, second["id"])
    assert third["id"] == first["id"] and len(stand_in.sent) == 2
    assert state(page, "spec")["phases"][0]["duration"] == 0.4

    # Pose the keyframe with a slider: the pose shows while sliding, one solve on release.
    knee = page.get_by_role("slider", name="knee", exact=True)  # the pose panel's (the form has its own)
    expect(knee).to_have_value("0.3")
    knee.scroll_into_view_if_needed()
    box = knee.bounding_box()
    ky = box["y"] + box["height"] / 2
    page.mouse.move(box["x"] + box["width"] * (0.3 + math.pi) / (2 * math.pi), ky)
    page.mouse.down()
    page.mouse.move(box["x"] + box["width"] * 0.8, ky, steps=5)
    assert page.evaluate("physanim.viewport.scene.getObjectByName('pose-preview') !== undefined")
    head_preview = page.evaluate("""physanim.viewport.scene.getObjectByName('pose-preview')
        .children.find((c) => c.userData.body === 'head').position.toArray()""")
    slid = float(knee.input_value())
    assert slid > 0.3 + 1.0, slid
    page.mouse.up()
    fourth = wait_for_new_motion(page, third["id"])
    knee_sent = stand_in.sent[-1]["keyframes"][0]["pose"]["knee"]
    assert knee_sent == round(slid, 4), (knee_sent, slid)
    assert stand_in.sent[-1]["keyframes"][0]["time"] == 0.2
    assert page.evaluate("physanim.viewport.scene.getObjectByName('pose-preview')") is None
    # the preview was luxo at that pose: its head where physanim's kinematics put it
    q = {n: np.interp(0.2, state(page, "motion")["times"], v) for n, v in state(page, "motion")["coordinates"].items()}
    q_row = np.array([[q[n] for n in LUXO.coordinate_names()]])
    q_row[0, LUXO.coordinate_names().index("knee")] = slid
    assert np.allclose(head_preview, body_poses(LUXO, q_row)["head"][0][0], atol=1e-6)

    # Contact arrows: the toe's from Motion.contacts, the heel's from the model's contact point.
    page.evaluate("physanim.seek(0)")
    arrows = page.evaluate("""physanim.viewport.current.arrowsGroup.children.map((a) => ({
        point: a.userData.point, visible: a.visible, at: a.position.toArray(), force: a.userData.force }))""")
    motion = state(page, "motion")
    by_point = {a["point"]: a for a in arrows}
    assert set(by_point) == {"toe", "heel"}
    assert np.allclose(by_point["toe"]["at"], motion["contacts"]["toe"]["position"][0], atol=1e-6)
    assert np.allclose(by_point["toe"]["force"], [0.2 * 2 * 9.81 * 1.7, 2 * 9.81 * 1.7, 0], atol=1e-4)
    heel = np.array(motion["bodies"]["base"]["position"][0]) + [-0.1, 0, 0]
    assert np.allclose(by_point["heel"]["at"], heel, atol=1e-6)
    expect(page.locator("#plots")).to_contain_text("contact:toe:normal")

    # The model picker edits the spec's model; the target handle, dragged, edits target.x.
    page.get_by_label("model", exact=True).select_option("hopper")
    fifth = wait_for_new_motion(page, fourth["id"])
    assert stand_in.sent[-1]["model"] == "hopper" and stand_in.sent[-1]["warm_start"] == fourth["id"]
    drag_arrow(page, "X", moves=10, step_px=6)
    wait_for_new_motion(page, fifth["id"])
    assert stand_in.sent[-1]["target"]["x"] > 0.6 + 0.03
    assert abs(state(page, "motion")["bodies"]["base"]["position"][-1][0] - stand_in.sent[-1]["target"]["x"]) < 1e-9
    page.evaluate("physanim.seek(0.5)")
    page.wait_for_timeout(200)
    page.locator(".app").screenshot(path=str(artifacts / "generic-kind-edited.png"))

    # A bound the schema states, broken in the form: the message is next to target.x.
    field = page.locator("[data-field='target.x']")
    field.locator("input").fill("9")
    field.locator("input").press("Enter")
    expect(field.locator(".field-error")).to_contain_text("less than or equal to 2")
    assert unexpected(console_errors, allowed=("422",)) == []
    assert json.loads(json.dumps(stand_in.sent[-1]))["target"]["x"] == 9


def test_progress_streams_in_and_cancel_stops_the_job(page: Page, stand_in, console_errors):
    stand_in.running = True
    page.goto("/?autosolve=0")
    page.get_by_label("task kind").select_option("hop")
    page.get_by_role("button", name="Solve", exact=True).click()
    progress = page.locator(".progress")
    expect(progress.locator(".p-iteration")).to_have_text("3")
    expect(progress.locator(".p-violation")).to_have_text("0.001")
    expect(progress.locator(".p-objective")).to_have_text("3.333")
    expect(page.locator(".status-badge")).to_have_text("running")
    assert page.evaluate("physanim.jobHistory !== undefined")
    assert page.evaluate("document.querySelector('.progress-chart canvas') !== null")
    page.get_by_role("button", name="Cancel").click()
    expect(page.locator(".status-badge")).to_have_text("cancelled")
    expect(page.locator(".job-error")).to_contain_text("cancelled while running")
    expect(page.get_by_role("button", name="Cancel")).to_be_disabled()
    assert stand_in.jobs["hop0001"][0]["status"] == "cancelled"
    assert state(page, "motion") is None
    assert unexpected(console_errors) == []
