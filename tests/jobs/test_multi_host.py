"""The rq deployment's topology as separate hosts: PostgreSQL, Redis, the API and each worker in a network
namespace of its own (ip netns), joined by veth pairs on one bridge, started with the commands the compose
file's services run (`physanim serve`, `physanim worker`). A worker's host is cut off the network mid-job:
its job fails as worker_lost and the other worker goes on; a worker that joins later takes jobs;
PostgreSQL restarted under the running deployment loses nothing that finished, and the API serves again
on its own. Needs root (network namespaces); skipped, saying why, without it."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import tempfile
import time
import uuid
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path

import httpx
import pytest
from support import REPO
from support import wait_for_job as wait_for

PG_BIN = next(iter(sorted(Path("/usr/lib/postgresql").glob("*/bin"))), None) if Path("/usr/lib/postgresql").is_dir() \
    else None
SUBNET = "10.77.{}.{}"
ADMIN = "multi-host-admin-key-0001"
SLOW = {"kind": "particle", "steps": 60_000, "duration": 2.0, "end": 2.0, "max_force": 2.05}
QUICK = {"kind": "particle", "steps": 60, "end": 1.0}


def run(*command: str) -> None:
    subprocess.run(command, check=True, capture_output=True, text=True, timeout=30)


@dataclass
class Network:
    """A bridge in this namespace and one namespace per host, each on a veth pair plugged into the bridge."""

    tag: str
    net: int
    hosts: dict[str, str] = field(default_factory=dict)  # host -> its address

    @property
    def bridge(self) -> str:
        return f"pa{self.tag}"

    def ns(self, host: str) -> str:
        return f"pa{self.tag}-{host}"

    def link(self, host: str) -> str:  # the bridge side of the host's cable (names: at most 15 characters)
        return f"pv{self.tag}{list(self.hosts).index(host)}"

    def up(self) -> None:
        run("ip", "link", "add", self.bridge, "type", "bridge")
        run("ip", "addr", "add", SUBNET.format(self.net, 1) + "/24", "dev", self.bridge)
        run("ip", "link", "set", self.bridge, "up")

    def add(self, host: str) -> str:
        k = len(self.hosts)
        address = self.hosts[host] = SUBNET.format(self.net, k + 2)
        outside, inside = self.link(host), f"pi{self.tag}{k}"
        run("ip", "netns", "add", self.ns(host))
        run("ip", "link", "add", outside, "type", "veth", "peer", "name", inside)
        run("ip", "link", "set", inside, "netns", self.ns(host))
        run("ip", "link", "set", outside, "master", self.bridge)
        run("ip", "link", "set", outside, "up")
        inns = ("ip", "netns", "exec", self.ns(host))
        run(*inns, "ip", "addr", "add", address + "/24", "dev", inside)
        run(*inns, "ip", "link", "set", inside, "up")
        run(*inns, "ip", "link", "set", "lo", "up")
        return address

    def cut(self, host: str) -> None:
        """The host's cable pulled: it keeps running, it reaches nobody and nobody reaches it."""
        run("ip", "link", "set", self.link(host), "down")

    def down(self) -> None:
        for host in self.hosts:
            subprocess.run(["ip", "netns", "delete", self.ns(host)], capture_output=True, timeout=30)
        subprocess.run(["ip", "link", "delete", self.bridge], capture_output=True, timeout=30)


def can_make_namespaces() -> str | None:
    """Why this machine cannot run the test, or None."""
    if os.geteuid() != 0:
        return "network namespaces need root"
    if shutil.which("ip") is None or shutil.which("redis-server") is None or PG_BIN is None:
        return "needs iproute2, redis-server and PostgreSQL's binaries"
    probe = f"pa-probe-{uuid.uuid4().hex[:6]}"
    made = subprocess.run(["ip", "netns", "add", probe], capture_output=True, text=True, timeout=30)
    subprocess.run(["ip", "netns", "delete", probe], capture_output=True, timeout=30)
    return None if made.returncode == 0 else f"ip netns add failed: {made.stderr.strip()}"


