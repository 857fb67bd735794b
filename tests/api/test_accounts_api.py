"""Accounts and isolation over a real server, on both engines: with PHYSANIM_REQUIRE_KEYS a request
without a key, or with one the server does not know, is a 401; jobs belong to the key's owner, and
another owner can neither list, read, follow, fetch, cancel nor warm-start from them (to them there is
no such job); an admin sees every job; a revoked key stops working; the open server checks a key that
is sent. Submissions are rate limited per owner (429 with Retry-After)."""

import os
import subprocess
import sys

import httpx
import pytest
from support import REPO
from support import wait_for_job as wait_for

from physanim.jobs.store import JobStore

ADMIN = "admin-key-for-the-isolation-test"
ARM = """<mujoco model="arm"><worldbody><body name="upper" pos="0 0 1.5">
  <joint name="shoulder" type="hinge" axis="0 1 0"/><geom type="capsule" fromto="0 0 0 0 0 -0.5" size="0.03" mass="1"/>
</body></worldbody></mujoco>"""
PARTICLE = {"kind": "particle"}


def keyed(key: str) -> dict[str, str]:
    return {"Authorization": f"Bearer {key}"}


def keys_cli(database_url: str, *args: str) -> subprocess.CompletedProcess:
    env = {**os.environ, "PHYSANIM_DATABASE_URL": database_url}
    return subprocess.run([sys.executable, "-m", "physanim.cli", "keys", *args], capture_output=True, text=True,
                          env=env, cwd=REPO, timeout=60)


def test_a_second_key_cannot_see_read_or_cancel_the_first_keys_jobs(deployment_factory) -> None:  # noqa: ANN001
    deployment = deployment_factory(PHYSANIM_REQUIRE_KEYS="1", PHYSANIM_ADMIN_KEY=ADMIN)
    made = keys_cli(deployment.database_url, "create", "--owner", "alice")
    assert made.returncode == 0 and "shown this once" in made.stderr, made.stderr
    alice = made.stdout.strip()
    store = JobStore(deployment.database_url)
    bob = store.add_key("bob")[1]
    with httpx.Client(base_url=deployment.url, timeout=60) as client:
        anonymous = client.post("/api/jobs", json=PARTICLE)
        assert anonymous.status_code == 401 and anonymous.headers["WWW-Authenticate"] == "Bearer"
        assert "needs an API key" in anonymous.json()["detail"]
        forged = client.get("/api/jobs", headers=keyed("pa_not-a-key"))
        assert forged.status_code == 401 and "not known" in forged.json()["detail"]
        assert client.get("/api/jobs", headers={"X-API-Key": "x" * 300}).status_code == 401

        job = client.post("/api/jobs", json=PARTICLE, headers=keyed(alice)).json()
        assert wait_for(client, job["id"], headers=keyed(alice))["status"] == "succeeded"
        mine = f"/api/jobs/{job['id']}"
        for path in (mine, f"{mine}/result", f"{mine}/result?format=csv", f"{mine}/events"):
            assert client.get(path, headers=keyed(alice)).status_code == 200, path
            theirs = client.get(path, headers=keyed(bob))
            assert theirs.status_code == 404 and "no job" in theirs.json()["detail"], path
        assert client.post(f"{mine}/cancel", headers=keyed(bob)).status_code == 404
        assert client.post(f"{mine}/cancel", headers=keyed(alice)).status_code == 409  # finished: hers to know
        warm = client.post("/api/jobs", json={**PARTICLE, "warm_start": job["id"]}, headers=keyed(bob))
        assert warm.status_code == 422 and warm.json()["detail"][0]["field"] == "warm_start"

        assert [j["id"] for j in client.get("/api/jobs", headers=keyed(alice)).json()["data"]] == [job["id"]]
        assert client.get("/api/jobs", headers=keyed(bob)).json() == {"data": [], "count": 0}
        theirs = client.post("/api/jobs", json=PARTICLE, headers=keyed(bob)).json()
        every = {j["id"] for j in client.get("/api/jobs", headers=keyed(ADMIN)).json()["data"]}
        assert every == {job["id"], theirs["id"]}
        assert client.get(mine, headers=keyed(ADMIN)).status_code == 200

        key_id = next(k.id for k in store.keys() if k.owner == "alice")
        assert keys_cli(deployment.database_url, "revoke", key_id).returncode == 0
        assert "alice  user  revoked" in keys_cli(deployment.database_url, "list").stdout
        assert client.get(mine, headers=keyed(alice)).status_code == 401
    store.close()


