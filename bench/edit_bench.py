"""Editing in the studio, in headless Chromium against `physanim serve` (embedded engine): the time
from releasing an edit to the new motion playing, and the frame rate while a solve streams iterates.

Rows, each the median of --repeats edits (one unrecorded edit first), beside the reference in the
same run, the server's own time for that job:
(a) Luxo jump (examples/jump_default.json): the target marker's X arrow dragged by about 0.05 m,
    right then left (one pixel of drift a drag, so no edit comes back to a spec already answered,
    which the page would reopen without solving), warm-started from the motion on screen;
(b) spacetime pendulum swing-up (tests/browser/test_constraints_panel.py's spec) with a pose
    constraint added at 1 s: its hinge slider's thumb dragged 6 px right, then 5 px left (0.04 rad
    a pixel), warm-started;
(c) the jump's base mass scale slider over the scene: its thumb dragged 6 px right, then 5 px left
    (0.0375 a pixel), each value new. Until 2026-12-25 the server built a new solver for each changed
    lamp; the factor is now a value of the problem (spacetime `mass_scales`), so the edit re-solves warm.
Page latency is from the mouse-up (a capturing `pointerup` listener, performance.now()) until the
first frame after the page's `motion` event for the new job (state.motionJobId === state.jobId;
a requestAnimationFrame then a zero timeout). The server's part is the job's created_at to
finished_at (GET /api/jobs/{id}), and of it the result's solver.setup_s (building the solver) and
solver.wall_time_s (IPOPT); the rest is split on the page's clock (server times are wall clock,
same machine, mapped with performance.timeOrigin): release to the job created on the server,
finished to the page told (its event stream), told to the result's bytes in (resource timing),
bytes to the `motion` handlers done (unpacking, scene, plots, timeline), and then the frame.

(2) Frame rate while live solving: a cold two-hop jump (tests/browser/test_live_iterates.py's spec,
its base mass nudged every repeat so no earlier answer is reused; it starts cold), in a fresh page, counting
requestAnimationFrame callbacks between the first iterate and the result, and the iterates drawn;
the reference is the same page playing the finished motion afterwards, idle.

Goal (issue 18): < 300 ms from release to the new motion playing, solve included.
Usage: .venv/bin/python bench/edit_bench.py [--repeats 7] [--rows a,b,c,fps] (Debian's chromium).
"""

import argparse
import json
import os
import socket
import statistics
import subprocess
import sys
import tempfile
import time
from datetime import datetime
from pathlib import Path

import httpx
from playwright.sync_api import Page, sync_playwright

REPO = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(REPO / "tests"), str(REPO / "tests" / "browser")]
from studio_page import solve_in_page, wait_for_new_motion  # noqa: E402

CHROMIUM = "/usr/bin/chromium"
ARGS = ["--no-sandbox", "--disable-gpu", "--use-gl=angle", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
        "--disable-quic", "--no-first-run", "--disable-background-networking", "--disable-component-update",
        "--disable-sync"]
TIMEOUT_MS = 240_000
JUMP = json.loads((REPO / "examples" / "jump_default.json").read_text())
SWING_UP = {"kind": "spacetime", "model": "pendulum", "phases": [{"name": "swing", "steps": 20, "duration": 2.0}],
            "constraints": [
                {"type": "pose", "name": "hanging", "at": "start", "q": {"hinge": 0.0}, "v": {"hinge": 0.0}},
                {"type": "pose", "name": "up", "at": "end", "q": {"hinge": 3.14159}, "v": {"hinge": 0.0}}]}
LIVE = {"kind": "jump", "model": "luxo", "target": {"x": 0.5}, "hops": 2, "steps": 80}

# What the page did when: pointer releases, submissions, each job's first and final state seen,
# iterates, motions (and the frame after each).
RECORD_JS = """() => {
  performance.setResourceTimingBufferSize(100000);
  const r = window.__eb = { ups: [], jobs: {}, motions: [], iterates: [] };
  window.addEventListener('pointerup', () => r.ups.push(performance.now()), true);
  const FINAL = ['succeeded', 'infeasible', 'failed', 'cancelled'];
  physanim.bus.on('job', (j) => {
    if (!j.id) return;
    const now = performance.now();
    const e = r.jobs[j.id] ??= { known: now };
    if (FINAL.includes(j.status) && e.final == null) e.final = now;
  });
  physanim.bus.on('iterate', ({ job }) => r.iterates.push({ job: job.id, at: performance.now() }));
  physanim.bus.on('motion', ({ job }) => {
    const e = { job: job.id, at: performance.now(), raf: null, frame: null };
    r.motions.push(e);
    requestAnimationFrame(() => { e.raf = performance.now(); setTimeout(() => { e.frame = performance.now(); }); });
  });
}"""

