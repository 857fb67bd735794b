"""The fast path (issue 19) against IPOPT in the same run: Fatrop on the staged layout (spacetime/stages.py).

Run: .venv/bin/python bench/fast_spacetime_bench.py [--fast-iterations 100] [--quick]
For each problem, cold (from the default guess) and warm (from IPOPT's cold optimum, after an edit: the
jump's target moved +0.1 m, the acrobot's torque weight 10 -> 12), one solve each of built solvers: time,
iterations, status and ms per iteration, IPOPT beside Fatrop. Fatrop runs alone here (no fallback, no
refusal of contact problems), with its own iteration limit, in a forked child killed after LIMIT_S (on the
jump it can loop inside an iteration), so a failure shows as a failure. The load average is printed beside the figures
(the machine is shared); compare the ratios. Not a test: nothing here passes or fails.
"""

from __future__ import annotations

import argparse
import json
import os
import select
import signal
import time
from pathlib import Path

from physanim.spacetime import solve as engine
from physanim.spacetime.bounds import variable_bounds
from physanim.spacetime.luxo import LuxoJump, Target, initial_guess, problem_of
from physanim.spacetime.problem import Problem
from physanim.spacetime.transcription import default_guess
from physanim.tasks.spacetime import SpacetimeSpec

EXAMPLES = Path(__file__).parents[1] / "examples"
LIMIT_S = 120.0  # a Fatrop solve that has not returned by then is killed and reported so


def load() -> str:
    return "load {:.2f} {:.2f} {:.2f}".format(*os.getloadavg())


def _run(label: str, fn) -> dict:
    started = time.perf_counter()
    r = fn()
    wall = time.perf_counter() - started
    return {f"{label}_ms": 1e3 * wall, f"{label}_iterations": r.iterations, f"{label}_status": r.status,
            f"{label}_objective": r.objective, f"{label}_ms_per_iteration": 1e3 * wall / max(1, r.iterations)}


def _run_forked(label: str, fn, limit_s: float) -> dict:
    """_run in a forked child, killed after limit_s: Fatrop can loop inside an iteration on the jump."""
    read, write = os.pipe()
    pid = os.fork()
    if pid == 0:  # the child inherits the built solvers
        os.close(read)
        os.write(write, json.dumps(_run(label, fn)).encode())
        os._exit(0)
    os.close(write)
    ready, _, _ = select.select([read], [], [], limit_s)
    if ready:
        data = b""
        while chunk := os.read(read, 65536):
            data += chunk
        os.waitpid(pid, 0)
        os.close(read)
        return json.loads(data)
    os.kill(pid, signal.SIGKILL)
    os.waitpid(pid, 0)
    os.close(read)
    return {f"{label}_ms": 1e3 * limit_s, f"{label}_iterations": 0, f"{label}_status": f"no return in {limit_s:.0f} s",
            f"{label}_objective": float("nan"), f"{label}_ms_per_iteration": float("nan")}


def compare(name: str, problem: Problem, moved: Problem, method: str, guess, fast_iterations: int) -> dict:
    started = time.perf_counter()
    prepared = engine.prepare(problem, method, "ipopt")
    ipopt_build = time.perf_counter() - started
    started = time.perf_counter()
    cold_fast, warm_fast = prepared.fatrop(False, fast_iterations), prepared.fatrop(True, fast_iterations)
    fatrop_build = time.perf_counter() - started
    tr = prepared.transcribed
    lbx, ubx = variable_bounds(problem, tr)
    p, p_moved = tr.parameter_vector(problem), tr.parameter_vector(moved)
    x0 = tr.pack(guess)
    row = {"problem": name, "transcription": method, "variables": tr.nlp.n_variables,
           "staged_variables": cold_fast.staged.n_variables, "stages": cold_fast.staged.stages,
           "ipopt_build_s": ipopt_build, "fatrop_build_s": fatrop_build, "load_before": load()}
    cold = engine.solve(problem, transcription=method, guess=guess)
    row |= _run("ipopt_cold", lambda: engine.solve(problem, transcription=method, guess=guess).result)
    row |= _run_forked("fatrop_cold", lambda: cold_fast.solve(x0=x0, p=p, lbx=lbx, ubx=ubx), LIMIT_S)
    state = cold.warm_start()
    row |= _run("ipopt_warm", lambda: engine.solve(moved, transcription=method, warm_start=state).result)
    row |= _run_forked("fatrop_warm", lambda: warm_fast.solve(x0=cold.result.x, p=p_moved, lbx=lbx, ubx=ubx),
                       LIMIT_S)
    row["load_after"] = load()
    print(json.dumps(row), flush=True)
    return row


def luxo(method: str, steps: int, fast_iterations: int) -> dict:
    spec = LuxoJump(target=Target(x=0.3), transcription=method, steps=steps)
    problem = problem_of(spec)
    moved = problem_of(spec.model_copy(update={"target": Target(x=0.4)}))
    return compare(f"luxo jump {steps}", problem, moved, method, initial_guess(spec, problem), fast_iterations)


def example(name: str, fast_iterations: int, **edit: object) -> dict:
    data = json.loads((EXAMPLES / name).read_text()) | {"solver": "ipopt"}
    problem = SpacetimeSpec.model_validate(data).problem()
    moved = SpacetimeSpec.model_validate(data | edit).problem()
    method = data.get("transcription", "hermite_simpson")
    return compare(name.removesuffix(".json"), problem, moved, method, default_guess(problem), fast_iterations)


def _cell(r: dict, k: str) -> str:
    if r[f"{k}_status"].startswith("no return"):
        return r[f"{k}_status"]
    status = "" if r[f"{k}_status"] == "succeeded" else f", {r[k + '_status']}"
    return f"{r[k + '_ms']:.0f} ms ({r[k + '_iterations']} it{status})"


def table(rows: list[dict]) -> str:
    out = ["| problem | transcription | variables (staged) | IPOPT cold | Fatrop cold | IPOPT warm | Fatrop warm "
           "| ms/it IPOPT : Fatrop (warm) |", "|---|---|---:|---:|---:|---:|---:|---:|"]
    for r in rows:
        def cell(k: str, r: dict = r) -> str:
            return _cell(r, k)
        out.append(f"| {r['problem']} | {r['transcription']} | {r['variables']} ({r['staged_variables']}) | "
                   f"{cell('ipopt_cold')} | {cell('fatrop_cold')} | {cell('ipopt_warm')} | {cell('fatrop_warm')} | "
                   f"{r['ipopt_warm_ms_per_iteration']:.1f} : {r['fatrop_warm_ms_per_iteration']:.1f} |")
    return "\n".join(out)


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--fast-iterations", type=int, default=100, help="Fatrop's iteration limit")
    parser.add_argument("--quick", action="store_true", help="40 and 100 steps only")
    args = parser.parse_args()
    n = args.fast_iterations
    print(load(), flush=True)
    rows = [example("spacetime_particle.json", n, constraints=[
                {"type": "pose", "name": "A", "at": "start", "q": {"x": 0.0}, "v": {"x": 0.0}},
                {"type": "pose", "name": "B", "at": "end", "q": {"x": 2.1}, "v": {"x": 0.0}}]),
            example("spacetime_acrobot.json", n, objectives=[{"type": "torque_squared", "weight": 12.0},
                                                             {"type": "duration", "weight": 1.0}])]
    hs = (40,) if args.quick else (40, 80, 160)
    fd = (100,) if args.quick else (100, 400)
    rows += [luxo("hermite_simpson", s, n) for s in hs] + [luxo("finite_differences", s, n) for s in fd]
    print(load())
    print(table(rows))


if __name__ == "__main__":
    main()