@pytest.fixture
def network() -> Iterator[Network]:
    why = can_make_namespaces()
    if why:
        pytest.skip(why)
    net = Network(tag=uuid.uuid4().hex[:4], net=int(uuid.uuid4().int % 200) + 20)
    net.up()
    try:
        yield net
    finally:
        net.down()


class Hosts:
    """The processes started on the hosts, stopped (their process groups killed) at the end."""

    def __init__(self, net: Network, tmp: Path):
        self.net, self.tmp, self.processes = net, tmp, []

    def start(self, host: str, command: list[str], *, env: dict[str, str] | None = None,
              user: str | None = None) -> subprocess.Popen:
        prefix = ["ip", "netns", "exec", self.net.ns(host)] + (["runuser", "-u", user, "--"] if user else [])
        log = open(self.tmp / f"{host}.log", "ab")  # noqa: SIM115 (lives as long as the process)
        process = subprocess.Popen(prefix + command, cwd=REPO, env={**os.environ, **(env or {})}, stdout=log,
                                   stderr=subprocess.STDOUT, start_new_session=True)
        self.processes.append(process)
        return process

    def log(self, host: str) -> str:
        path = self.tmp / f"{host}.log"
        return path.read_text(errors="replace")[-3000:] if path.exists() else ""

    def stop_all(self) -> None:
        for process in reversed(self.processes):
            stop(process)


def stop(process: subprocess.Popen, sig: int = 15) -> None:
    if process.poll() is None:
        with _suppress():
            os.killpg(process.pid, sig)
        try:
            process.wait(timeout=15)
        except subprocess.TimeoutExpired:
            with _suppress():
                os.killpg(process.pid, 9)
            process.wait()


class _suppress:
    def __enter__(self) -> None:
        return None

    def __exit__(self, kind, value, tb) -> bool:  # noqa: ANN001
        return kind is ProcessLookupError


def wait_until(what: str, ready, timeout: float = 60.0, log: str = "") -> None:  # noqa: ANN001
    deadline = time.monotonic() + timeout
    while not ready():
        assert time.monotonic() < deadline, f"{what} did not happen in {timeout:g} s\n{log}"
        time.sleep(0.2)


def answers(url: str) -> bool:
    try:
        return httpx.get(url, timeout=2).status_code == 200
    except httpx.HTTPError:
        return False


