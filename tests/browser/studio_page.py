"""What the studio's browser tests share: waiting for motions, reading the page's state, the
server's jobs, pixels of the canvas, and glTF files read back in plain Python."""

import base64
import json
import struct
import time
import urllib.request

from playwright.sync_api import Locator, Page
from support import synthetic_motion  # noqa: F401 (the browser tests take it from here)

SOLVE_TIMEOUT_MS = 120_000  # a bound for a hang: the suite runs on two processes, so jobs share the cores

# Pixel statistics of the viewport canvas (the renderer keeps its drawing buffer), and the
# colour around one page point.
CANVAS_STATS_JS = """(point) => {
  const c = document.querySelector('#viewport canvas');
  const t = document.createElement('canvas');
  t.width = c.width; t.height = c.height;
  const g = t.getContext('2d');
  g.drawImage(c, 0, 0);
  const data = g.getImageData(0, 0, c.width, c.height).data;
  const colors = new Set();
  for (let i = 0; i < data.length; i += 4 * 7) colors.add((data[i] << 16) | (data[i + 1] << 8) | data[i + 2]);
  let around = null;
  if (point) {
    const r = c.getBoundingClientRect();
    const x = Math.round((point.x - r.left) * c.width / r.width);
    const y = Math.round((point.y - r.top) * c.height / r.height);
    const p = g.getImageData(x - 2, y - 2, 5, 5).data;
    around = [];
    for (let i = 0; i < p.length; i += 4) around.push([p[i], p[i + 1], p[i + 2]]);
  }
  return { width: c.width, height: c.height, distinct: colors.size, around };
}"""


def wait_for_new_motion(page: Page, previous_job_id: str | None, timeout: int = SOLVE_TIMEOUT_MS) -> dict:
    """Waits until the page plays the result of a job other than `previous_job_id`; returns that job."""
    page.wait_for_function(
        """(prev) => { const s = window.physanim?.state;
             return s && s.job && s.motionJobId === s.jobId && s.jobId !== prev; }""",
        arg=previous_job_id, timeout=timeout)
    return page.evaluate("physanim.state.job")


def solve_in_page(page: Page, spec: dict, ready: str = "true", timeout: int = SOLVE_TIMEOUT_MS,
                  status: str = "succeeded") -> tuple[dict, dict]:
    """As a person does: open the studio, pick the spec's kind, type the spec into the JSON tab and press
    Solve; wait until the page plays that job's result and `ready` (JS over s = physanim.state) holds.
    Returns the job (asserted to end in `status`) and the motion."""
    page.goto("/?autosolve=0")
    page.wait_for_function("window.physanim?.state?.ready === true")
    page.get_by_label("task kind").select_option(spec["kind"])
    page.get_by_role("tab", name="JSON").click()
    page.locator(".spec-text").fill(json.dumps(spec))
    page.get_by_role("button", name="Solve", exact=True).click()
    page.wait_for_function(f"() => {{ const s = physanim.state; return s.jobId && s.motionJobId === s.jobId && "
                           f"({ready}); }}", timeout=timeout)
    job = state(page, "job")
    assert job["status"] == status, job
    return job, state(page, "motion")


def drag_arrow(page: Page, axis: str = "X", moves: int = 10, step_px: float = 6.0) -> None:
    """As a person drags the selected handle's gizmo arrow: press on it, move `moves` times by `step_px`
    CSS pixels to the right, release."""
    arrow = page.evaluate(f"physanim.gizmoArrow('{axis}')")
    assert arrow is not None, "the selected handle has no gizmo"
    page.mouse.move(arrow["x"], arrow["y"])
    page.mouse.down()
    for k in range(1, moves + 1):
        page.mouse.move(arrow["x"] + step_px * k, arrow["y"])
    page.mouse.up()


def commit_field(page: Page, field, text: str) -> None:
    """Select the field's text with the mouse, type over it and press Enter, as a person does."""
    field.click(click_count=3)
    page.keyboard.type(text)
    page.keyboard.press("Enter")


