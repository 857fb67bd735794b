"""A stored (imported) model named in a spec runs on both engines: embedded (SQLite, a process per job) and rq
(`physanim worker` processes on the shared PostgreSQL store); the job's stored spec holds the model inline."""

import httpx
from support import wait_for_job

# a z-up pendulum with a motor, in MuJoCo's own conventions
PENDULUM = """<mujoco model="swing">
  <worldbody>
    <body name="bob" pos="0 0 2">
      <joint name="pivot" type="hinge" axis="0 1 0" damping="0.05"/>
      <geom type="capsule" fromto="0 0 0 0 0 -1" size="0.04" mass="1"/>
    </body>
  </worldbody>
  <actuator><motor name="pivot_motor" joint="pivot" ctrlrange="-3 3"/></actuator>
</mujoco>
"""


def test_a_stored_model_runs_by_name_on_either_engine(deployment_factory) -> None:
    d = deployment_factory()
    with httpx.Client(base_url=d.url, timeout=60) as client:
        imported = client.post("/api/models", json={"format": "mjcf", "text": PENDULUM})
        assert imported.status_code == 201, imported.text
        spec = {"kind": "simulate", "model": "swing", "q0": {"pivot": 1.0}, "duration": 0.5, "contact": False}
        job = client.post("/api/jobs", json=spec)
        assert job.status_code == 202, job.text
        done = wait_for_job(client, job.json()["id"])
        assert done["status"] == "succeeded", done
        assert done["spec"]["model"]["bodies"][0]["name"] == "bob"  # inline: the worker needed no lookup
        motion = client.get(f"/api/jobs/{done['id']}/result").json()
        assert motion["coordinates"]["pivot"][0] == 1.0
