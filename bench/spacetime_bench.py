"""Spacetime benchmarks: the Luxo jump (cold, and warm after moving the target) and the acrobot
swing-up against Drake's DirectCollocation (IPOPT and SNOPT), all in one run.

Run: .venv/bin/python bench/spacetime_bench.py [--repeats 5] [--no-drake]
Prints a JSON document and a table. References in the same run, as ratios (the machine is shared):
- Luxo: the same NLP and solver with CasADi's own (SX, virtual machine) derivatives instead of the
  compiled per-template ones;
- acrobot: Drake 1.51 (pydrake, a bench-only dependency) with the same knots, bounds, cost and
  initial guess. Drake's running cost is trapezoidal between knots, ours Simpson's rule over
  knots and midpoints, so the optima agree to the quadrature, not to the last digit.
Times are solve times of built problems (median of repeats); build times are listed apart.
Not a test: nothing here passes or fails.
"""

from __future__ import annotations

import argparse
import json
import statistics
import time

import numpy as np

from physanim.models.library import load_model
from physanim.spacetime import solve as engine
from physanim.spacetime.bounds import variable_bounds
from physanim.spacetime.ipopt import IpoptSolver
from physanim.spacetime.luxo import LuxoJump, Target, initial_guess, jump_validity, problem_of
from physanim.spacetime.problem import Problem
from physanim.spacetime.transcription import Guess

ACROBOT = {"knots": 21, "min_step": 0.05, "max_step": 0.2, "torque": 10.0, "R": 10.0, "guess_duration": 4.0}


def median_time(fn, repeats: int) -> tuple[float, object]:
    samples, out = [], None
    for _ in range(repeats):
        started = time.perf_counter()
        out = fn()
        samples.append(time.perf_counter() - started)
    return statistics.median(samples), out


# --- Luxo ---------------------------------------------------------------------------------------


