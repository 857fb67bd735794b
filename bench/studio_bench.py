"""The studio in headless Chromium: playback of a 15-body motion of 2 000 samples with its plots
shown, and the time until the page is interactive after loading from localhost.

The Motion is physanim's humanoid (15 bodies, 33 coordinates, 21 actuators, 8 contact points)
walking in place of a solve: a gait of sinusoidal joint angles, posed by physanim's own
kinematics (body_poses, contact_points_world), with torques and contact forces as smooth series.
It is stored as a finished job, so the page fetches it from the server exactly as a result.

Figures, each the median of a few runs in one process, beside a reference in the same run:
- frames per second while playing (viewport, trails, contact arrows, three uPlot charts with
  their cursors, the timeline readout), and the same figure for a bare three.js page drawing 15
  boxes with the same renderer settings (the ratio shows what the studio costs over the renderer);
- time from navigation start until the page is interactive (its handlers are attached), in a
  fresh browser context (nothing cached), and until the 2 000-sample motion is shown, with the
  Motion as JSON and packed;
- the size on the wire of that Motion as JSON and packed (bytes the browser received).

Goals: >= 55 fps, interactive < 1 s. Usage: .venv/bin/python bench/studio_bench.py [--seconds S]
(it needs Debian's chromium and frontend/node_modules).
"""

import argparse
import json
import math
import os
import socket
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import httpx
import numpy as np
from playwright.sync_api import sync_playwright

from physanim.dynamics import body_poses, contact_points_world
from physanim.jobs.store import JobStore
from physanim.models import load_model

REPO = Path(__file__).resolve().parents[1]
CHROMIUM = "/usr/bin/chromium"
ARGS = ["--no-sandbox", "--disable-gpu", "--use-gl=angle", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
        "--disable-quic", "--no-first-run", "--disable-background-networking", "--disable-component-update"]
SAMPLES = 2000
DURATION_S = 8.0


def create_bench_app():  # noqa: ANN201 (uvicorn factory)
    """The app with the packed-result route wired the way the lead is asked to wire it."""
    from physanim.api.app import create_app
    from physanim.api.routes import packed

    app = create_app()
    app.include_router(packed.router, prefix="/api")
    app.router.routes.insert(0, app.router.routes.pop())  # before jobs' own result route and the page mount
    return app


def humanoid_walk(samples: int = SAMPLES, duration: float = DURATION_S) -> dict:
    model = load_model("humanoid")
    names = model.coordinate_names()
    t = np.linspace(0.0, duration, samples)
    phase = 2 * math.pi * t / 1.1  # one stride in 1.1 s
    q = np.zeros((samples, len(names)))
    col = {n: k for k, n in enumerate(names)}

    def swing(joint: str, angle: np.ndarray, axis: int = 2) -> None:  # ball joint about a body axis
        q[:, col[f"{joint}_qw"]] = np.cos(angle / 2)
        q[:, col[f"{joint}_q{'xyz'[axis]}"]] = np.sin(angle / 2)

    q[:, col["root_x"]] = 1.2 * t
    q[:, col["root_y"]] = 0.98 + 0.03 * np.cos(2 * phase)
    q[:, col["root_qw"]] = 1.0
    swing("waist", 0.08 * np.sin(phase), axis=1)
    swing("shoulder_l", 0.5 * np.sin(phase))
    swing("shoulder_r", -0.5 * np.sin(phase))
    swing("hip_l", -0.45 * np.sin(phase))
    swing("hip_r", 0.45 * np.sin(phase))
    q[:, col["elbow_l"]] = 0.5 + 0.3 * np.sin(phase)
    q[:, col["elbow_r"]] = 0.5 - 0.3 * np.sin(phase)
    q[:, col["knee_l"]] = -0.6 * (1 + np.sin(phase + 1.2)) / 2
    q[:, col["knee_r"]] = -0.6 * (1 + np.sin(phase + 1.2 + math.pi)) / 2
    q[:, col["ankle_l"]] = 0.2 * np.sin(phase)
    q[:, col["ankle_r"]] = -0.2 * np.sin(phase)
    poses = body_poses(model, q)
    points = contact_points_world(model, q)
    forces = {a.name: (10 * np.sin(phase + k)).tolist() for k, a in enumerate(model.actuators)}
    contacts = {}
    for name, p in points.items():
        load = np.clip(0.05 - p[:, 1], 0, None) * 4e3  # a stiff floor under what sinks below 5 cm
        forces[f"contact:{name}:normal"] = load.tolist()
        forces[f"contact:{name}:tangent_x"] = (0.3 * load * np.sin(phase)).tolist()
        forces[f"contact:{name}:tangent_z"] = (0.05 * load).tolist()
        body = next(b.name for b in model.bodies if any(c.name == name for c in b.contacts))
        contacts[name] = {"body": body, "position": p.tolist()}
    return {
        "kind": "bench", "times": t.tolist(),
        "coordinates": {n: q[:, k].tolist() for k, n in enumerate(names)},
        "forces": forces,
        "bodies": {b: {"position": p.tolist(), "quaternion": r.tolist()} for b, (p, r) in poses.items()},
        "contacts": contacts,
        "model": model.display().model_dump(mode="json"),
        "solver": {"name": "bench", "status": "succeeded", "return_status": "synthetic gait", "iterations": 0,
                   "objective": None, "constraint_violation": None, "wall_time_s": 0.0},
        "validity": {}, "handles": [], "violated_constraints": [],
    }


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def start_server(data_dir: Path) -> tuple[subprocess.Popen, str]:
    port = free_port()
    env = {**os.environ, "PHYSANIM_DATA_DIR": str(data_dir)}
    proc = subprocess.Popen([sys.executable, "-m", "uvicorn", "studio_bench:create_bench_app", "--factory",
                             "--app-dir", str(REPO / "bench"), "--host", "127.0.0.1", "--port", str(port),
                             "--log-level", "warning"], cwd=REPO, env=env)
    url = f"http://127.0.0.1:{port}"
    for _ in range(300):
        try:
            if httpx.get(f"{url}/api/health", timeout=1).status_code == 200:
                return proc, url
        except httpx.HTTPError:
            time.sleep(0.1)
    proc.kill()
    raise RuntimeError("the server did not start")