TIMELINE_JS = """([up, id]) => {
  const r = window.__eb;
  const m = r.motions.find((x) => x.job === id);
  const res = performance.getEntriesByType('resource').filter((e) => e.name.includes(`/api/jobs/${id}/result`)).at(-1);
  return { up: r.ups[up], known: r.jobs[id]?.known, final: r.jobs[id]?.final, motion: m?.at, raf: m?.raf,
           frame: m?.frame,
           result_start: res?.startTime, result_end: res?.responseEnd, result_bytes: res?.encodedBodySize,
           origin: performance.timeOrigin };
}"""

FRAMES_JS = """() => {
  const f = window.__frames = [];
  window.__stopFrames = false;
  const tick = (t) => { f.push(t); if (!window.__stopFrames) requestAnimationFrame(tick); };
  requestAnimationFrame(tick);
}"""

FPS_JS = """async (seconds) => {
  const times = [];
  await new Promise((done) => {
    const start = performance.now();
    const tick = (now) => {
      times.push(now);
      if (now - start < seconds * 1000) requestAnimationFrame(tick); else done();
    };
    requestAnimationFrame(tick);
  });
  const gaps = times.slice(1).map((t, i) => t - times[i]);
  return { fps: (times.length - 1) / ((times.at(-1) - times[0]) / 1000), max_gap_ms: Math.max(...gaps) };
}"""


def load() -> str:
    return " ".join(f"{x:.2f}" for x in os.getloadavg())


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def start_server(data_dir: Path) -> tuple[subprocess.Popen, str]:
    """`physanim serve` as a person starts it, the embedded engine (jobs in this server's processes)."""
    port = free_port()
    env = {**os.environ, "PHYSANIM_DATA_DIR": str(data_dir), "PHYSANIM_ENGINE": "embedded"}
    log = open(data_dir / "server.log", "ab")  # noqa: SIM115 (lives as long as the server)
    proc = subprocess.Popen([sys.executable, "-m", "physanim.cli", "serve", "--host", "127.0.0.1", "--port", str(port)],
                            cwd=REPO, env=env, stdout=log, stderr=subprocess.STDOUT)
    url = f"http://127.0.0.1:{port}"
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline:
        if proc.poll() is not None:
            raise RuntimeError((data_dir / "server.log").read_text()[-2000:])
        try:
            if httpx.get(f"{url}/api/health", timeout=1).status_code == 200:
                return proc, url
        except httpx.HTTPError:
            pass
        time.sleep(0.1)
    proc.kill()
    raise RuntimeError("the server did not start")


def epoch_ms(stamp: str) -> float:
    return datetime.fromisoformat(stamp.replace("Z", "+00:00")).timestamp() * 1000


class Reopened(RuntimeError):
    """The edit came back to a spec a job answered already: the page reopened that job, nothing was solved."""


