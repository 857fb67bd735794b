"""A body's mass as a value of the problem: inverse dynamics is linear in the inertias, so the figure with a body
scaled by s is the given one plus (s - 1) times that body's share; a re-solve with another factor keeps the
structure (a warm start, no new solver) and reaches the optimum of the problem posed on the scaled model."""

import numpy as np
import pytest
from pydantic import ValidationError

from physanim.dynamics.figure import Figure
from physanim.models.library import load_model
from physanim.models.schema import Model
from physanim.spacetime import solve as engine
from physanim.spacetime.luxo import LuxoJump, initial_guess, problem_of
from physanim.spacetime.problem import Problem


def scaled(name: str, body: str, s: float) -> Model:
    data = load_model(name).model_dump()
    b = next(b for b in data["bodies"] if b["name"] == body)
    b["mass"], b["inertia"] = b["mass"] * s, [i * s for i in b["inertia"]]
    return Model.model_validate(data)


@pytest.mark.parametrize(("name", "body", "s"), [("luxo", "base", 2.5), ("humanoid", "torso", 0.6),
                                                 ("humanoid", "foot_r", 3.0)])
def test_a_scaled_body_adds_its_share_of_inverse_dynamics(name: str, body: str, s: float) -> None:
    figure, other = Figure.of(load_model(name)), Figure.of(scaled(name, body, s))
    rng = np.random.default_rng(3)
    for _ in range(3):
        q, v, a = rng.normal(size=figure.nq), rng.normal(size=figure.nv), rng.normal(size=figure.nv)
        wrench = rng.normal(size=(6, len(figure.bodies)))
        expected = np.asarray(other.inverse_dynamics_function()(q, v, a, wrench)).ravel()
        share = np.asarray(figure.body_inverse_dynamics_function(body)(q, v, a)).ravel()
        got = np.asarray(figure.inverse_dynamics_function()(q, v, a, wrench)).ravel() + (s - 1) * share
        assert np.max(np.abs(got - expected)) < 1e-10 * (1 + np.max(np.abs(expected)))
        assert np.max(np.abs(share)) > 1e-3  # the body's share is not nothing


def test_a_jump_with_a_heavier_base_is_the_jump_of_the_heavier_lamp_and_re_solves_warm() -> None:
    spec = LuxoJump(steps=24, base_mass_scale=1.0)
    light = problem_of(spec)
    heavy = problem_of(spec.model_copy(update={"base_mass_scale": 2.0}))
    assert heavy.structure_key("hermite_simpson") == light.structure_key("hermite_simpson")
    posed = Problem.model_validate({**heavy.model_dump(), "model": heavy.scaled_model(), "mass_scales": {}})
    assert posed.structure_key("hermite_simpson") != heavy.structure_key("hermite_simpson")
    first = engine.solve(light, guess=initial_guess(spec, light))
    warm = engine.solve(heavy, guess=initial_guess(spec, heavy), warm_start=first.warm_start())
    reference = engine.solve(posed, guess=initial_guess(spec, posed))
    assert warm.warm_started and warm.result.status == reference.result.status == "succeeded"
    assert abs(warm.result.objective - reference.result.objective) < 1e-6 * reference.result.objective
    assert warm.result.objective > 1.5 * first.result.objective  # a heavier base costs more to throw
    assert np.max(np.abs(warm.q - reference.q)) < 1e-4


def test_mass_scales_name_known_bodies_and_refuse_a_centre_of_mass_constraint() -> None:
    base = problem_of(LuxoJump(steps=12)).model_dump()
    with pytest.raises(ValidationError, match="mass_scales: no body named \\['lid'\\]"):
        Problem.model_validate({**base, "mass_scales": {"lid": 2.0}})
    with pytest.raises(ValidationError, match="greater than 0"):
        Problem.model_validate({**base, "mass_scales": {"base": 0.0}})
    com = {"type": "com", "name": "up", "at": "end", "position": {"y": 0.2}}
    with pytest.raises(ValidationError, match="centre-of-mass constraint with mass_scales"):
        Problem.model_validate({**base, "constraints": [*base["constraints"], com]})
