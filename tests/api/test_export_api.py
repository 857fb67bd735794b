"""GET /api/jobs/{id}/result?format=csv|bvh (api/routes/packed.py over a real job store) and `physanim solve
-o motion.csv|.bvh`: downloads named after the job, the job's model from its stored spec, and refusals in
words (a particle has no skeleton; an unknown format lists the known ones); and a BVH download posted back as
an inverse job's trajectory, over a live server."""

import csv
import io
import json
import time
from pathlib import Path

import httpx
import numpy as np
import pytest
from bvh import Bvh
from fastapi import FastAPI
from fastapi.testclient import TestClient
from support import synthetic_motion

from physanim import tasks
from physanim.api.errors import install_error_handlers
from physanim.api.routes import packed
from physanim.cli import main
from physanim.jobs.store import JobStore

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


@pytest.fixture
def client(tmp_path):
    store = JobStore(f"sqlite:///{tmp_path / 'jobs.sqlite3'}")
    store.migrate()
    app = FastAPI()
    install_error_handlers(app, list(tasks.KINDS))
    app.include_router(packed.router, prefix="/api")
    app.state.store = store
    yield TestClient(app), store
    store.close()


@pytest.fixture(scope="module")
def squat() -> tuple[dict, str]:
    spec = json.loads((EXAMPLES / "inverse_biped_squat.json").read_text())
    return spec, tasks.solve(tasks.parse_spec(spec)).motion.model_dump_json()


def finished_job(store: JobStore, spec: dict, motion_json: str) -> str:
    job = store.create(spec["kind"], spec)
    store.claim(job.id, "test")
    store.finish(job.id, "succeeded", motion_json=motion_json)
    return job.id


def test_csv_and_bvh_are_downloads_of_the_jobs_motion_with_its_model(client, squat) -> None:
    http, store = client
    job_id = finished_job(store, *squat)
    as_csv = http.get(f"/api/jobs/{job_id}/result", params={"format": "csv"})
    assert as_csv.status_code == 200 and as_csv.headers["content-type"].startswith("text/csv")
    assert as_csv.headers["content-disposition"] == f'attachment; filename="{job_id}.csv"'
    rows = list(csv.reader(io.StringIO(as_csv.text)))
    assert rows[0][:4] == ["t [s]", "base_x [m]", "base_y [m]", "base_theta [rad]"] and len(rows) == 1 + 101
    as_bvh = http.get(f"/api/jobs/{job_id}/result", params={"format": "bvh"})
    assert as_bvh.status_code == 200 and as_bvh.headers["content-type"] == "application/x-bvh"
    assert as_bvh.headers["content-disposition"] == f'attachment; filename="{job_id}.bvh"'
    reader = Bvh(as_bvh.text)
    assert reader.nframes == 101 and reader.get_joints_names()[:2] == ["base", "hip_l"]
    assert http.get(f"/api/jobs/{job_id}/result").json()["kind"] == "inverse"  # json as before


def test_bvh_of_a_particle_and_an_unknown_format_are_422_in_words(client) -> None:
    http, store = client
    particle = json.loads((EXAMPLES / "particle.json").read_text())
    job_id = finished_job(store, particle, json.dumps(synthetic_motion(5) | {"kind": "particle"}))
    r = http.get(f"/api/jobs/{job_id}/result", params={"format": "bvh"})
    assert r.status_code == 422
    assert r.json()["detail"][0]["field"] == "format" and "format=bvh: a particle motion has no skeleton" in \
        r.json()["message"]
    r = http.get(f"/api/jobs/{job_id}/result", params={"format": "csv"})
    assert r.status_code == 200 and r.text.splitlines()[0] == "t [s],x [?],knee [?],f [?],contact:toe:normal [N]"
    r = http.get(f"/api/jobs/{job_id}/result", params={"format": "xml"})
    assert r.status_code == 422 and "format" in r.json()["message"]
    assert all(f"'{name}'" in r.json()["message"] for name in ("json", "packed", "csv", "bvh"))


def test_an_unknown_or_unfinished_job_has_no_export(client) -> None:
    http, store = client
    assert http.get("/api/jobs/nope/result", params={"format": "bvh"}).status_code == 404
    running = store.create("inverse", {"kind": "inverse"})
    r = http.get(f"/api/jobs/{running.id}/result", params={"format": "csv"})
    assert r.status_code == 409 and "queued" in r.json()["detail"]


def test_the_cli_picks_the_format_by_the_outputs_suffix(tmp_path, capsys) -> None:
    spec = tmp_path / "spec.json"
    spec.write_text(json.dumps({"kind": "simulate", "model": "pendulum", "duration": 0.1, "q0": [0.5]}))
    assert main(["solve", str(spec), "-o", str(tmp_path / "m.bvh")]) == 0
    assert Bvh((tmp_path / "m.bvh").read_text()).get_joints_names() == ["hinge"]
    assert main(["solve", str(spec), "-o", str(tmp_path / "m.csv")]) == 0
    assert (tmp_path / "m.csv").read_text().startswith("t [s],hinge [rad],hinge_motor [N m]")
    assert main(["solve", str(spec), "-o", str(tmp_path / "m.json")]) == 0
    assert json.loads((tmp_path / "m.json").read_text())["kind"] == "simulate"
    assert main(["solve", str(spec), "-o", str(tmp_path / "m.xyz")]) == 2
    assert ".bvh" in capsys.readouterr().err and not (tmp_path / "m.xyz").exists()
    particle = tmp_path / "particle.json"
    particle.write_text((EXAMPLES / "particle.json").read_text())
    assert main(["solve", str(particle), "-o", str(tmp_path / "p.bvh")]) == 2
    assert "has no skeleton" in capsys.readouterr().err


def test_an_inverse_job_takes_the_bvh_another_job_exported(live_server) -> None:
    spec = json.loads((EXAMPLES / "inverse_biped_squat.json").read_text())
    with httpx.Client(base_url=live_server.url, timeout=60) as http:
        first = finished(http, http.post("/api/jobs", json=spec).json()["id"])
        clip = http.get(f"/api/jobs/{first['id']}/result", params={"format": "bvh"}).text
        again = http.post("/api/jobs", json={**spec, "trajectory": {"bvh": clip}})
        assert again.status_code == 202, again.text
        second = finished(http, again.json()["id"])
        a, b = (http.get(f"/api/jobs/{job['id']}/result").json()["forces"] for job in (first, second))
        assert a.keys() == b.keys() and all(np.allclose(a[k], b[k], atol=1e-6) for k in a)
        bad = http.post("/api/jobs", json={**spec, "trajectory": {"bvh": clip, "mapping": {"LeftKnee": "knee_l"}}})
        assert bad.status_code == 422 and bad.json()["detail"][0]["field"] == "trajectory.mapping"
        assert "'LeftKnee' is not in the BVH" in bad.json()["message"] and clip[:200] not in bad.text
        broken = http.post("/api/jobs", json={**spec, "trajectory": {"bvh": clip.replace("CHANNELS 6", "CHANNELS 7")}})
        assert broken.status_code == 422 and broken.json()["detail"][0]["field"] == "trajectory.bvh"
        assert "says CHANNELS 7 but lists 6" in broken.json()["message"]


def finished(http: httpx.Client, job_id: str, timeout: float = 120) -> dict:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        job = http.get(f"/api/jobs/{job_id}").json()
        if job["status"] not in ("queued", "running"):
            assert job["status"] == "succeeded", job
            return job
        time.sleep(0.05)
    raise AssertionError(f"job {job_id} did not finish")