class Editor:
    """One page's edits, each timed from the release to the new motion's first frame."""

    def __init__(self, page: Page, url: str) -> None:
        self.page, self.url, self.seen = page, url, set()
        page.evaluate(RECORD_JS)

    def edits(self, act, repeats: int) -> list[dict]:  # noqa: ANN001
        """repeats + 1 edits (the first unrecorded), act(k, nudge) making the k-th; an edit that only reopened
        an answered spec is made again 2 px further."""
        out = []
        for k in range(repeats + 1):
            for nudge in (0, 2, 4, 6):
                before = self.page.evaluate("physanim.state.spec")
                try:
                    r = self.edit(lambda k=k, nudge=nudge: act(k, nudge))
                    break
                except Reopened:
                    continue
            else:
                raise RuntimeError("every edit reopened an answered spec")
            r["spec_before"], r["spec"] = before, self.page.evaluate("physanim.state.lastSubmittedSpec")
            r["nudge_px"] = nudge
            if k:
                out.append(r)
        return out

    def start(self, job_id: str) -> None:
        self.job_id = job_id
        self.seen.add(job_id)

    def edit(self, act) -> dict:  # noqa: ANN001 (act: mouse actions that end in one release)
        page = self.page
        up = page.evaluate("__eb.ups.length")
        act()
        job = wait_for_new_motion(page, self.job_id, timeout=TIMEOUT_MS)
        if job["id"] in self.seen:
            self.job_id = job["id"]
            raise Reopened(job["id"])
        page.wait_for_function("id => __eb.motions.some((m) => m.job === id && m.frame != null)", arg=job["id"])
        t = page.evaluate(TIMELINE_JS, [up, job["id"]])
        server = httpx.get(f"{self.url}/api/jobs/{job['id']}", timeout=30).json()
        solver = httpx.get(f"{self.url}/api/jobs/{job['id']}/result", timeout=60).json()["solver"]
        self.start(job["id"])
        page.wait_for_timeout(500)  # the new motion plays a while before the next edit

        def at(stamp: str) -> float:  # a server time on the page's clock
            return epoch_ms(server[stamp]) - t["origin"]
        created, started, finished = at("created_at"), at("started_at"), at("finished_at")
        page_ms = t["frame"] - t["up"]
        job_ms = finished - created
        return {
            "job": job["id"], "status": server["status"], "warm_start": (server.get("spec") or {}).get("warm_start"),
            "priority": server.get("priority"), "page_ms": page_ms, "job_ms": job_ms,
            "queued_ms": started - created, "setup_ms": 1000 * (solver.get("setup_s") or 0.0),
            "ipopt_ms": 1000 * (solver.get("wall_time_s") or 0.0), "iterations": solver.get("iterations"),
            "rest_ms": page_ms - job_ms,
            "release_to_created_ms": created - t["up"], "finished_to_told_ms": t["final"] - finished,
            "told_to_result_in_ms": t["result_end"] - t["final"],
            "result_fetch_ms": t["result_end"] - t["result_start"],
            "result_in_to_handled_ms": t["motion"] - t["result_end"], "handled_to_frame_ms": t["frame"] - t["motion"],
            "handled_to_raf_ms": t["raf"] - t["motion"], "raf_to_frame_ms": t["frame"] - t["raf"],
            "release_to_known_ms": t["known"] - t["up"],
            "result_bytes": t["result_bytes"],
        }


def new_page(browser, url: str) -> tuple:  # noqa: ANN001
    ctx = browser.new_context(viewport={"width": 1440, "height": 900}, base_url=url)
    return ctx, ctx.new_page()


def drag_x(page: Page, dx: float, moves: int = 10) -> None:
    """As a person drags the selected handle's X arrow by dx CSS pixels (left when negative) and releases."""
    arrow = page.evaluate("physanim.gizmoArrow('X')")
    assert arrow is not None, "the selected handle has no gizmo"
    page.mouse.move(arrow["x"], arrow["y"])
    page.mouse.down()
    for k in range(1, moves + 1):
        page.mouse.move(arrow["x"] + dx * k / moves, arrow["y"])
    page.mouse.up()


def drag_thumb(page: Page, slider, dx: float, moves: int = 6) -> None:  # noqa: ANN001 (a Locator)
    """As a person drags a range input's thumb by dx CSS pixels and releases (a click beside the thumb would
    need 8 px or more; a click on it changes nothing)."""
    box = slider.bounding_box()
    lo, hi, v = (float(slider.get_attribute("min")), float(slider.get_attribute("max")),
                 float(slider.input_value()))
    thumb = 8  # px: the thumb's centre runs from half its width to the width less that
    x = box["x"] + thumb + (box["width"] - 2 * thumb) * (v - lo) / (hi - lo)
    y = box["y"] + box["height"] / 2
    page.mouse.move(x, y)
    page.mouse.down()
    for k in range(1, moves + 1):
        page.mouse.move(x + dx * k / moves, y)
    page.mouse.up()


def open_jump(browser, url: str) -> tuple:  # noqa: ANN001
    ctx, page = new_page(browser, url)
    job, _ = solve_in_page(page, JUMP, timeout=TIMEOUT_MS)
    editor = Editor(page, url)
    editor.start(job["id"])
    return ctx, page, editor


def row_jump_drag(browser, url: str, repeats: int) -> list[dict]:  # noqa: ANN001
    ctx, page, editor = open_jump(browser, url)
    motion = page.evaluate("physanim.state.motion")
    handle = next(h for h in motion["handles"] if "target.x" in h["bind"].values())
    page.evaluate(f"physanim.selectHandle({json.dumps(handle['name'])})")
    p = handle["position"]
    a, b = page.evaluate("(ps) => ps.map((q) => physanim.project(q))", [p, [p[0] + 0.05, p[1], p[2]]])
    px = round(abs(b["x"] - a["x"]))  # 0.05 m on screen
    out = editor.edits(lambda k, nudge: drag_x(page, (px if k % 2 == 0 else -px) + 1 + nudge), repeats)
    for r in out:
        r["moved_m"] = r["spec"]["target"]["x"] - r["spec_before"]["target"]["x"]
    ctx.close()
    return out


