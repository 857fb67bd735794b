"""The fast path: problems laid out in stages (spacetime/stages.py) and solved by Fatrop, IPOPT when it fails.

Same optimum as IPOPT from the same start, the same failure reporting, and a failed fast solve handed to
IPOPT with the result saying so."""

import json
from pathlib import Path

import casadi as ca
import numpy as np
import pytest

from physanim.spacetime import solve as engine
from physanim.spacetime.luxo import LuxoJump, Target, problem_of
from physanim.spacetime.problem import Problem
from physanim.spacetime.stages import stage
from physanim.tasks.spacetime import SpacetimeSpec

EXAMPLES = Path(__file__).parents[3] / "examples"


def _example(name: str, **update: object) -> Problem:
    data = json.loads((EXAMPLES / name).read_text()) | {"solver": "ipopt"} | update
    return SpacetimeSpec.model_validate(data).problem()


def _same_optimum(a: engine.Solution, b: engine.Solution) -> None:
    assert a.result.status == b.result.status == "succeeded"
    assert a.result.objective == pytest.approx(b.result.objective, rel=1e-6)
    assert np.allclose(a.q[-1], b.q[-1], atol=1e-5)


def test_the_staged_layout_is_the_same_problem() -> None:
    """At any point, the staged NLP's objective and original rows are the NLP's; its gaps are closed."""
    problem = _example("spacetime_acrobot.json")
    tr = engine.prepare(problem, "hermite_simpson").transcribed
    s = stage(tr.nlp, tr.groups, tr.variable_nodes)
    x = np.random.default_rng(1).normal(size=tr.nlp.n_variables)
    p = tr.parameter_vector(problem)
    f, g = (np.asarray(v).ravel() for v in ca.Function("nlp", [tr.nlp.x, tr.nlp.p], [tr.nlp.f, tr.nlp.g])(x, p))
    fs, gs = (np.asarray(v).ravel() for v in ca.Function("staged", [s.x, s.p], [s.f, s.g])(s.x_of(x), p))
    assert fs == pytest.approx(f, rel=1e-12)
    assert np.allclose(gs[s.row >= 0], g[s.row[s.row >= 0]], rtol=1e-12, atol=1e-12)
    assert np.all(gs[s.row < 0] == 0.0)
    assert np.array_equal(s.original_x(s.x_of(x), x.size), x)
    assert sum(s.nx) + sum(s.nu) == s.n_variables and s.nx[0] == 0


def test_the_particle_is_solved_by_fatrop_at_ipopt_s_optimum() -> None:
    problem = _example("spacetime_particle.json")
    fast = engine.solve(problem, transcription="finite_differences", solver="fatrop")
    ipopt = engine.solve(problem, transcription="finite_differences", solver="ipopt")
    assert fast.result.solver == "fatrop" and fast.fallback is None
    _same_optimum(fast, ipopt)


def test_the_acrobot_re_solved_warm_by_fatrop_reaches_ipopt_s_optimum() -> None:
    """From the same start (an earlier optimum, the torque made dearer), both find the same optimum. (Cold,
    from the default guess, fatrop finds another local optimum of the swing-up than IPOPT.)"""
    first = engine.solve(_example("spacetime_acrobot.json"))
    edited = _example("spacetime_acrobot.json", objectives=[{"type": "torque_squared", "weight": 12.0},
                                                             {"type": "duration", "weight": 1.0}])
    fast = engine.solve(edited, solver="fatrop", warm_start=first.warm_start())
    ipopt = engine.solve(edited, solver="ipopt", warm_start=first.warm_start())
    assert fast.result.solver == "fatrop" and fast.fallback is None
    _same_optimum(fast, ipopt)
    assert fast.durations == pytest.approx(ipopt.durations, rel=1e-5)


def test_the_luxo_jump_is_refused_in_words() -> None:
    """Measured: fatrop does not converge on the jump even from IPOPT's optimum, and cold it can loop inside
    an iteration (bench/fast_spacetime_bench.py); problems with contact go to IPOPT, with the reason."""
    problem = problem_of(LuxoJump(target=Target(x=0.4), steps=12))
    with pytest.raises(ValueError, match="contact phases"):
        engine.solve(problem, solver="fatrop")
    data = json.loads((EXAMPLES / "spacetime_acrobot.json").read_text()) | {"solver": "fatrop"}
    data["model"], data["phases"] = "luxo", [{"name": "stand", "contacts": ["heel", "toe"], "steps": 10,
                                             "duration": 0.5}]
    data["constraints"] = []
    with pytest.raises(ValueError, match="contact phases"):
        SpacetimeSpec.model_validate(data)


def test_a_failed_fast_solve_falls_back_to_ipopt_and_says_so() -> None:
    problem = _example("spacetime_acrobot.json")
    solution = engine.solve(problem, solver="fatrop", max_iterations=1)
    assert solution.fallback is not None and solution.fallback.startswith("fatrop ended iteration_limit")
    assert solution.result.solver == "ipopt (fatrop fallback)"
    assert solution.result.status == "iteration_limit"  # IPOPT's own, with the same limit
    assert solution.solver_state()["fallback"] == solution.fallback


def test_an_infeasible_problem_is_still_infeasible_with_the_constraint_named() -> None:
    problem = _example("spacetime_particle.json", phases=[{"name": "move", "steps": 40, "duration": 1.5}],
                       constraints=[*json.loads((EXAMPLES / "spacetime_particle.json").read_text())["constraints"],
                                    {"type": "joint_limits", "limits": {"x": [0.0, 1.0]}}])
    solution = engine.solve(problem, transcription="finite_differences", solver="fatrop")
    assert solution.result.status == "infeasible"
    assert solution.fallback is not None
    assert any("B" in v.name or "bounds" in v.name for v in solution.violated)


def test_bspline_is_refused_in_words() -> None:
    data = json.loads((EXAMPLES / "spacetime_acrobot.json").read_text()) | {"solver": "fatrop",
                                                                              "transcription": "bspline"}
    with pytest.raises(ValueError, match="bspline transcription cannot be staged"):
        SpacetimeSpec.model_validate(data)