def store_result(data_dir: Path, motion: dict) -> str:
    """A finished job whose result is `motion`, written straight into the server's store."""
    store = JobStore(f"sqlite:///{data_dir / 'physanim.sqlite3'}")
    job = store.create("bench", {"kind": "bench"})
    store.claim(job.id, "bench")
    store.finish(job.id, "succeeded", motion_json=json.dumps(motion, separators=(",", ":")))
    store.close()
    return job.id


# Counts frames (requestAnimationFrame) for `seconds` of playback: the studio's own, or a bare page's.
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
  const gaps = times.slice(1).map((t, i) => t - times[i]).sort((a, b) => a - b);
  return { fps: (times.length - 1) / ((times.at(-1) - times[0]) / 1000), p95_ms: gaps[Math.floor(gaps.length * 0.95)] };
}"""

# The reference: the same three.js drawing 15 lit boxes into a canvas of the studio's view size,
# with the studio's antialiasing choice, and nothing else (no floor, shadows, DOM or plots): the
# ceiling of the renderer on this machine, in this run.
REFERENCE_HTML = """<!doctype html><html><body style="margin:0"><script type="importmap">
{"imports": {"three": "/node_modules/three/build/three.module.js"}}</script>
<script type="module">
import * as THREE from 'three';
const aa = new URLSearchParams(location.search).get('aa') === '1';
const r = new THREE.WebGLRenderer({ antialias: aa, preserveDrawingBuffer: true });
r.setSize(1080, 560);
document.body.append(r.domElement);
const scene = new THREE.Scene();
scene.background = new THREE.Color(0x14171c);
const cam = new THREE.PerspectiveCamera(40, 1080 / 560, 0.01, 100);
cam.position.set(1, 1.5, 5); cam.lookAt(0, 1, 0);
scene.add(new THREE.HemisphereLight(0xbfd4ff, 0x20242b, 1.1));
const sun = new THREE.DirectionalLight(0xffffff, 2.2); sun.position.set(2, 5, 3); scene.add(sun);
const boxes = Array.from({ length: 15 }, (_, i) => {
  const m = new THREE.Mesh(new THREE.BoxGeometry(0.15, 0.3, 0.15), new THREE.MeshStandardMaterial({ color: 0x8aa4c8 }));
  m.position.set((i % 5) * 0.3 - 0.6, 0.3 + Math.floor(i / 5) * 0.4, 0); scene.add(m); return m;
});
const loop = (t) => {
  boxes.forEach((b, i) => { b.rotation.y = t / 500 + i; });
  r.render(scene, cam);
  requestAnimationFrame(loop);
};
requestAnimationFrame(loop);
</script></body></html>"""


def fresh_page(browser):  # noqa: ANN001, ANN201
    ctx = browser.new_context(viewport={"width": 1440, "height": 900})  # a fresh context: nothing cached
    return ctx, ctx.new_page()


def play_fps(page, seconds: float) -> dict:  # noqa: ANN001
    page.evaluate("physanim.play()")
    page.wait_for_timeout(1500)  # the resolution settles
    r = page.evaluate(FPS_JS, seconds)
    assert page.evaluate("physanim.state.playing"), "playback stopped"
    r["pixel_ratio"] = page.evaluate("physanim.viewport.stats.pixelRatio")
    return r


def measure(url: str, job_id: str, seconds: float, runs: int) -> dict:
    keys = ("interactive_ms", "shown_json_ms", "shown_packed_ms", "fps", "fps_p95_ms", "pixel_ratio", "fps_full_res",
            "reference_fps")
    out: dict = {k: [] for k in keys}
    out["wire_bytes"] = {}
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=ARGS)
        for _ in range(runs):  # interleaved, so every figure sees the same machine
            ctx, page = fresh_page(browser)
            page.goto(f"{url}/?autosolve=0")
            page.wait_for_function("window.physanim?.state?.ready === true")
            out["interactive_ms"].append(page.evaluate(
                "performance.getEntriesByName('physanim-interactive')[0].startTime"))
            out["antialias"] = page.evaluate("physanim.viewport.stats.antialias")
            out["software_renderer"] = page.evaluate("physanim.viewport.stats.software")
            ctx.close()
            for fmt in ("json", "packed"):
                ctx, page = fresh_page(browser)
                sizes = []
                page.on("requestfinished", lambda r, sizes=sizes: sizes.append(r.sizes()["responseBodySize"])
                        if "/result" in r.url else None)
                page.goto(f"{url}/?job={job_id}&format={fmt}" + ("&fullres=1" if fmt == "json" else ""))
                page.wait_for_function("performance.getEntriesByName('physanim-motion-shown').length > 0",
                                       timeout=120_000)
                out[f"shown_{fmt}_ms"].append(page.evaluate(
                    "performance.getEntriesByName('physanim-motion-shown')[0].startTime"))
                page.wait_for_timeout(200)
                out["wire_bytes"][fmt] = sizes[-1] if sizes else None
                r = play_fps(page, seconds)
                if fmt == "packed":  # dynamic resolution (the default)
                    out["fps"].append(r["fps"])
                    out["fps_p95_ms"].append(r["p95_ms"])
                    out["pixel_ratio"].append(r["pixel_ratio"])
                else:
                    out["fps_full_res"].append(r["fps"])
                ctx.close()
            ctx, page = fresh_page(browser)
            page.route("**/bench-reference.html*",
                       lambda route: route.fulfill(body=REFERENCE_HTML, content_type="text/html"))
            page.goto(f"{url}/bench-reference.html?aa={'1' if out['antialias'] else '0'}")
            page.wait_for_timeout(1000)
            out["reference_fps"].append(page.evaluate(FPS_JS, seconds)["fps"])
            ctx.close()
        browser.close()
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=4.0, help="playback measured per run (s)")
    parser.add_argument("--runs", type=int, default=3)
    args = parser.parse_args()
    motion = humanoid_walk()
    with tempfile.TemporaryDirectory() as tmp:
        data = Path(tmp)
        proc, url = start_server(data)
        try:
            job_id = store_result(data, motion)
            raw = measure(url, job_id, args.seconds, args.runs)
        finally:
            proc.terminate()
            proc.wait(timeout=15)
    text = json.dumps(motion, separators=(",", ":"))
    med = statistics.median
    wire = raw["wire_bytes"]
    result = {
        "motion": {"bodies": len(motion["bodies"]), "samples": len(motion["times"]),
                   "series": len(motion["coordinates"]) + len(motion["forces"])},
        "software_renderer": raw["software_renderer"], "antialias": raw["antialias"],
        "fps": round(med(raw["fps"]), 1), "fps_p95_frame_ms": round(med(raw["fps_p95_ms"]), 1),
        "pixel_ratio_while_playing": med(raw["pixel_ratio"]),
        "fps_full_resolution": round(med(raw["fps_full_res"]), 1),
        "reference_fps": round(med(raw["reference_fps"]), 1),
        "fps_ratio_to_reference": round(med(raw["fps"]) / med(raw["reference_fps"]), 3),
        "interactive_ms": round(med(raw["interactive_ms"])),
        "motion_shown_ms": {"json": round(med(raw["shown_json_ms"])), "packed": round(med(raw["shown_packed_ms"]))},
        "wire_bytes": wire, "json_bytes_serialized_here": len(text),
        "runs": raw,
    }
    print(json.dumps(result, indent=1))
    rows = [
        ("playback, 15 bodies x 2 000 samples, 3 plots",
         f"{result['fps']} fps (p95 frame {result['fps_p95_frame_ms']} ms, pixel ratio "
         f"{result['pixel_ratio_while_playing']})", ">= 55 fps"),
        ("same, full resolution while playing", f"{result['fps_full_resolution']} fps", ""),
        ("reference: bare three.js, 15 boxes", f"{result['reference_fps']} fps",
         f"studio / reference = {result['fps_ratio_to_reference']}"),
        ("interactive after load (cold, localhost)", f"{result['interactive_ms']} ms", "< 1000 ms"),
        ("load to motion shown, JSON", f"{result['motion_shown_ms']['json']} ms", ""),
        ("load to motion shown, packed", f"{result['motion_shown_ms']['packed']} ms", ""),
        ("Motion on the wire, JSON", f"{(wire.get('json') or 0) / 1e6:.2f} MB", ""),
        ("Motion on the wire, packed", f"{(wire.get('packed') or 0) / 1e6:.2f} MB",
         f"{(wire.get('json') or 1) / (wire.get('packed') or 1):.1f}x smaller"),
    ]
    width = max(len(r[0]) for r in rows)
    print()
    for name, value, note in rows:
        print(f"{name:<{width}}  {value:<48} {note}")


if __name__ == "__main__":
    main()