def test_a_deployment_on_separate_hosts_survives_a_worker_cut_off_and_a_database_restart(
        network: Network, tmp_path: Path) -> None:
    hosts = Hosts(network, tmp_path)
    pg_addr, redis_addr, api_addr = network.add("pg"), network.add("redis"), network.add("api")
    data = Path(tempfile.mkdtemp(prefix="physanim-pg-"))  # pytest's own directories are root's alone (0700)
    shutil.chown(data, "postgres")
    subprocess.run(["runuser", "-u", "postgres", "--", str(PG_BIN / "initdb"), "-D", str(data), "--auth=trust",
                    "-U", "postgres"], check=True, capture_output=True, timeout=120)
    database = [str(PG_BIN / "postgres"), "-D", str(data), "-c", f"listen_addresses={pg_addr}", "-c",
                f"unix_socket_directories={data}", "-p", "5432"]
    (data / "pg_hba.conf").write_text(f"host all all {SUBNET.format(network.net, 0)}/24 trust\n"
                                      "local all all trust\n")
    try:
        postgres = hosts.start("pg", database, user="postgres")
        wait_until("PostgreSQL", lambda: subprocess.run(
            [str(PG_BIN / "pg_isready"), "-h", pg_addr, "-p", "5432"], capture_output=True).returncode == 0,
            log=hosts.log("pg"))
        subprocess.run([str(PG_BIN / "createdb"), "-h", pg_addr, "-U", "postgres", "physanim"], check=True,
                       capture_output=True, timeout=60)
        hosts.start("redis", ["redis-server", "--bind", redis_addr, "--port", "6379", "--save", "",
                              "--appendonly", "no", "--protected-mode", "no"])
        env = {"PHYSANIM_ENGINE": "rq", "PHYSANIM_REDIS_URL": f"redis://{redis_addr}:6379/0",
               "PHYSANIM_DATABASE_URL": f"postgresql+psycopg://postgres@{pg_addr}:5432/physanim",
               "PHYSANIM_REQUIRE_KEYS": "1", "PHYSANIM_ADMIN_KEY": ADMIN, "PHYSANIM_HEARTBEAT_S": "1.0",
               "PHYSANIM_CANCEL_GRACE_S": "1.0", "PHYSANIM_DATA_DIR": str(tmp_path / "api")}
        cli = [sys.executable, "-m", "physanim.cli"]
        hosts.start("api", [*cli, "serve", "--host", api_addr, "--port", "8000"], env=env)
        url = f"http://{api_addr}:8000"
        wait_until("the API", lambda: answers(f"{url}/api/health"), log=hosts.log("api"))
        workers = {}
        for name in ("w1", "w2"):
            network.add(name)
            workers[name] = hosts.start(name, [*cli, "worker", "--name", f"physanim-{name}"], env=env)
        auth = {"Authorization": f"Bearer {ADMIN}"}
        with httpx.Client(base_url=url, timeout=30, headers=auth) as client:
            wait_until("two workers", lambda: client.get("/api/health").json().get("workers") == 2,
                       log=hosts.log("w1") + hosts.log("w2"))
            # a job runs on one of the two hosts; that host is cut off mid-job
            long = client.post("/api/jobs", json=SLOW).json()
            long = wait_for(client, long["id"], lambda j: j["progress"] is not None, timeout=120)
            taken = next(n for n in workers if long["worker"] == f"rq:physanim-{n}")
            other = next(n for n in workers if n != taken)
            network.cut(taken)
            lost = wait_for(client, long["id"], lambda j: j["status"] not in ("queued", "running"), timeout=60)
            assert lost["status"] == "failed" and lost["error"]["code"] == "worker_lost", lost
            # the other host goes on
            after = wait_for(client, client.post("/api/jobs", json=QUICK).json()["id"], timeout=120)
            assert after["status"] == "succeeded" and after["worker"] == f"rq:physanim-{other}", after
            # a host that joins takes jobs: the one left is stopped, the newcomer alone serves
            stop(workers[other])
            network.add("w3")
            hosts.start("w3", [*cli, "worker", "--name", "physanim-w3"], env=env)
            joined = wait_for(client, client.post("/api/jobs", json={**QUICK, "end": 1.5}).json()["id"], timeout=120)
            assert joined["status"] == "succeeded" and joined["worker"] == "rq:physanim-w3", joined
            finished = [after["id"], joined["id"]]
            before = {j: client.get(f"/api/jobs/{j}/result").json() for j in finished}

            # PostgreSQL restarted under the running deployment: the API says the store is away, then serves
            stop(postgres, sig=2)  # a fast shutdown, as an operator's restart
            down = client.get("/api/health")
            assert down.status_code == 503 and down.json()["status"] == "degraded", down.text
            hosts.start("pg", database, user="postgres")
            wait_until("the API back", lambda: client.get("/api/health").status_code == 200, log=hosts.log("api"))
            for job_id in finished:  # nothing that finished is lost
                assert client.get(f"/api/jobs/{job_id}").json()["status"] == "succeeded"
                assert client.get(f"/api/jobs/{job_id}/result").json() == before[job_id]
            again = wait_for(client, client.post("/api/jobs", json={**QUICK, "end": 2.0}).json()["id"], timeout=120)
            assert again["status"] == "succeeded", again
    finally:
        hosts.stop_all()
        shutil.rmtree(data, ignore_errors=True)
