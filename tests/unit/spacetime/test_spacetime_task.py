"""The general `spacetime` task: its spec names bad fields, its examples solve, and the NLP's
derivatives built from compiled templates equal CasADi's own."""

import json
from pathlib import Path

import casadi as ca
import numpy as np
import pytest
from pydantic import ValidationError

from physanim import tasks
from physanim.spacetime.structured import structured_derivatives
from physanim.spacetime.transcription import transcribe
from physanim.tasks.jump import JumpSpec, problem_of
from physanim.tasks.particle import ParticleSpec
from physanim.tasks.particle import solve as particle_task

EXAMPLES = Path(__file__).resolve().parents[3] / "examples"
SWING = {"kind": "spacetime", "model": "pendulum", "phases": [{"name": "swing", "steps": 20, "duration": 1.5}],
         "constraints": [{"type": "pose", "at": "start", "q": {"hinge": 0.0}, "v": {"hinge": 0.0}},
                         {"type": "pose", "at": "end", "q": {"hinge": 2.0}, "v": {"hinge": 0.0}}]}


def messages(data: dict) -> str:
    with pytest.raises(ValidationError) as err:
        tasks.parse_spec(data)
    return str(err.value)


def test_bad_specs_name_what_is_wrong() -> None:
    bad_coordinate = {**SWING, "constraints": [{"type": "pose", "at": "start", "q": {"elbow": 1.0}}]}
    assert "constraints[0] (pose): no coordinate named ['elbow']" in messages(bad_coordinate)
    bad_event = {**SWING, "constraints": [{"type": "pose", "at": "takeoff.start", "q": {"hinge": 1.0}}]}
    assert "is not an event" in messages(bad_event)
    assert "no built-in model named 'lamp'" in messages({**SWING, "model": "lamp"})
    assert "give a duration, or min_duration and max_duration" in messages(
        {**SWING, "phases": [{"name": "swing", "steps": 20}]})
    assert "seed-sqp handles equality constraints only" in messages(
        {**SWING, "solver": "seed-sqp", "constraints": [*SWING["constraints"], {"type": "torque_limits"}]})
    too_many = {**SWING, "phases": [{"name": "s", "steps": 10**6, "duration": 1.0}]}
    assert "less than or equal to 2000" in messages(too_many)


@pytest.mark.parametrize("name", ["spacetime_particle.json", "spacetime_acrobot.json", "jump_default.json",
                                  "jump_obstacle.json", "jump_two_hops.json"])
def test_examples_validate(name: str) -> None:
    spec = tasks.parse_spec(json.loads((EXAMPLES / name).read_text()))
    assert spec.kind in ("spacetime", "jump")


def test_the_particle_example_is_the_particle_task() -> None:
    data = json.loads((EXAMPLES / "spacetime_particle.json").read_text())
    motion = tasks.solve(tasks.parse_spec(data))
    expected = particle_task(ParticleSpec(kind="particle", mass=1.0, start=0.0, end=2.0, duration=1.5, steps=200,
                                          solver="seed-sqp"))
    assert motion.solver.status == "succeeded" and motion.solver.name == "seed-sqp"
    np.testing.assert_allclose(motion.coordinates["x"], expected.coordinates["x"], atol=1e-9)
    np.testing.assert_allclose(motion.forces["f"], expected.forces["f"], atol=1e-7)


def test_a_point_constraint_gets_a_handle_and_is_met() -> None:
    data = {**SWING, "constraints": [SWING["constraints"][0],
                                     {"type": "point", "name": "bob", "body": "bob", "at": "end",
                                      "position": {"x": 0.6}, "velocity": {"x": 0.0, "y": 0.0}}]}
    motion = tasks.solve(tasks.parse_spec(data))
    assert motion.solver.status == "succeeded"
    assert motion.bodies["bob"].position[-1][0] == pytest.approx(0.6, abs=1e-8)
    (handle,) = motion.handles
    assert handle.bind == {"x": "constraints.1.position.x"} and handle.position[0] == 0.6


def test_a_given_guess_is_where_the_solver_starts() -> None:
    guess = {"times": [0.0, 0.75, 1.5], "q": {"hinge": [0.0, -1.0, 2.0]}}

    def middle(data: dict) -> float:
        motion = tasks.solve(tasks.parse_spec(data))
        return motion.coordinates["hinge"][len(motion.times) // 2]

    after_one = {**SWING, "max_iterations": 1}
    assert abs(middle({**after_one, "guess": guess}) - middle(after_one)) > 0.3  # started elsewhere
    assert middle({**SWING, "guess": guess}) == pytest.approx(middle(SWING), abs=1e-6)  # same optimum
    with pytest.raises(ValidationError, match="has 2 values for 3 times"):
        tasks.parse_spec({**SWING, "guess": {"times": [0.0, 0.75, 1.5], "q": {"hinge": [0.0, 1.0]}}})


@pytest.mark.parametrize("method", ["hermite_simpson", "finite_differences"])
def test_compiled_derivatives_equal_casadis(method: str) -> None:
    problem = problem_of(JumpSpec(kind="jump", steps=12, obstacle={"height": 0.05}))
    tr = transcribe(problem, method)
    nlp = tr.nlp
    d = structured_derivatives(nlp, tr.groups)
    rng = np.random.default_rng(1)
    x, p, lam = rng.normal(size=nlp.n_variables), np.array(problem.parameters()), rng.normal(size=nlp.g.numel())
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
    problem = problem_of(JumpSpec(kind="jump", steps=40))  # phases of 11, 18 and 11 steps: 0.4, 0.25, 0.4 s
    assert [p.steps for p in problem.phases] == [11, 18, 11]

    def at(event: str | float) -> tuple[int, int]:
        ref = problem.resolve(event)
        return ref.phase, ref.knot

    assert (at("start"), at("end"), at("flight.start"), at("flight.end")) == ((0, 0), (2, 11), (1, 0), (1, 18))
    assert at(0.4) == (1, 0)  # a phase boundary belongs to the phase that starts there
    assert at(0.4 + 0.25 * 5 / 18 + 0.001) == (1, 5)
    assert at(99.0) == (2, 11)