def luxo(repeats: int, transcription: str, steps: int) -> dict:
    spec = LuxoJump(target={"x": 0.3}, transcription=transcription, steps=steps)
    problem = problem_of(spec)
    started = time.perf_counter()
    prepared = engine.prepare(problem, spec.transcription)
    build = time.perf_counter() - started
    guess = initial_guess(spec, problem)
    cold_s, cold = median_time(lambda: engine.solve(problem, transcription=spec.transcription, guess=guess), repeats)
    moved = problem_of(spec.model_copy(update={"target": Target(x=0.4)}))
    state = cold.warm_start()
    warm_s, warm = median_time(lambda: engine.solve(moved, transcription=spec.transcription, warm_start=state),
                               repeats)
    # reference: the same NLP with CasADi's own derivatives (expanded SX, evaluated in its virtual machine)
    tr = prepared.transcribed
    started = time.perf_counter()
    plain = IpoptSolver(tr.nlp, engine.COLD_OPTIONS | {"max_iter": 500})
    plain_build = time.perf_counter() - started
    lbx, ubx = variable_bounds(problem, tr)
    x0 = np.clip(tr.pack(guess), lbx, ubx)
    plain_s, plain_result = median_time(
        lambda: plain.solve(x0=x0, p=tr.parameter_vector(problem), lbx=lbx, ubx=ubx),
        max(1, repeats // 2))
    samples = int(cold.unique().size)
    replay = jump_validity(cold, spec.target.x)["resimulated_flight_landing_error_m"]
    return {
        "replayed_flight_landing_error_m": replay,
        "transcription": spec.transcription, "intervals": spec.steps, "time_samples": samples,
        "variables": tr.nlp.n_variables, "constraints": int(tr.nlp.g.numel()), "build_s": build,
        "cold_s": cold_s, "cold_iterations": cold.result.iterations, "cold_status": cold.result.status,
        "warm_s": warm_s, "warm_iterations": warm.result.iterations, "warm_status": warm.result.status,
        "sx_build_s": plain_build, "sx_cold_s": plain_s, "sx_cold_iterations": plain_result.iterations,
    }


# --- acrobot ------------------------------------------------------------------------------------


def acrobot_problem() -> Problem:
    a = ACROBOT
    n = a["knots"] - 1
    return Problem.model_validate({
        "model": load_model("acrobot").model_dump(),
        "phases": [{"name": "swing", "steps": n, "min_duration": n * a["min_step"], "max_duration": n * a["max_step"]}],
        "constraints": [
            {"type": "pose", "at": "start", "q": {"shoulder": 0.0, "elbow": 0.0}, "v": {"shoulder": 0.0, "elbow": 0.0}},
            {"type": "pose", "at": "end", "q": {"shoulder": np.pi, "elbow": 0.0}, "v": {"shoulder": 0.0, "elbow": 0.0}},
            {"type": "torque_limits", "limits": {"elbow_motor": [-a["torque"], a["torque"]]}}],
        "objectives": [{"type": "torque_squared", "weight": a["R"]}, {"type": "duration", "weight": 1.0}]})


def acrobot_physanim(repeats: int) -> dict:
    problem = acrobot_problem()
    T = ACROBOT["guess_duration"]
    guess = Guess(np.array([0.0, T]), np.array([[0.0, 0.0], [np.pi, 0.0]]), durations=[T])  # the line Drake starts on
    started = time.perf_counter()
    engine.prepare(problem, "hermite_simpson")
    build = time.perf_counter() - started
    solve_s, solution = median_time(lambda: engine.solve(problem, transcription="hermite_simpson", guess=guess),
                                    repeats)
    return {"build_s": build, "solve_s": solve_s, "iterations": solution.result.iterations,
            "status": solution.result.status, "duration_s": float(solution.durations[0]),
            "objective": solution.result.objective}


def acrobot_drake(repeats: int, solver_name: str) -> dict:
    from pydrake.all import DirectCollocation, PiecewisePolynomial, SnoptSolver
    from pydrake.all import IpoptSolver as DrakeIpopt
    from pydrake.examples import AcrobotPlant

    a = ACROBOT
    solver = DrakeIpopt() if solver_name == "ipopt" else SnoptSolver()
    if not solver.available():
        return {"status": "unavailable"}
    holder = {}  # Drake needs the plant and its context alive until Solve returns

    def build():
        plant = AcrobotPlant()
        context = plant.CreateDefaultContext()
        params = plant.get_mutable_parameters(context)
        params.set_b1(0.0)  # physanim's acrobot has no joint friction
        params.set_b2(0.0)
        dircol = DirectCollocation(plant, context, num_time_samples=a["knots"], minimum_time_step=a["min_step"],
                                   maximum_time_step=a["max_step"],
                                   input_port_index=plant.get_input_port(0).get_index())
        prog = dircol.prog()
        dircol.AddEqualTimeIntervalsConstraints()
        u = dircol.input()
        dircol.AddConstraintToAllKnotPoints(-a["torque"] <= u[0])
        dircol.AddConstraintToAllKnotPoints(u[0] <= a["torque"])
        prog.AddBoundingBoxConstraint([0, 0, 0, 0], [0, 0, 0, 0], dircol.initial_state())
        xf = [np.pi, 0, 0, 0]
        prog.AddBoundingBoxConstraint(xf, xf, dircol.final_state())
        dircol.AddRunningCost(a["R"] * u[0] ** 2)
        dircol.AddFinalCost(dircol.time())
        guess = PiecewisePolynomial.FirstOrderHold([0.0, a["guess_duration"]], np.column_stack([[0, 0, 0, 0], xf]))
        dircol.SetInitialTrajectory(PiecewisePolynomial(), guess)
        holder.update(plant=plant, context=context, dircol=dircol)
        return prog

    started = time.perf_counter()
    prog = build()
    build_s = time.perf_counter() - started
    solve_s, result = median_time(lambda: solver.Solve(prog), repeats)
    dircol = holder["dircol"]
    times = dircol.GetSampleTimes(result)
    details = result.get_solver_details()
    iterations = getattr(details, "iteration_count", None) if solver_name == "ipopt" else None
    return {"build_s": build_s, "solve_s": solve_s, "iterations": iterations,
            "status": "succeeded" if result.is_success() else str(result.get_solution_result()),
            "duration_s": float(times[-1]), "objective": float(result.get_optimal_cost())}


# --- main ---------------------------------------------------------------------------------------


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--no-drake", action="store_true")
    args = parser.parse_args()
    out = {"luxo": [luxo(args.repeats, "finite_differences", 100), luxo(args.repeats, "hermite_simpson", 40)],
           "acrobot": {"physanim": acrobot_physanim(args.repeats)}}
    if not args.no_drake:
        for name in ("ipopt", "snopt"):
            out["acrobot"][f"drake_{name}"] = acrobot_drake(args.repeats, name)
    ours = out["acrobot"]["physanim"]["solve_s"]
    for name in ("drake_ipopt", "drake_snopt"):
        if name in out["acrobot"] and "solve_s" in out["acrobot"][name]:
            out["acrobot"][name]["over_physanim"] = out["acrobot"][name]["solve_s"] / ours
    for lx in out["luxo"]:
        lx["sx_over_compiled"] = lx["sx_cold_s"] / lx["cold_s"]
    print(json.dumps(out, indent=2))
    print()
    print("Luxo jump, target 0.3 m (then 0.4 m), 3 hinges")
    print("| transcription | steps (samples) | variables | build | cold | warm, +0.1 m "
          "| cold with CasADi SX derivatives | replayed flight lands off by |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|")
    for lx in out["luxo"]:
        print(f"| {lx['transcription']} | {lx['intervals']} ({lx['time_samples']}) | {lx['variables']} | "
              f"{lx['build_s']:.2f} s | {lx['cold_s'] * 1e3:.0f} ms ({lx['cold_iterations']} it) | "
              f"{lx['warm_s'] * 1e3:.0f} ms ({lx['warm_iterations']} it) | {lx['sx_cold_s'] * 1e3:.0f} ms "
              f"({lx['sx_over_compiled']:.1f}x) | {lx['replayed_flight_landing_error_m'] * 1e3:.1f} mm |")
    print()
    print(f"Acrobot swing-up ({ACROBOT['knots']} knots, |u| <= {ACROBOT['torque']} N m, cost R u^2 + T)")
    print("| solver | solve | iterations | duration | objective | vs physanim |\n|---|---:|---:|---:|---:|---:|")
    for name, row in out["acrobot"].items():
        if "solve_s" not in row:
            print(f"| {name} | {row['status']} | | | | |")
            continue
        ratio = row.get("over_physanim", 1.0)
        iterations = "-" if row["iterations"] is None else row["iterations"]
        print(f"| {name} | {row['solve_s'] * 1e3:.1f} ms | {iterations} | {row['duration_s']:.3f} s | "
              f"{row['objective']:.3f} | {ratio:.2f}x |")


if __name__ == "__main__":
    main()
