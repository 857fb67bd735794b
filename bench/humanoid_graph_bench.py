"""The 3D humanoid under the humanoid_walk and humanoid_run control graphs: simulated seconds per wall-clock second
at a 1 ms step.

The time of `control.graph.scenario.run` (the compiled mapaccum rollout driven chunk by chunk, progress and stop
checks included) for 20 s of walking (and of running), RK4 at 1 ms, best of a few repeats; build and compile time
(first use in this process; the C library is cached on disk) reported apart. Reference in the same process: the
open-loop compiled rollout of the same model for the same steps (no controller, limp, falling), so the ratio says what
the graph (its sensors, 11-13 laws per state, the ball joints' log maps) costs on top of the dynamics; and the load
average beside it, since this machine's cores are shared.

Usage: python bench/humanoid_graph_bench.py [--quick] [--json OUT.json]. Goal (reported, never asserted): 50x.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import sys
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "backend"))

from physanim.control.graph.scenario import initial_state, rollout_of, run  # noqa: E402
from physanim.simulation import open_loop_inputs, open_loop_rollout, plant_of  # noqa: E402
from physanim.tasks import parse_spec  # noqa: E402

GOAL = 50.0


def best_of(repeats: int, f: Callable[[], object]) -> float:
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        f()
        times.append(time.perf_counter() - start)
    return min(times)


def measure(duration: float, repeats: int, integrator: str, graph: str = "humanoid_walk") -> dict:
    spec = parse_spec({"kind": "control_graph", "graph": graph, "duration": duration, "dt": 1e-3,
                       "integrator": integrator})
    start = time.perf_counter()
    rollout_of(spec)
    build = time.perf_counter() - start
    result = run(spec)
    graph_s = best_of(repeats, lambda: run(spec))
    model, n = spec.model, int(round(duration / 1e-3))
    reference = open_loop_rollout(plant_of(model), integrator=integrator)
    x0 = initial_state(spec)[:model.nq + model.nv]
    controls = open_loop_inputs(1e-3, np.zeros((n, model.nu)))
    reference(x0, controls)
    open_loop_s = best_of(repeats, lambda: reference(x0, controls))
    return {"graph": graph, "integrator": integrator, "simulated_s": duration, "steps": n, "status": result.status,
            "build_s": build, "graph_wall_s": graph_s, "realtime_factor": duration / graph_s,
            "us_per_step": 1e6 * graph_s / n, "open_loop_wall_s": open_loop_s,
            "open_loop_realtime_factor": duration / open_loop_s, "graph_cost_ratio": graph_s / open_loop_s,
            "walked_m": float(result.x[-1, 0] - result.x[0, 0]), "load_average": os.getloadavg()}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="5 s of simulated time, one repeat")
    parser.add_argument("--json", type=Path, help="also write the figures here")
    args = parser.parse_args()
    duration, repeats = (5.0, 1) if args.quick else (20.0, 3)
    rows = [measure(duration, repeats, "rk4", graph) for graph in ("humanoid_walk", "humanoid_run")]
    result = {"machine": platform.platform(), "python": platform.python_version(), "cpus": os.cpu_count(),
              "goal_realtime_factor": GOAL, "rows": rows}
    print(json.dumps(result, indent=2))
    if args.json:
        args.json.write_text(json.dumps(result, indent=2))
    for r in rows:
        print(f"\n{r['graph']}, RK4, 1 ms: {r['realtime_factor']:.0f}x real time ({r['us_per_step']:.1f} us/step; "
              f"open loop {r['open_loop_realtime_factor']:.0f}x, the graph costs {r['graph_cost_ratio']:.2f}x it), "
              f"load average {r['load_average'][0]:.2f} on {os.cpu_count()} cores; goal {GOAL:.0f}x: "
              f"{'met' if r['realtime_factor'] >= GOAL else 'NOT met'}")


if __name__ == "__main__":
    main()
