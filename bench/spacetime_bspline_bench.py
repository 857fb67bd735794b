"""Control-point spacetime benchmarks, in one run:

- the Luxo jump through the three transcriptions at the same steps: build, cold solve, warm re-solve
  after moving the target (0.3 -> 0.4 m), variables and torque cost; the acrobot likewise;
- the cost ladder of the jump as steps grow (--ladder): the spline converges as h^2, Hermite-Simpson
  faster;
- a window re-solve against a full warm re-solve of the same edit (the landing's last pose), for
  Hermite-Simpson and the spline;
- the transition examples: solve time (both starts) and the three transitions' torque RMS.

Reference in the same run: Hermite-Simpson on the same problem (ratios spline / HS), and the full
warm re-solve for the window. Times are medians of --repeats solves of built problems; build times
apart. Load (os.getloadavg) is printed beside the figures. Not a test: nothing here passes or fails.

Run: .venv/bin/python bench/spacetime_bspline_bench.py [--repeats 5] [--ladder]
"""

from __future__ import annotations

import argparse
import json
import os
import time
from pathlib import Path

import numpy as np
from spacetime_bench import median_time  # bench/ is on the path of a bench script

from physanim import tasks
from physanim.spacetime import solve as engine
from physanim.spacetime.luxo import LuxoJump, Target, initial_guess, problem_of
from physanim.spacetime.problem import Problem

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
TRANSCRIPTIONS = ("finite_differences", "hermite_simpson", "bspline")


def luxo(transcription: str, steps: int, repeats: int) -> dict:
    spec = LuxoJump(target={"x": 0.3}, transcription=transcription, steps=steps)
    problem = problem_of(spec)
    started = time.perf_counter()
    engine.prepare(problem, transcription)
    build = time.perf_counter() - started
    guess = initial_guess(spec, problem)
    cold_s, cold = median_time(lambda: engine.solve(problem, transcription=transcription, guess=guess), repeats)
    moved = problem_of(spec.model_copy(update={"target": Target(x=0.4)}))
    state = cold.warm_start()
    warm_s, warm = median_time(lambda: engine.solve(moved, transcription=transcription, warm_start=state), repeats)
    return {"transcription": transcription, "steps": steps, "variables": int(cold.result.x.size),
            "build_s": build, "cold_s": cold_s, "cold_iterations": cold.result.iterations,
            "warm_s": warm_s, "warm_iterations": warm.result.iterations, "cost": cold.result.objective,
            "status": cold.result.status, "warm_status": warm.result.status}


def acrobot(transcription: str, repeats: int) -> dict:
    spec = tasks.parse_spec({**json.loads((EXAMPLES / "spacetime_acrobot.json").read_text()),
                             "transcription": transcription})
    problem = spec.problem()
    started = time.perf_counter()
    engine.prepare(problem, transcription)
    build = time.perf_counter() - started
    cold_s, cold = median_time(lambda: engine.solve(problem, transcription=transcription), repeats)
    return {"transcription": transcription, "variables": int(cold.result.x.size), "build_s": build,
            "cold_s": cold_s, "iterations": cold.result.iterations, "cost": cold.result.objective,
            "duration_s": float(cold.durations.sum()), "status": cold.result.status}


def _edited_end(problem: Problem, neck: float) -> Problem:
    constraints = [c.model_copy(update={"q": {**c.q, "neck": neck}}) if c.name == "end" else c
                   for c in problem.constraints]
    return problem.model_copy(update={"constraints": constraints})


def window(transcription: str, steps: int, repeats: int) -> dict:
    """Edit the last pose's neck angle, re-solve [0.75 s, end] only, against a full warm re-solve."""
    spec = LuxoJump(target={"x": 0.3}, transcription=transcription, steps=steps)
    problem = problem_of(spec)
    first = engine.solve(problem, transcription=transcription, guess=initial_guess(spec, problem))
    edited = _edited_end(problem, -0.2)
    state, end = first.warm_start(), float(first.t[-1])
    engine.solve(edited, transcription=transcription, warm_start=state, window=(0.75, end + 1.0))  # built
    window_s, part = median_time(lambda: engine.solve(edited, transcription=transcription, warm_start=state,
                                                      window=(0.75, end + 1.0)), repeats)
    full_s, full = median_time(lambda: engine.solve(edited, transcription=transcription, warm_start=state), repeats)
    outside = first.t < 0.75
    return {"transcription": transcription, "steps": steps, "window_s": window_s, "full_warm_s": full_s,
            "ratio": window_s / full_s, "window_iterations": part.result.iterations,
            "full_iterations": full.result.iterations, "window_status": part.result.status,
            "outside_change": float(np.max(np.abs(part.q[outside] - first.q[outside]))),
            "window_cost": part.result.objective, "full_cost": full.result.objective}