def state(page: Page, expr: str):
    return page.evaluate(f"physanim.state.{expr}")


def get_json(url: str) -> dict:
    with urllib.request.urlopen(url, timeout=10) as r:
        return json.load(r)


def submit_and_wait(base: str, spec: dict, timeout_s: float = 60) -> dict:
    """Solves a spec through the REST API (not the page) and returns the finished job."""
    req = urllib.request.Request(f"{base}/api/jobs", data=json.dumps(spec).encode(),
                                 headers={"Content-Type": "application/json"}, method="POST")
    with urllib.request.urlopen(req, timeout=10) as r:
        job = json.load(r)
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        job = get_json(f"{base}/api/jobs/{job['id']}")
        if job["status"] in ("succeeded", "infeasible", "failed", "cancelled"):
            return job
        time.sleep(0.1)
    raise TimeoutError(f"job {job['id']} did not finish in {timeout_s} s")


def unexpected(errors: list[str], allowed: tuple[str, ...] = ()) -> list[str]:
    """Console errors other than refused requests the test provoked on purpose: each of `allowed`
    is an HTTP status ("422") that Chromium's "Failed to load resource" line may name."""
    def expected(e: str) -> bool:
        return "Failed to load resource" in e and any(f"status of {code}" in e for code in allowed)
    return [e for e in errors if not expected(e)]


def hex_rgb(color: str) -> tuple[int, int, int]:
    return tuple(int(color[i:i + 2], 16) for i in (1, 3, 5))


def chroma(rgb) -> tuple[float, float, float]:
    total = sum(rgb) or 1
    return tuple(c / total for c in rgb)


# --- glTF, read without three.js ----------------------------------------------------------------
COMPONENTS = {5126: ("f", 4), 5125: ("I", 4), 5123: ("H", 2), 5121: ("B", 1)}
WIDTH = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4}


def gltf_accessor(gltf: dict, index: int) -> list:
    """The values of one accessor of a glTF file whose buffers are embedded data: URIs."""
    acc = gltf["accessors"][index]
    view = gltf["bufferViews"][acc["bufferView"]]
    uri = gltf["buffers"][view["buffer"]]["uri"]
    assert uri.startswith("data:"), "buffers are embedded"
    data = base64.b64decode(uri.split(",", 1)[1])
    fmt, size = COMPONENTS[acc["componentType"]]
    width = WIDTH[acc["type"]]
    start = view.get("byteOffset", 0) + acc.get("byteOffset", 0)
    stride = view.get("byteStride", size * width)
    rows = [struct.unpack_from(f"<{width}{fmt}", data, start + i * stride) for i in range(acc["count"])]
    return [r[0] if width == 1 else list(r) for r in rows]


def gltf_animation(gltf: dict) -> dict[tuple[str, str], tuple[list, list]]:
    """{(node name, 'translation' | 'rotation'): (times, values)} of the first animation."""
    anim = gltf["animations"][0]
    out = {}
    for ch in anim["channels"]:
        sampler = anim["samplers"][ch["sampler"]]
        node = gltf["nodes"][ch["target"]["node"]]["name"]
        times, values = gltf_accessor(gltf, sampler["input"]), gltf_accessor(gltf, sampler["output"])
        out[(node, ch["target"]["path"])] = (times, values)
    return out


def side_tab(page: Page, name: str) -> None:
    """Bring one of the side panel's tabs (Task, Results, Jobs, View) forward, as a person clicks it."""
    page.locator(f".side-tabs [data-side-tab={name.lower()}]").click()


def click_slider_at(page: Page, slider: Locator, value: float) -> None:
    """As a person clicks a range input's track where `value` lies (the thumb jumps there, and the
    release commits it)."""
    box = slider.bounding_box()
    lo, hi = float(slider.get_attribute("min")), float(slider.get_attribute("max"))
    thumb = 8  # px: the thumb's centre runs from half its width to the width less that
    x = box["x"] + thumb + (box["width"] - 2 * thumb) * (value - lo) / (hi - lo)
    page.mouse.click(x, box["y"] + box["height"] / 2)
