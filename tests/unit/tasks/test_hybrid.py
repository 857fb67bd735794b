"""The hybrid task: all forces given = simulate, all motions given = inverse, and a mixed split recovers
the complementary halves of a simulated motion; bad specs named by field."""

from __future__ import annotations

import numpy as np
import pytest
from pydantic import ValidationError

from physanim.models import load_model

from .helpers import coordinate, force, solve, spec

SMOOTH = {"times": [0.0, 1.0, 2.0], "values": {"shoulder_motor": [2.0, -1.0, 0.5], "elbow_motor": [0.5, 1.5, 0.0]}}


def test_all_forces_given_is_simulate() -> None:
    sim = solve("simulate", model="double_pendulum", q0=[1.0, -0.5], v0=[0.0, 2.0], duration=2.0, dt=0.001,
                controls=SMOOTH)
    hyb = solve("hybrid", model="double_pendulum", q0=[1.0, -0.5], v0=[0.0, 2.0], dt=0.001, times=SMOOTH["times"],
                force={"shoulder": SMOOTH["values"]["shoulder_motor"], "elbow": SMOOTH["values"]["elbow_motor"]})
    assert hyb.times == sim.times
    for dof in ("shoulder", "elbow"):
        np.testing.assert_allclose(coordinate(hyb, dof), coordinate(sim, dof), atol=1e-10)
        np.testing.assert_allclose(force(hyb, dof), force(sim, f"{dof}_motor"), atol=1e-12)
    assert hyb.validity["equations_of_motion_residual"] < 1e-10
    assert hyb.solver.name == "rk4" and hyb.solver.iterations == 2000


@pytest.mark.parametrize("integrator", ["rk4", "euler"])
def test_all_forces_given_is_simulate_on_the_ground_too(integrator: str) -> None:
    luxo = load_model("luxo")
    q0 = {"base_y": 0.002, "knee": 0.4, "ankle": -0.3}
    controls = {"times": [0.0, 0.5], "values": {"knee_motor": [0.0, 3.0], "neck_motor": [1.0, -1.0]}}
    sim = solve("simulate", model="luxo", q0=q0, duration=0.5, dt=0.0005, integrator=integrator, controls=controls)
    gear = {a.name: a.gear for a in luxo.actuators}
    torques = {a.removesuffix("_motor"): (np.array(v) * gear[a]).tolist() for a, v in controls["values"].items()}
    hyb = solve("hybrid", model="luxo", q0=q0, dt=0.0005, integrator=integrator, times=controls["times"],
                force=torques)
    for name in luxo.coordinate_names():
        np.testing.assert_allclose(coordinate(hyb, name), coordinate(sim, name), atol=1e-9)
    for name in ("contact:heel:normal", "contact:toe:tangent_x"):
        np.testing.assert_allclose(force(hyb, name), force(sim, name), atol=1e-6)
    assert force(sim, "contact:heel:normal").max() > 1.0  # it stood on the ground


def test_all_motions_given_is_inverse() -> None:
    times = np.linspace(0.0, 2.0, 201)
    motion = {"shoulder": (0.5 * np.sin(2 * times)).tolist(), "elbow": (0.3 * np.cos(3 * times) - 0.2).tolist()}
    hyb = solve("hybrid", model="double_pendulum", times=times.tolist(), motion=motion, dt=0.01)
    inv = solve("inverse", model="double_pendulum", trajectory={"times": times.tolist(), "values": motion},
                differentiation="spline")
    assert hyb.times == pytest.approx(inv.times, abs=1e-12)
    for dof in motion:
        np.testing.assert_allclose(coordinate(hyb, dof), motion[dof], atol=1e-12)
        np.testing.assert_allclose(force(hyb, dof), force(inv, dof), atol=1e-9)


def _driven_at_the_shoulder() -> object:
    return solve("simulate", model="double_pendulum", q0=[1.0, -0.5], v0=[0.3, 0.0], duration=2.0, dt=0.001,
                 output_every=1, controls={"times": [0.0, 2.0], "values": {"shoulder_motor": [2.0, -1.0]}})


def test_a_mixed_split_recovers_both_halves_of_a_simulated_motion() -> None:
    # simulate with a shoulder torque and a free elbow; then give the shoulder's motion (sampled every
    # `every` ms) and the elbow's (zero) force: the elbow's motion and the shoulder's torque come back
    sim = _driven_at_the_shoulder()
    t = np.asarray(sim.times)
    errors = []
    for every in (20, 10):
        hyb = solve("hybrid", model="double_pendulum", times=t[::every].tolist(), dt=0.001, output_every=1,
                    motion={"shoulder": coordinate(sim, "shoulder")[::every].tolist()}, q0={"elbow": -0.5})
        assert np.max(np.abs(coordinate(hyb, "elbow") - coordinate(sim, "elbow"))) < 1e-5 * every / 10
        np.testing.assert_allclose(force(hyb, "elbow"), 0.0, atol=0.0)
        errors.append(np.max(np.abs(force(hyb, "shoulder") - force(sim, "shoulder_motor"))))
        assert hyb.validity["equations_of_motion_residual"] < 1e-10
        assert hyb.validity["resimulation_defect"] < 1e-4
    assert errors[1] < 0.03  # N m, with the spline's accelerations from samples 10 ms apart
    assert 3.0 < errors[0] / errors[1] < 5.0  # second order in the sample spacing


def _error(**fields: object) -> tuple[tuple, str]:
    with pytest.raises(ValidationError) as info:
        spec("hybrid", **fields)
    error = info.value.errors()[0]
    return error["loc"][1:], error["msg"]


def test_bad_specs_name_the_field() -> None:
    times = [0.0, 1.0]
    loc, msg = _error(model="humanoid", times=times, motion={"root_wx": [0.0, 1.0]})
    assert loc == ("motion",) and "root_wx" in msg and "knee_l" in msg
    loc, msg = _error(times=times, motion={"elbow": [0.0, 1.0]}, force={"elbow": [0.0, 0.0]})
    assert loc == ("force",) and "either" in msg
    assert _error(times=times, force={"wrist": [0.0, 0.0]})[0] == ("force",)
    assert _error(times=times, motion={"elbow": [0.0]})[0] == ("motion",)
    assert _error(times=times, motion={"elbow": [0.0, 1.0]}, q0={"elbow": 1.0})[0] == ("q0",)
    assert _error(times=[1.0, 0.5])[0] == ("times",)
    assert _error(times=[0.0, 500.0], dt=1e-4)[0] == ("dt",)
    assert "at most" in _error(times=[0.0, 1e5], dt=0.1)[1]
    assert _error(times=[0.0])[0] == ("times",)