def transition(name: str) -> dict:
    spec = tasks.parse_spec(json.loads((EXAMPLES / name).read_text()))
    started = time.perf_counter()
    motion = tasks.solve(spec).motion
    v = motion.validity
    return {"example": name, "solve_s": time.perf_counter() - started, "status": motion.solver.status,
            **{k: v[f"{k}_torque_rms_Nm"] for k in ("transition", "crossfade", "hermite")},
            **{f"{k}_phantom": v[f"{k}_unexplained_base_force_rms_N"] for k in ("transition", "crossfade", "hermite")}}


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--ladder", action="store_true", help="the jump's cost at 40 to 240 steps (minutes)")
    args = parser.parse_args()
    load = os.getloadavg()
    out: dict = {"load_before": load, "luxo": [luxo(t, 40, args.repeats) for t in TRANSCRIPTIONS],
                 "acrobot": [acrobot(t, args.repeats) for t in TRANSCRIPTIONS],
                 "window": [window(t, 120, args.repeats) for t in ("hermite_simpson", "bspline")],
                 "transition": [transition(n) for n in ("transition_hops.json", "transition_walk_squat.json")]}
    if args.ladder:
        out["ladder"] = [luxo(t, n, 1) for n in (40, 80, 120, 160, 240) for t in ("hermite_simpson", "bspline")]
    out["load_after"] = os.getloadavg()
    print(json.dumps(out, indent=1))
    print(f"\nload {load[0]:.2f} before, {out['load_after'][0]:.2f} after")
    hs = next(r for r in out["luxo"] if r["transcription"] == "hermite_simpson")
    print("\nLuxo jump, 40 steps        variables  build s  cold s (it)   warm s (it)   cost   vars/HS  warm/HS")
    for r in out["luxo"]:
        print(f"{r['transcription']:26} {r['variables']:9d} {r['build_s']:8.2f} {r['cold_s']:7.3f}"
              f" ({r['cold_iterations']:3d}) {r['warm_s']:7.3f} ({r['warm_iterations']:3d}) {r['cost']:6.3f}"
              f" {r['variables'] / hs['variables']:8.2f} {r['warm_s'] / hs['warm_s']:8.2f}")
    print("\nacrobot swing-up           variables  cold s (it)   cost    duration s")
    for r in out["acrobot"]:
        print(f"{r['transcription']:26} {r['variables']:9d} {r['cold_s']:7.3f} ({r['iterations']:3d}) {r['cost']:8.3f}"
              f" {r['duration_s']:8.3f}")
    print("\nwindow [0.75 s, end], 120 steps   window s (it)   full warm s (it)   window/full   outside moved")
    for r in out["window"]:
        print(f"{r['transcription']:33} {r['window_s']:7.3f} ({r['window_iterations']:3d}) {r['full_warm_s']:9.3f}"
              f" ({r['full_iterations']:3d}) {r['ratio']:11.2f} {r['outside_change']:14.1e}")
    print("\ntransition example           solve s   torque RMS N m (unexplained base force RMS N): transition"
          "  cross-fade  Hermite")
    for r in out["transition"]:
        print(f"{r['example']:28} {r['solve_s']:7.2f} " + "  ".join(
            f"{r[k]:.2f} ({r[k + '_phantom']:.0f})" for k in ("transition", "crossfade", "hermite")))
    for r in out.get("ladder", []):
        print(f"ladder {r['transcription']:16} {r['steps']:4d} steps {r['variables']:6d} variables, "
              f"cost {r['cost']:.3f}")


if __name__ == "__main__":
    main()