def test_the_open_server_checks_a_key_that_is_sent(live_server) -> None:  # noqa: ANN001
    with httpx.Client(base_url=live_server.url, timeout=60) as client:
        assert client.post("/api/jobs", json=PARTICLE).status_code == 202  # no key: the single user
        assert client.get("/api/jobs", headers=keyed("pa_wrong")).status_code == 401  # never ignored


def test_submissions_over_the_owners_rate_are_429_with_retry_after(server_factory) -> None:  # noqa: ANN001
    server = server_factory(PHYSANIM_REQUIRE_KEYS="1", PHYSANIM_ADMIN_KEY=ADMIN, PHYSANIM_SUBMIT_RATE_PER_MINUTE="4")
    store = JobStore(f"sqlite:///{server.data_dir / 'physanim.sqlite3'}")
    other = store.add_key("carol")[1]
    store.close()
    with httpx.Client(base_url=server.url, timeout=60) as client:
        codes = [client.post("/api/jobs", json=PARTICLE, headers=keyed(ADMIN)).status_code for _ in range(5)]
        assert codes == [202, 202, 202, 202, 429]
        over = client.post("/api/jobs", json=PARTICLE, headers=keyed(ADMIN))
        assert over.status_code == 429 and 1 <= int(over.headers["Retry-After"]) <= 15
        assert "4 submissions a minute" in over.json()["detail"]
        assert client.post("/api/jobs", json=PARTICLE, headers=keyed(other)).status_code == 202  # her own bucket
        assert client.get("/api/health").status_code == 200
        # storing a model is a write every owner sees: it needs a key here too; reading models stays public
        arm = {"format": "mjcf", "text": ARM, "name": "keyed_arm"}
        assert client.post("/api/models", json=arm).status_code == 401
        upload = client.post("/api/models/file", files={"file": ("arm.xml", ARM.encode(), "application/xml")})
        assert upload.status_code == 401 and "needs an API key" in upload.json()["detail"]
        assert client.post("/api/models", json=arm, headers=keyed(other)).status_code == 201
        assert client.get("/api/models/keyed_arm").status_code == 200


def test_serving_a_public_address_open_is_refused() -> None:
    done = subprocess.run([sys.executable, "-m", "physanim.cli", "serve", "--host", "0.0.0.0", "--port", "1"],
                          capture_output=True, text=True, cwd=REPO, timeout=60,
                          env={k: v for k, v in os.environ.items() if k != "PHYSANIM_REQUIRE_KEYS"})
    assert done.returncode == 2 and "refusing to serve 0.0.0.0 open" in done.stderr


@pytest.mark.parametrize("unfinished", [2])
def test_an_owner_over_its_unfinished_jobs_is_429(unfinished: int) -> None:
    """The cap on queued and running jobs, on the limits object with a store that reports them."""
    from physanim.api.auth import SubmitLimits
    from physanim.api.errors import TooManyRequests

    class Store:
        def unfinished_count(self, owner: str | None) -> int:
            return {"dave": unfinished}.get(owner or "", 0)

    limits = SubmitLimits(rate_per_minute=100, max_unfinished=unfinished)
    limits.admit(Store(), "erin")  # type: ignore[arg-type]
    with pytest.raises(TooManyRequests) as caught:
        limits.admit(Store(), "dave")  # type: ignore[arg-type]
    assert caught.value.retry_after_s >= 1 and "2 of your jobs are queued or running" in caught.value.message