def row_mass(browser, url: str, repeats: int) -> list[dict]:  # noqa: ANN001
    ctx, page, editor = open_jump(browser, url)
    slider = page.locator(".scene-slider[data-path='base_mass_scale'] input")
    # 6 px right, 5 px left (0.0375 a pixel): a new value each time, between 1.04 and 1.45
    out = editor.edits(lambda k, nudge: drag_thumb(page, slider, (6 if k % 2 == 0 else -5) + nudge), repeats)
    ctx.close()
    return out


def row_pose(browser, url: str, repeats: int) -> list[dict]:  # noqa: ANN001
    ctx, page = new_page(browser, url)
    first, _ = solve_in_page(page, SWING_UP, timeout=TIMEOUT_MS)
    editor = Editor(page, url)
    editor.start(first["id"])
    page.evaluate("physanim.seek(1.02)")
    added = editor.edit(lambda: page.get_by_role("button", name="+ pose").click())  # a new structure: solved cold
    slider = page.locator("#poses input[data-coord=hinge]")
    # 6 px right, 5 px left (0.04 rad a pixel): a new value each time
    out = editor.edits(lambda k, nudge: drag_thumb(page, slider, (6 if k % 2 == 0 else -5) + nudge), repeats)
    ctx.close()
    out[0]["pose_added"] = added
    return out


def row_fps(browser, url: str, repeats: int, idle_s: float) -> list[dict]:  # noqa: ANN001
    out = []
    for k in range(repeats):
        ctx, page = new_page(browser, url)
        page.goto("/?autosolve=0")
        page.wait_for_function("window.physanim?.state?.ready === true")
        page.evaluate(RECORD_JS)
        spec = {**LIVE, "base_mass_scale": round(1.0 + 0.01 * (k + 1), 4)}  # a new answer, solved cold
        page.get_by_label("task kind").select_option("jump")
        page.get_by_role("tab", name="JSON").click()
        page.locator(".spec-text").fill(json.dumps(spec))
        page.evaluate(FRAMES_JS)
        page.get_by_role("button", name="Solve", exact=True).click()
        page.wait_for_function("() => { const s = physanim.state; return s.jobId && s.motionJobId === s.jobId; }",
                               timeout=TIMEOUT_MS)
        live = page.evaluate("""() => {
          window.__stopFrames = true;
          const id = physanim.state.jobId;
          const shown = __eb.motions.find((m) => m.job === id).at;
          const its = __eb.iterates.filter((i) => i.job === id).map((i) => i.at);
          const drawn = physanim.iterates.log.filter((d) => d.jobId === id && d.at < shown).length;
          const first = its.length ? its[0] : shown;
          const f = __frames.filter((t) => t >= first && t <= shown);
          const gaps = f.slice(1).map((t, i) => t - f[i]);
          return { job: id, received: its.length, drawn, live_s: (shown - first) / 1000,
                   fps: f.length > 1 ? (f.length - 1) / ((f.at(-1) - f[0]) / 1000) : null,
                   max_gap_ms: gaps.length ? Math.max(...gaps) : null };
        }""")
        page.wait_for_timeout(1500)  # the result playing, the resolution settled
        idle = page.evaluate(FPS_JS, idle_s)
        assert page.evaluate("physanim.state.playing"), "playback stopped"
        server = httpx.get(f"{url}/api/jobs/{live['job']}", timeout=30).json()
        solver = httpx.get(f"{url}/api/jobs/{live['job']}/result", timeout=60).json()["solver"]
        out.append({**live, "idle_fps": idle["fps"], "idle_max_gap_ms": idle["max_gap_ms"],
                    "iterations": solver.get("iterations"), "setup_ms": 1000 * (solver.get("setup_s") or 0),
                    "ipopt_ms": 1000 * (solver.get("wall_time_s") or 0), "status": server["status"]})
        ctx.close()
    return out


