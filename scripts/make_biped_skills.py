"""Tune the planar biped's move_forward(v) table and ship it: `python scripts/make_biped_skills.py`.

SIMBICON (`simbicon_walk`) has no speed parameter. For each grid speed v (0, 0.1, ..., --top m/s) two of its
numbers, the step time `dt0` and the torso's lean `torso_target`, are tuned by CMA-ES (the `tune` task's,
seeded, a small budget: control/graph/skills.tune_numbers) for the objective speed v (relative error, from
4 s on) + an upright torso + the hips above 0.9 m, over 12 s walks from the preset's start. The grid is
walked outward from the preset's own speed (about 0.46 m/s): 0.5 first, from the preset's numbers, then up
and then down, each point starting from its neighbour's numbers with a small step and anchored to them, so
neighbours are one family of gaits and interpolating between them gives a gait in between. Then
`torso_target` is calibrated by a secant search so that 30 s walks average v over whole strides (right foot
strike to right foot strike) in their last 20 s. Then the table is checked the way the supervisor uses it:
ramped from stepping in place at the table's acceleration, at the grid speeds and half-way between them
(interpolated numbers), and over a script of speed changes; `slowest` is the slowest grid speed from which
up every checked speed is within 10 %.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from physanim.control.graph.presets import preset
from physanim.control.graph.segments import SegmentedRun
from physanim.control.graph.skills import (
    LEGGED,
    GraphSkillTable,
    SkillEntry,
    fell,
    legged_scenario,
    ramp,
    secant,
    steady_speed,
    tune_numbers,
)
from physanim.control.objectives import ObjectiveTerm

BIPED = LEGGED["biped"]
OUT = Path(__file__).resolve().parents[1] / "backend" / "physanim" / "control" / "builtin" / BIPED.table_file
BOUNDS = {"torso_target": (-0.3, 0.2), "dt0": (0.15, 0.45)}  # dt0 above 0.5 s falls (a 20 s sweep)
TUNE_S, SETTLE_S = 12.0, 4.0  # s per tuning rollout; s of it not measured
HOLD_S, MEASURE_S = 30.0, 20.0  # s held (calibration, check); s of it measured, whole strides
UPRIGHT, ANCHOR = 1.0, 0.005  # weights: mean squared torso pitch (rad^2); pull to the neighbour's numbers
SLOPE = -3.5  # m/s per rad of torso_target near the preset (a sweep): the secant's first step
TOLERANCE = 0.1  # relative speed error that `slowest` asks of every checked speed from it up


def terms(v: float) -> list[ObjectiveTerm]:
    return [ObjectiveTerm(type="speed", coordinate="base_x", value=v, after=SETTLE_S, weight=1.0 / max(v, 0.2) ** 2),
            ObjectiveTerm(type="upright", coordinate="base_theta", value=0.0, weight=UPRIGHT),
            ObjectiveTerm(type="height", coordinate="base_y", value=0.9, weight=100.0)]


def tune(grid: list[float], generations: int, population: int, seed: int, processes: int) -> dict[float, dict]:
    """Each grid speed's (dt0, torso_target), tuned outward from the grid point nearest the preset's speed."""
    own = preset(BIPED.graph)["parameters"]
    first = min(grid, key=lambda v: abs(v - 0.46))
    up, down = [v for v in grid if v > first], [v for v in grid if v < first][::-1]
    tuned: dict[float, dict] = {}
    for v in [first, *up, *down]:
        neighbour = None if v == first else max((u for u in tuned if u < v), default=None) if v > first else \
            min(u for u in tuned if u > v)
        start = {n: own[n] for n in BOUNDS} if neighbour is None else tuned[neighbour]
        scenario = legged_scenario("biped", duration=TUNE_S, parameters=start)
        t = time.perf_counter()
        numbers, result = tune_numbers(scenario, BOUNDS, terms(v), anchor=0.0 if neighbour is None else ANCHOR,
                                       generations=generations, population=population,
                                       sigma=0.25 if neighbour is None else 0.1, seed=seed, processes=processes)
        tuned[v] = numbers
        print(f"tune v = {v:4.2f} m/s: {_fmt(numbers)} objective {result.objective:.2e} (from "
              f"{result.initial_objective:.2e}, {result.evaluations} walks, {time.perf_counter() - t:.1f} s)",
              flush=True)
    return tuned


def calibrate(v: float, numbers: dict[str, float]) -> tuple[float, float]:
    """torso_target whose 30 s walk (the other numbers these) averages v over its last 20 s of whole strides."""
    scenario = legged_scenario("biped")

    def measured(lean: float) -> float:
        return steady_speed(BIPED, scenario, lambda _: {**numbers, "torso_target": lean}, 0.0, acceleration=1.0,
                            hold_s=HOLD_S, measure_s=MEASURE_S)

    x0 = numbers["torso_target"]
    return secant(measured, v, x0, lambda m0: x0 + (v - m0) / SLOPE)


def check(table: GraphSkillTable) -> dict[float, float]:
    """Speed errors at grid and interpolated speeds, ramped from stepping in place, and a script of changes (no
    fall allowed). Returns the relative error at each checked speed above 0."""
    scenario = legged_scenario("biped", table.dt, table.integrator)
    vs = [e.velocity for e in table.move_forward]
    points = sorted(set(vs) | {round((a + b) / 2, 4) for a, b in zip(vs, vs[1:], strict=False)})
    errors = {}
    for v in points:
        speed = steady_speed(BIPED, scenario, table.parameters, v, acceleration=table.acceleration, hold_s=HOLD_S,
                             measure_s=MEASURE_S)
        kind = "grid" if v in vs else "interpolated"
        if v:
            errors[v] = abs(speed - v) / v
        print(f"check {kind:12s} v = {v:5.3f}: measured {speed:.4f} m/s, "
              f"{f'error {errors[v]:6.2%}' if v else f'{speed:+.4f} m/s'}", flush=True)
    top = max(vs)
    plan = [(top, 10.0), (0.0, 8.0), (top / 2, 8.0), (top, 8.0), (0.3, 8.0), (0.0, 8.0), (0.8 * top, 8.0)]
    run, ref, steps = SegmentedRun(scenario), 0.0, int(round(0.1 / scenario.dt))
    marks = [0]
    for goal, duration in plan:
        for _ in range(int(round(duration / 0.1))):
            ref = ramp(ref, goal, table.acceleration, 0.1)
            run.advance(table.parameters(ref), steps)
        marks.append(run.steps)
    Z = run.run().x
    said = fell(BIPED, scenario, Z)
    x = Z[:, 0]
    means = [(x[b] - x[(a + b) // 2]) / ((b - (a + b) // 2) * scenario.dt) for a, b in zip(marks, marks[1:],
                                                                                          strict=False)]
    print(f"script {[round(g, 3) for g, _ in plan]}: second-half speeds {np.round(means, 3).tolist()}; "
          f"{said or 'no fall'}; max pitch {np.abs(Z[:, 2]).max():.3f} rad, min hip height {Z[:, 1].min():.3f} m",
          flush=True)
    if said:
        raise SystemExit(f"the table fails its script: {said}")
    return errors


def _fmt(numbers: dict[str, float]) -> str:
    return ", ".join(f"{n} {x:+.4f}" for n, x in numbers.items())


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--top", type=float, default=1.0, help="highest grid speed (m/s)")
    parser.add_argument("--step", type=float, default=0.1, help="grid spacing (m/s)")
    parser.add_argument("--acceleration", type=float, default=0.5, help="fastest change of command (m/s^2)")
    parser.add_argument("--generations", type=int, default=10)
    parser.add_argument("--population", type=int, default=8)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--processes", type=int, default=1, help="rollout processes for the tuning")
    parser.add_argument("-o", "--output", type=Path, default=OUT)
    args = parser.parse_args()
    started = time.perf_counter()
    grid = [round(v, 6) for v in np.arange(0.0, args.top + 1e-9, args.step)]
    tuned = tune(grid, args.generations, args.population, args.seed, args.processes)
    done = time.perf_counter()
    entries = []
    for v in grid:
        lean, measured = calibrate(v, tuned[v])
        numbers = {**tuned[v], "torso_target": lean}
        entries.append(SkillEntry(velocity=v, parameters={n: round(x, 5) for n, x in numbers.items()},
                                  measured_speed=round(measured, 5)))
        print(f"calibrate v = {v:4.2f} m/s: {_fmt(numbers)}, measured {measured:.4f} m/s", flush=True)
    calibrated = time.perf_counter()
    table = GraphSkillTable(creature="biped", graph=BIPED.graph, acceleration=args.acceleration,
                            move_forward=entries)
    errors = check(table)
    # the slowest grid speed from which up every checked speed (grid and interpolated) holds within 10 %
    slowest = min(v for v in grid if v > 0 and all(e <= TOLERANCE for u, e in errors.items() if u >= v))
    table = table.model_copy(update={"slowest": slowest})
    args.output.write_text(table.model_dump_json(indent=1) + "\n")
    print(f"{len(grid)} speeds tuned in {done - started:.1f} s, calibrated in {calibrated - done:.1f} s, checked in "
          f"{time.perf_counter() - calibrated:.1f} s; move_forward holds {slowest}-{max(grid)} m/s within "
          f"{TOLERANCE:.0%} -> {args.output}")


if __name__ == "__main__":
    main()
