"""Probe the humanoid's standing broad jump (issue 15) with the spacetime engine as it is, piece by piece, so
that whoever takes it up next starts from measured sub-problems instead of the whole jump.

Cases (finite differences by default, IPOPT from a crouch-and-parabola guess):
- stand: one stance on both flat feet (four points each) from a pinned upper body, at rest at both ends;
- flight: one flight from a fully pinned state 0.2 m above the floor;
- fall: that flight, then a landing on both feet (inelastic impact) coming to rest;
- takeoff_flight: the stance, then a flight (the centre of mass 1.05 m high at its end, elastic);
- jump: take-off, flight, landing with the pelvis over (--x, --z) at touchdown (elastic).

The start pins only what the held feet leave free (upper body, pelvis x, z and rotation; velocities of the
upper body and pelvis vx, vz, wy, wz): the feet close a chain through the legs, and pinning more repeats rows.

Usage: python scripts/probe_humanoid_jump.py CASE [--transcription finite_differences] [--steps 8,6,8]
[--flight 0.36] [--x 0.6] [--z 0.2] [--iterations 300] [--knee-bent 0.15] [--feet all|inner]
[--ipopt perturb_always_cd=yes ...]. Prints IPOPT's
progress every 20 iterations and the outcome. The first run compiles the 3D templates (about 5 minutes of gcc;
cached on disk). Not run by the tests.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "backend"))

from physanim.models.library import load_model  # noqa: E402
from physanim.spacetime import solve as engine  # noqa: E402
from physanim.spacetime.bounds import variable_bounds  # noqa: E402
from physanim.spacetime.ipopt import IpoptSolver  # noqa: E402
from physanim.spacetime.nlp import SolveResult, violated_constraints  # noqa: E402
from physanim.spacetime.problem import Problem  # noqa: E402
from physanim.spacetime.transcription import Guess  # noqa: E402

ALL_FEET = [f"{end}_{side}_{edge}" for side in "lr" for end in ("heel", "toe") for edge in ("in", "out")]
FEET = ALL_FEET  # --feet inner: each foot held on its inner edge only (two pyramids, the outer points kept above)
UPRIGHT = {f"{joint}_q{axis}": 1.0 if axis == "w" else 0.0 for joint in ("root", "waist") for axis in "wxyz"}
HIP_HEIGHT = 0.05 + 0.84 + 0.08  # pelvis origin above the floor when standing: hip offset, legs, foot
STANCE, LANDING = 0.48, 0.48  # s
KNEE_BENT = 0.0  # rad: --knee-bent, the knees kept at least this bent (a straight leg with its foot held is singular)


def pinned_velocities(model) -> dict[str, float]:  # noqa: ANN001
    upper = [v for v in model.velocity_names() if v.split("_")[0] in ("waist", "shoulder", "elbow")]
    return {v: 0.0 for v in upper + ["root_vx", "root_vz", "root_wy", "root_wz"]}


def crouch(model, x: float, z: float, depth: float, lift: float = 0.0) -> np.ndarray:  # noqa: ANN001
    """The pose with hips and ankles bent by `depth` and knees by twice that (feet flat, under the hips)."""
    names = model.coordinate_names()
    q, at = np.zeros(len(names)), {n: i for i, n in enumerate(names)}
    for joint in ("root", "waist", "shoulder_l", "shoulder_r"):
        q[at[f"{joint}_qw"]] = 1.0
    for side in "lr":
        q[at[f"hip_{side}_qw"]], q[at[f"hip_{side}_qz"]] = np.cos(depth / 2), np.sin(depth / 2)
        q[at[f"knee_{side}"]], q[at[f"ankle_{side}"]] = -2 * depth, depth
    q[at["root_x"]], q[at["root_z"]] = x, z
    q[at["root_y"]] = 0.05 + 0.84 * np.cos(depth) + 0.08 + lift
    return q


def jump_guess(model, flight: float, x: float, z: float) -> Guess:  # noqa: ANN001
    """Crouch and stand in the take-off, the pelvis on a parabola in flight, crouch and stand in the landing."""
    t = np.linspace(0.0, STANCE + flight + LANDING, 200)
    q = []
    for ti in t:
        if ti < STANCE:
            q.append(crouch(model, 0.0, 0.0, 0.6 * np.sin(np.pi * min(ti / STANCE / 0.8, 1.0))))
        elif ti < STANCE + flight:
            s, tf = (ti - STANCE) / flight, ti - STANCE
            q.append(crouch(model, x * s, z * s, 0.0, 0.5 * 9.81 * tf * (flight - tf)))
        else:
            q.append(crouch(model, x, z, 0.5 * np.sin(np.pi * (ti - STANCE - flight) / LANDING)))
    return Guess(t, np.array(q))


def problem_and_guess(case: str, steps: list[int], flight: float, x: float, z: float) -> tuple[Problem, Guess | None]:
    model = load_model("humanoid")
    start = {"type": "pose", "name": "start", "at": "start", "q": {"root_x": 0.0, "root_z": 0.0, **UPRIGHT},
             "v": pinned_velocities(model)}
    end = {"type": "pose", "name": "end", "at": "end", "q": UPRIGHT, "v": pinned_velocities(model)}
    in_air = {"type": "pose", "name": "start", "at": "start",
              "q": dict(zip(model.coordinate_names(), crouch(model, 0.0, 0.0, 0.0, 0.2).tolist(), strict=True)),
              "v": {v: 0.0 for v in model.velocity_names()}}
    bent = {f"knee_{side}": (-2.6, -KNEE_BENT) for side in "lr"}
    limits = [{"type": "torque_limits"}, {"type": "joint_limits", "limits": bent if KNEE_BENT else None}]
    takeoff = {"name": "takeoff", "contacts": FEET, "steps": steps[0], "duration": STANCE}
    air = {"name": "flight", "contacts": [], "steps": steps[1], "duration": flight}
    landing = {"name": "landing", "contacts": FEET, "steps": steps[2], "duration": LANDING}
    guess = jump_guess(model, flight, x, z)
    cases = {
        "stand": ([takeoff], [start, end, *limits]),
        "flight": ([air], [in_air, {**end, "v": {}}, *limits]),
        "fall": ([air, landing], [in_air, end, *limits, {"type": "ground_clearance"}]),
        "takeoff_flight": ([takeoff, air], [start, {"type": "com", "name": "up", "at": "end", "position": {"y": 1.05},
                                                    "elastic": True}, *limits, {"type": "ground_clearance"}]),
        "jump": ([takeoff, air, landing], [start, {"type": "pose", "name": "target", "at": "landing.start",
                                                   "q": {"root_x": x, "root_z": z}, "elastic": True},
                                           end, *limits, {"type": "ground_clearance"}]),
    }
    phases, constraints = cases[case]
    problem = Problem.model_validate({"model": model, "phases": phases, "constraints": constraints,
                                      "objectives": [{"type": "torque_squared"}]})
    starts_on_floor = case in ("stand", "takeoff_flight", "jump")
    if not starts_on_floor:
        return problem, None
    span = problem.nominal_times()[-1]
    keep = guess.times <= span + 1e-9
    return problem, Guess(guess.times[keep], guess.q[keep])


def solve_with_options(problem: Problem, transcription: str, guess: Guess, iterations: int, given: list[str],
                       report) -> tuple[SolveResult, list]:  # noqa: ANN001
    """engine.solve's cold path with IPOPT options added (numbers as numbers, the rest as strings): the result and
    its violated constraints."""
    options = dict(engine.COLD_OPTIONS) | {"max_iter": iterations}
    for item in given:
        key, value = item.split("=", 1)
        try:
            options[key] = int(value) if value.lstrip("-").isdigit() else float(value)
        except ValueError:
            options[key] = value
    prepared = engine.prepared_structure(problem, transcription)
    tr = prepared.transcribed
    lbx, ubx = variable_bounds(problem, tr)
    p = tr.parameter_vector(problem)
    solver = IpoptSolver(tr.nlp, options, prepared.derivatives())
    r = solver.solve(x0=np.clip(tr.pack(guess), lbx, ubx), p=p, lbx=lbx, ubx=ubx, report=report)
    return r, violated_constraints(tr.nlp, r.g, r.x, lbx, ubx)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("case", choices=["stand", "flight", "fall", "takeoff_flight", "jump"])
    parser.add_argument("--transcription", default="finite_differences")
    parser.add_argument("--steps", default="8,6,8")
    parser.add_argument("--flight", type=float, default=0.36)
    parser.add_argument("--x", type=float, default=0.6)
    parser.add_argument("--z", type=float, default=0.2)
    parser.add_argument("--iterations", type=int, default=300)
    parser.add_argument("--knee-bent", type=float, default=0.0)
    parser.add_argument("--feet", choices=["all", "inner"], default="all")
    parser.add_argument("--ipopt", action="append", default=[], metavar="OPTION=VALUE",
                        help="an IPOPT option over the engine's cold ones (repeatable), e.g. perturb_always_cd=yes")
    args = parser.parse_args()
    global KNEE_BENT, FEET
    KNEE_BENT = args.knee_bent
    FEET = ALL_FEET if args.feet == "all" else [c for c in ALL_FEET if c.endswith("_in")]
    steps = [int(s) for s in args.steps.split(",")]
    problem, guess = problem_and_guess(args.case, steps, args.flight, args.x, args.z)
    started = time.perf_counter()
    engine.prepare(problem, args.transcription, "ipopt", args.iterations)
    print(f"built in {time.perf_counter() - started:.1f} s", flush=True)

    def report(p) -> None:  # noqa: ANN001
        if p.iteration % 20 == 0:
            print(p.iteration, f"{p.objective:.4g}", p.message, flush=True)

    if args.ipopt:  # the engine's cold solve with other IPOPT options, on the same built derivatives
        r, violated = solve_with_options(problem, args.transcription, guess, args.iterations, args.ipopt, report)
    else:
        solution = engine.solve(problem, transcription=args.transcription, guess=guess,
                                max_iterations=args.iterations, report=report)
        r, violated = solution.result, solution.violated
    print(f"{args.case}: {r.status} ({r.return_status}) after {r.iterations} iterations, {r.wall_time_s:.1f} s; "
          f"objective {r.objective:.4g}, largest violation {r.constraint_violation:.2e}")
    for v in violated[:5]:
        print(f"  violated: {v.name} at {v.time} s by {v.size:.3g}")


if __name__ == "__main__":
    main()
