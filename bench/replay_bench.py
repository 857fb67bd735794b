"""Closed-loop replay (`controller: lqr`): what the design costs once, and what the replay costs per simulated
second against the open-loop simulation of the same figure (its reference's torques, the house's compiled
open-loop rollout) in the same run: the ratio is the figure the issue sets a goal for (at most 3x).

Cases: the shipped examples (the Luxo jump to 0.4 m, the biped squat heavier and pushed) and the acrobot's
spacetime swing-up (examples/spacetime_acrobot.json, solved first) held 2 s upright. The design (iLQR) is
timed once, cold in process (its compiled functions found in the on-disk cache); the replays are the median
of a few runs.

Usage: .venv/bin/python bench/replay_bench.py [--runs N]
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from spacetime_bench import median_time  # noqa: E402

from physanim import tasks  # noqa: E402
from physanim.control.tracking import replay as rp  # noqa: E402
from physanim.dynamics.figure import Figure  # noqa: E402
from physanim.simulation.steps import open_loop_inputs, open_loop_rollout  # noqa: E402
from physanim.tasks.tracking import TrackingSpec  # noqa: E402

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def acrobot_spec() -> dict:
    swing = tasks.solve(tasks.parse_spec(json.loads((EXAMPLES / "spacetime_acrobot.json").read_text()))).motion
    return {"kind": "tracking", "duration": swing.times[-1] + 2.0, "objects": [
        {"type": "figure", "name": "acrobot", "model": "acrobot", "controller": "lqr",
         "reference": {"times": swing.times, "coordinates": swing.coordinates,
                       "torques": {"elbow_motor": swing.forces["elbow_motor"]}}}]}


def case(label: str, data: dict, runs: int) -> dict:
    spec = TrackingSpec.model_validate(data)
    fig, dt = spec.replayed, spec.dt
    figure = Figure.of(fig.model)
    n = int(round(spec.duration / dt))
    t = np.arange(n + 1) * dt
    X_ref, U_ref = rp.reference_arrays(fig, figure, t)
    x0 = X_ref[0].copy()
    started = time.perf_counter()
    designed = rp.replay_plant(fig.model, dt)
    built = time.perf_counter() - started
    plan = rp._design(fig, designed, x0, X_ref, U_ref, report=lambda p: None, should_stop=lambda: False)
    design = time.perf_counter() - started - built
    world = rp.replay_plant(rp.simulated_model(fig.model, fig), dt)
    P = rp.push_inputs(fig, figure, t[:-1])
    silent = {"report": lambda p: None, "should_stop": lambda: False}
    closed, _ = median_time(lambda: rp.play(world, x0, plan.X, plan.U, plan.K, P, **silent), runs)
    rollout = open_loop_rollout(world.plant)
    inputs = open_loop_inputs(dt, U_ref)
    opened, _ = median_time(lambda: rollout(x0, inputs), runs)
    seconds = n * dt
    return {"case": label, "steps": n, "design_s": design, "build_s": built, "iterations": plan.iterations,
            "closed_ms_per_sim_s": 1e3 * closed / seconds, "open_ms_per_sim_s": 1e3 * opened / seconds,
            "ratio": closed / opened}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--runs", type=int, default=5)
    args = parser.parse_args()
    print(f"load before: {os.getloadavg()[0]:.2f}")
    cases = [("Luxo jump to 0.4 m", json.loads((EXAMPLES / "tracking_luxo_replay.json").read_text())),
             ("biped squat, heavier, pushed", json.loads((EXAMPLES / "tracking_biped_squat_replay.json").read_text())),
             ("acrobot swing-up + 2 s upright", acrobot_spec())]
    rows = [case(label, data, args.runs) for label, data in cases]
    print("| case | steps | design (iLQR) | iterations | replay, ms per simulated s | open loop, ms per simulated s "
          "| closed / open |")
    print("|---|---:|---:|---:|---:|---:|---:|")
    for r in rows:
        print(f"| {r['case']} | {r['steps']} | {r['design_s']:.1f} s | {r['iterations']} | "
              f"{r['closed_ms_per_sim_s']:.2f} | {r['open_ms_per_sim_s']:.2f} | {r['ratio']:.2f}x |")
    print(f"load after: {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
