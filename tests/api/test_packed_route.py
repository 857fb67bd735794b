"""GET /api/jobs/{id}/result?format=json|packed (backend/physanim/api/routes/packed.py), on its own
router over a real job store: JSON exactly as stored, packed read back to the same Motion, and
the errors of the route it replaces."""

import json

import pytest
from fastapi import FastAPI
from fastapi.testclient import TestClient
from support import synthetic_motion

from physanim.api.errors import install_error_handlers
from physanim.api.routes import packed
from physanim.jobs.store import JobStore
from physanim.motion.packing import pack_motion, unpack_motion


@pytest.fixture
def client(tmp_path):
    store = JobStore(f"sqlite:///{tmp_path / 'jobs.sqlite3'}")
    store.migrate()
    app = FastAPI()
    install_error_handlers(app, ["particle"])
    app.include_router(packed.router, prefix="/api")
    app.state.store = store
    yield TestClient(app), store
    store.close()


def finished_job(store: JobStore, motion: dict) -> str:
    job = store.create("test", {"kind": "test"})
    store.claim(job.id, "test")
    store.finish(job.id, "succeeded", motion_json=json.dumps(motion))
    return job.id


def test_json_is_the_stored_text_and_packed_reads_back_to_the_same_motion(client):
    http, store = client
    motion = synthetic_motion(200)
    job_id = finished_job(store, motion)
    as_json = http.get(f"/api/jobs/{job_id}/result")
    assert as_json.status_code == 200 and as_json.headers["content-type"].startswith("application/json")
    assert as_json.text == store.result_json(job_id)
    as_packed = http.get(f"/api/jobs/{job_id}/result", params={"format": "packed"})
    assert as_packed.status_code == 200
    assert as_packed.headers["content-type"] == packed.PACKED_MEDIA_TYPE
    read = unpack_motion(as_packed.content)
    assert read["times"] == motion["times"] and read["handles"] == motion["handles"]
    assert "solver_state" not in read
    assert len(as_packed.content) < len(as_json.content) / 2
    assert http.get(f"/api/jobs/{job_id}/result", params={"format": "packed"}).content == as_packed.content


def test_unknown_unfinished_and_bad_format_are_refused_in_words(client):
    http, store = client
    assert http.get("/api/jobs/nope/result").status_code == 404
    running = store.create("test", {"kind": "test"})
    r = http.get(f"/api/jobs/{running.id}/result", params={"format": "packed"})
    assert r.status_code == 409 and "queued" in r.json()["detail"]
    done = finished_job(store, synthetic_motion(5))
    bad = http.get(f"/api/jobs/{done}/result", params={"format": "xml"})
    assert bad.status_code == 422 and "format" in bad.json()["message"]


def test_a_tune_jobs_packed_motion_keeps_what_the_page_shows_of_it() -> None:
    """The tuned numbers and the spec to run again travel; the search's history and other kinds' warm-start
    state do not."""
    motion = synthetic_motion(20)
    state = {"tuned": {"arm.kp": 900.0}, "tracking": {"kind": "tracking", "objects": []},
             "search": {"history": [{"best": 1.0}] * 50}}
    read = unpack_motion(pack_motion({**motion, "kind": "tune", "solver_state": state}))
    assert read["solver_state"] == {"tuned": {"arm.kp": 900.0}, "tracking": {"kind": "tracking", "objects": []}}
    assert "solver_state" not in unpack_motion(pack_motion({**motion, "solver_state": state}))
