"""The NLP's derivatives built from compiled templates equal CasADi's own; events resolve to knots;
parameters are named blocks, packed by name."""

import hashlib

import casadi as ca
import numpy as np
import pytest

from physanim.spacetime.luxo import LuxoJump, problem_of
from physanim.spacetime.structured import structured_derivatives, templates
from physanim.spacetime.transcription import transcribe


@pytest.mark.parametrize("method", ["hermite_simpson", "finite_differences"])
def test_compiled_derivatives_equal_casadis(method: str) -> None:
    problem = problem_of(LuxoJump(steps=12, obstacle={"height": 0.05}))
    tr = transcribe(problem, method)
    nlp = tr.nlp
    d = structured_derivatives(nlp, tr.groups)
    rng = np.random.default_rng(1)
    x, lam = rng.normal(size=nlp.n_variables), rng.normal(size=nlp.g.numel())
    p = tr.parameter_vector(problem)
    lam_g = ca.SX.sym("lam_g", nlp.g.numel())
    lagrangian = nlp.f + ca.dot(lam_g, nlp.g)
    ref = ca.Function("ref", [nlp.x, nlp.p, lam_g], [nlp.g, ca.jacobian(nlp.g, nlp.x),
                                                      ca.triu(ca.hessian(lagrangian, nlp.x)[0])])
    g, J, H = ref(x, p, lam)
    g_s, J_s = d["jac_g"](x, p)
    H_s = d["hess_lag"](x, p, 1.0, lam)
    scale = 1.0 + float(ca.mmax(ca.fabs(H)))
    assert float(ca.mmax(ca.fabs(g_s - g))) < 1e-9
    assert float(ca.mmax(ca.fabs(J_s - J))) < 1e-9 * (1.0 + float(ca.mmax(ca.fabs(J))))
    assert float(ca.mmax(ca.fabs(H_s - H))) < 1e-9 * scale


def test_events_resolve_to_knots() -> None:
    problem = problem_of(LuxoJump(steps=40))  # phases of 11, 18 and 11 steps: 0.4, 0.25, 0.4 s
    assert [p.steps for p in problem.phases] == [11, 18, 11]

    def at(event: str | float) -> tuple[int, int]:
        ref = problem.resolve(event)
        return ref.phase, ref.knot

    assert (at("start"), at("end"), at("flight.start"), at("flight.end")) == ((0, 0), (2, 11), (1, 0), (1, 18))
    assert at(0.4) == (1, 0)  # a phase boundary belongs to the phase that starts there
    assert at(0.4 + 0.25 * 5 / 18 + 0.001) == (1, 5)
    assert at(99.0) == (2, 11)


def test_parameters_are_packed_by_name_whatever_their_order() -> None:
    problem = problem_of(LuxoJump(steps=12, target={"x": 0.35}))
    tr = transcribe(problem, "hermite_simpson")
    values = problem.parameter_values() | {"step_fractions": [1 / ph.steps for ph in problem.phases]}
    p = tr.parameters.pack(dict(reversed(list(values.items()))))
    assert np.array_equal(p, tr.parameters.pack(values))
    target = next(k for k, c in enumerate(problem.constraints) if c.name == "target")
    assert p[tr.parameters.slices[f"constraints.{target}"]].tolist() == [0.35]
    assert np.array_equal(p, tr.parameter_vector(problem))
    with pytest.raises(ValueError, match="do not match"):
        tr.parameters.pack({k: v for k, v in values.items() if k != "friction"})


@pytest.mark.parametrize("method", ["hermite_simpson", "finite_differences"])
def test_every_step_count_shares_one_set_of_templates(method: str) -> None:
    """A phase's step is its duration times the parameter 1 / steps, not a constant folded into the rows, so a
    new step count (or a phase of another step) compiles nothing new; once each step was a template of its own."""
    def template_keys(steps: int) -> set[str]:
        tr = transcribe(problem_of(LuxoJump(steps=steps)), method)
        return {hashlib.sha256(t.value.serialize().encode()).hexdigest() for t in templates(tr.nlp, tr.groups)}

    coarse, fine = template_keys(24), template_keys(56)
    assert coarse == fine
    assert len(coarse) < 30  # a template per kind of node, not per node