def med(rows: list[dict], key: str) -> float:
    return statistics.median(r[key] for r in rows if r.get(key) is not None)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--rows", default="a,b,c,fps", help="comma-separated: a (jump drag), b (pose), c (mass), fps")
    parser.add_argument("--idle-seconds", type=float, default=3.0, help="idle playback counted for the reference")
    args = parser.parse_args()
    wanted = args.rows.split(",")
    edits = {"a": ("(a) jump: target dragged ~0.05 m", row_jump_drag),
             "b": ("(b) spacetime pendulum: pose slider", row_pose),
             "c": ("(c) jump: base mass slider", row_mass)}
    results: dict = {"date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()), "cpus": os.cpu_count(), "rows": {}}
    with tempfile.TemporaryDirectory() as tmp:
        proc, url = start_server(Path(tmp))
        try:
            with sync_playwright() as p:
                browser = p.chromium.launch(executable_path=CHROMIUM, args=ARGS)
                for key in wanted:
                    before = load()
                    print(f"row {key}: load before {before}", flush=True)
                    if key == "fps":
                        rows = row_fps(browser, url, args.repeats, args.idle_seconds)
                    else:
                        rows = edits[key][1](browser, url, args.repeats)
                    after = load()
                    print(f"row {key}: load after {after}", flush=True)
                    results["rows"][key] = {"load_before": before, "load_after": after, "runs": rows}
                browser.close()
        finally:
            proc.terminate()
            proc.wait(timeout=30)
    print(json.dumps(results, indent=1))
    print(f"\n{results['date']}, {results['cpus']} CPUs, median of {args.repeats}; times in ms\n")
    print("| edit | release -> new motion drawn | server job | of it: build | IPOPT (iter.) | rest (page - job) "
          "| load before / after |")
    print("|---|---:|---:|---:|---:|---:|---|")
    for key, (name, _) in edits.items():
        if key not in results["rows"]:
            continue
        row = results["rows"][key]
        rs = row["runs"]
        lo, hi = min(r["page_ms"] for r in rs), max(r["page_ms"] for r in rs)
        print(f"| {name} | {med(rs, 'page_ms'):.0f} ({lo:.0f}-{hi:.0f}) | {med(rs, 'job_ms'):.0f} "
              f"| {med(rs, 'setup_ms'):.0f} "
              f"| {med(rs, 'ipopt_ms'):.0f} ({med(rs, 'iterations'):.0f}) | {med(rs, 'rest_ms'):.0f} "
              f"| {row['load_before'].split()[0]} / {row['load_after'].split()[0]} |")
    parts = [("release -> job created on the server", "release_to_created_ms"),
             ("queued on the server (created -> started)", "queued_ms"),
             ("job less build and IPOPT (process, spec, storing)", None),
             ("finished -> page told (event stream)", "finished_to_told_ms"),
             ("told -> result bytes in", "told_to_result_in_ms"),
             ("bytes in -> motion handled (unpack, scene, plots)", "result_in_to_handled_ms"),
             ("handled -> next animation frame begins", "handled_to_raf_ms"),
             ("that frame (render loop, plots) done", "raf_to_frame_ms")]
    keys = [k for k in edits if k in results["rows"]]
    if keys:
        print("\n| part (median ms) | " + " | ".join(keys) + " |")
        print("|---|" + "---:|" * len(keys))
        for name, k in parts:
            cells = []
            for key in keys:
                rs = results["rows"][key]["runs"]
                if k is None:
                    cells.append(f"{statistics.median(r['job_ms'] - r['setup_ms'] - r['ipopt_ms'] for r in rs):.0f}")
                else:
                    cells.append(f"{med(rs, k):.0f}")
            print(f"| {name} | " + " | ".join(cells) + " |")
    if "fps" in results["rows"]:
        row = results["rows"]["fps"]
        rs = row["runs"]
        print(f"\nlive solving (cold 2-hop jump, build {med(rs, 'setup_ms'):.0f} ms, "
              f"IPOPT {med(rs, 'ipopt_ms'):.0f} ms, "
              f"{med(rs, 'iterations'):.0f} iterations): {med(rs, 'fps'):.1f} fps over {med(rs, 'live_s'):.2f} s "
              f"(longest frame {med(rs, 'max_gap_ms'):.0f} ms), {med(rs, 'drawn'):.0f} iterates drawn of "
              f"{med(rs, 'received'):.0f} received; idle playback of the result: {med(rs, 'idle_fps'):.1f} fps "
              f"(longest frame {med(rs, 'idle_max_gap_ms'):.0f} ms); load {row['load_before'].split()[0]} / "
              f"{row['load_after'].split()[0]}")


if __name__ == "__main__":
    main()
