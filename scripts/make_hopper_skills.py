"""Calibrate the hopper's move_forward(v) table and ship it: `python scripts/make_hopper_skills.py`.

For each grid speed v the `raibert_hopper` graph's `speed` parameter is found by a secant search so that
the hopper, ramped up from rest at the table's acceleration and then held, averages v over whole hops
(control/graph/skills.py). `placement_gain` stays the preset's unless the hopper falls with it at that
speed; then the next of --gains is tried. Then the table is checked the way the supervisor uses it: at the
grid speeds and half-way between them (interpolated numbers), and over a script of speed changes.
Deterministic: no random numbers, the same rollouts every time.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from physanim.control.graph.presets import preset
from physanim.control.graph.scenario import GraphScenario
from physanim.control.graph.segments import SegmentedRun
from physanim.control.graph.skills import (
    LEGGED,
    GraphSkillTable,
    SkillEntry,
    cycle_speed,
    fell,
    legged_scenario,
    ramp,
    ramp_and_hold,
    secant,
    steady_speed,
)

HOPPER = LEGGED["hopper"]
OUT = Path(__file__).resolve().parents[1] / "backend" / "physanim" / "control" / "builtin" / HOPPER.table_file
HOLD_S, MEASURE_S = 30.0, 20.0  # s held at the speed after the ramp; s of it measured (whole hops): at low speeds
# the hop speed swings by +-0.25 m/s over a cycle of about five hops, and 20 s averages that out to about 0.01 m/s


def calibrate_speed(scenario: GraphScenario, velocity: float, fixed: dict[str, float], *, acceleration: float,
                    hold_s: float, measure_s: float) -> tuple[float, float]:
    """The `speed` parameter whose steady hopping (with the other numbers `fixed`, `speed` ramped up to it)
    averages `velocity` m/s: a secant search from speed = velocity, the second guess as if speed were
    proportional. Returns (speed, measured speed)."""

    def measured(speed: float) -> float:
        try:
            return steady_speed(HOPPER, scenario, lambda ref: {**fixed, "speed": ref}, speed,
                                acceleration=acceleration, hold_s=hold_s, measure_s=measure_s)
        except ValueError as down:
            raise ValueError(f"the hopper falls at speed {speed:.3f} (for {velocity} m/s): {down}") from None

    if velocity == 0.0:  # symmetric: hopping in place needs no calibration
        return 0.0, measured(0.0)
    return secant(measured, velocity, velocity, lambda m0: velocity * velocity / m0 if m0 > 0 else 0.9 * velocity)


def calibrate(grid: list[float], gains: list[float], acceleration: float) -> GraphSkillTable:
    scenario = legged_scenario("hopper")
    entries = []
    for v in grid:
        for k, gain in enumerate(gains):
            try:
                speed, measured = calibrate_speed(scenario, v, {"placement_gain": gain}, acceleration=acceleration,
                                                  hold_s=HOLD_S, measure_s=MEASURE_S)
                break
            except ValueError as fall:
                if k == len(gains) - 1:
                    raise
                print(f"  v = {v}: {fall}; trying placement_gain {gains[k + 1]}")
        entries.append(SkillEntry(velocity=v, parameters={"speed": round(speed, 5), "placement_gain": gain},
                                measured_speed=round(measured, 5)))
        print(f"v = {v:6.4f} m/s: speed {speed:.4f}, placement_gain {gain}, measured {measured:.4f} m/s", flush=True)
    return GraphSkillTable(acceleration=acceleration, move_forward=entries)


def check(table: GraphSkillTable) -> None:
    """Speed errors at grid and interpolated speeds, and a script of changes (no fall allowed)."""
    scenario = legged_scenario("hopper", table.dt, table.integrator)
    vs = [e.velocity for e in table.move_forward]
    points = sorted(set(vs) | {round((a + b) / 2, 4) for a, b in zip(vs, vs[1:], strict=False)})
    for v in points:
        run = ramp_and_hold(scenario, table.parameters, v, acceleration=table.acceleration, hold_s=HOLD_S)
        Z = run.run().x
        speed = cycle_speed(HOPPER, scenario, Z, after=len(Z) * scenario.dt - MEASURE_S)
        error = f"{abs(speed - v) / v:6.2%}" if v else f"{speed:+.4f} m/s"
        kind = "grid" if v in vs else "interpolated"
        print(f"check {kind:12s} v = {v:6.3f}: measured {speed:.4f} m/s, error {error}", flush=True)
    top = max(vs)
    plan = [(top, 6.0), (0.0, 6.0), (top / 2, 6.0), (top, 6.0), (0.0, 6.0), (top, 6.0), (top / 4, 6.0)]
    run, ref, steps = SegmentedRun(scenario), 0.0, int(round(0.1 / scenario.dt))
    for goal, duration in plan:
        for _ in range(int(round(duration / 0.1))):
            ref = ramp(ref, goal, table.acceleration, 0.1)
            run.advance(table.parameters(ref), steps)
    Z = run.run().x
    said = fell(HOPPER, scenario, Z)
    n = int(round(6.0 / scenario.dt))
    x = Z[:, 0]
    means = [(x[(i + 1) * n] - x[i * n + n // 2]) / (n // 2 * scenario.dt) for i in range(len(plan))]
    print(f"script {[g for g, _ in plan]}: second-half speeds {np.round(means, 3).tolist()}; "
          f"{said or 'no fall'}; max pitch {np.abs(Z[:, 2]).max():.3f} rad", flush=True)
    if said:
        raise SystemExit(f"the table fails its script: {said}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--top", type=float, default=1.75, help="highest grid speed (m/s)")
    parser.add_argument("--step", type=float, default=0.125, help="grid spacing (m/s)")
    parser.add_argument("--acceleration", type=float, default=1.0, help="fastest change of command (m/s^2)")
    parser.add_argument("--gains", type=float, nargs="+", default=None, help="placement gains to try in order")
    parser.add_argument("-o", "--output", type=Path, default=OUT)
    args = parser.parse_args()
    started = time.perf_counter()
    grid = [round(v, 6) for v in np.arange(0.0, args.top + 1e-9, args.step)]
    gains = args.gains or [preset("raibert_hopper")["parameters"]["placement_gain"], 0.06, 0.1, 0.12]
    table = calibrate(grid, gains, args.acceleration)
    calibrated = time.perf_counter() - started
    check(table)
    args.output.write_text(table.model_dump_json(indent=1) + "\n")
    checked = time.perf_counter() - started - calibrated
    print(f"{len(grid)} speeds calibrated in {calibrated:.1f} s, checked in {checked:.1f} s -> {args.output}")


if __name__ == "__main__":
    main()
