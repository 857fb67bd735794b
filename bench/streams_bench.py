"""Open event streams against the API's responsiveness: /api/health and POST /api/jobs latency with no stream
open (the reference, same server, same run), then with N streams following a running job, and how soon a
stream hears a job's end (pushed: jobs/signals.py).

Before the streams were pushed each polled the store every 100 ms: 200 streams put /api/health at 1.6 s median
and POSTs near 2 s (issue 20's finding).

Run: .venv/bin/python bench/streams_bench.py [--streams 200]   (embedded engine; loopback only; bounded)
"""

import argparse
import asyncio
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

import httpx

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
from support import start_server  # noqa: E402

SLOW = {"kind": "particle", "steps": 60_000, "duration": 2.0, "end": 2.0, "max_force": 2.05}
QUICK = {"kind": "particle", "steps": 60, "end": 1.0}


def latencies(client: httpx.Client, n: int = 20) -> tuple[float, float]:
    """Median ms of GET /api/health and of POST /api/jobs (a 422: the route's work without a job)."""
    health, post = [], []
    for _ in range(n):
        t = time.perf_counter()
        client.get("/api/health")
        health.append(1e3 * (time.perf_counter() - t))
        t = time.perf_counter()
        client.post("/api/jobs", json={**QUICK, "steps": 2})
        post.append(1e3 * (time.perf_counter() - t))
        time.sleep(0.05)
    return statistics.median(health), statistics.median(post)


async def follow_and_measure(url: str, client: httpx.Client, job_id: str, n: int) -> tuple[tuple[float, float],
                                                                                          list[float]]:
    """n streams following the job; the latencies measured while they are open; when each heard the end."""
    ended: list[float] = []
    async with httpx.AsyncClient(base_url=url, timeout=None, limits=httpx.Limits(max_connections=n + 5)) as streams:
        async def one() -> None:
            async with streams.stream("GET", f"/api/jobs/{job_id}/events") as response:
                async for line in response.aiter_lines():
                    if line.startswith("event: status"):
                        ended.append(time.monotonic())
                        return

        followers = [asyncio.create_task(one()) for _ in range(n)]
        await asyncio.sleep(3.0)  # every stream connected and waiting
        followed = await asyncio.to_thread(latencies, client)
        asked = time.monotonic()
        await asyncio.to_thread(client.post, f"/api/jobs/{job_id}/cancel")
        await asyncio.wait_for(asyncio.gather(*followers), 60)
    return followed, sorted(t - asked for t in ended)


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--streams", type=int, default=200)
    args = parser.parse_args()
    load = os.getloadavg()
    with tempfile.TemporaryDirectory() as directory:
        server = start_server(Path(directory), PHYSANIM_MAX_EVENT_STREAMS=str(args.streams + 10))
        try:
            with httpx.Client(base_url=server.url, timeout=60) as client:
                idle = latencies(client)
                job = client.post("/api/jobs", json=SLOW).json()
                while client.get(f"/api/jobs/{job['id']}").json()["progress"] is None:
                    time.sleep(0.1)
                running = latencies(client)
                followed, heard = asyncio.run(follow_and_measure(server.url, client, job["id"], args.streams))
        finally:
            server.stop()
    print(f"load before {load[0]:.2f}, after {os.getloadavg()[0]:.2f}")
    print("| open streams | health, ms (median) | POST 422, ms (median) |")
    print("|---|---:|---:|")
    print(f"| none, no job | {idle[0]:.1f} | {idle[1]:.1f} |")
    print(f"| none, a job running | {running[0]:.1f} | {running[1]:.1f} |")
    print(f"| {args.streams} following the running job | {followed[0]:.1f} ({followed[0] / running[0]:.2f}x) | "
          f"{followed[1]:.1f} ({followed[1] / running[1]:.2f}x) |")
    if heard:
        print(f"cancel to the last of {len(heard)} streams hearing `status`: median {heard[len(heard) // 2]:.2f} s, "
              f"last {heard[-1]:.2f} s (the cancel itself: its grace period and the solver's stop)")


if __name__ == "__main__":
    main()
