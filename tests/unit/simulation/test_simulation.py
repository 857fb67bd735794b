"""Simulation: energy conservation, rest on the ground, compiled == interpreted, controls and limits."""

from __future__ import annotations

from pathlib import Path

import casadi as ca
import numpy as np
import pytest
from dynamics.helpers import assert_close, random_state

from physanim import cache
from physanim import dynamics as D
from physanim.dynamics import Figure
from physanim.dynamics import compile as compiling
from physanim.models import Model, load_model
from physanim.simulation import (
    Layout,
    Rollout,
    Step,
    Trajectory,
    drive,
    open_loop_inputs,
    open_loop_rollout,
    open_loop_step,
    plant_of,
    simulate,
)


def _energy(model: Model, run: Trajectory) -> np.ndarray:
    return D.kinetic_energy(model, run.q, run.v) + D.potential_energy(model, run.q)


def test_passive_double_pendulum_keeps_its_energy_with_rk4() -> None:
    dp = load_model("double_pendulum")
    run = simulate(dp, q0=[1.2, -0.6], v0=[0.0, 1.0], duration=10.0, dt=0.001, integrator="rk4")
    energy = _energy(dp, run)
    assert np.max(np.abs(energy - energy[0])) / abs(energy[0]) < 1e-6
    assert np.ptp(run.q[:, 1]) > 1.0  # it really moved


def test_semi_implicit_euler_keeps_energy_bounded() -> None:
    p = load_model("pendulum")
    run = simulate(p, q0=[1.0], duration=20.0, dt=0.001, integrator="euler")
    energy = _energy(p, run)
    assert np.max(np.abs(energy - energy[0])) / abs(energy[0]) < 1e-2  # symplectic: oscillates, no drift


def _block(base: str) -> Model:
    """A 2 kg box (0.4 x 0.2 x 0.3 m) with contact points at its bottom corners, on a planar or free base."""
    corners = [(-0.2, -0.1, -0.15), (0.2, -0.1, -0.15), (-0.2, -0.1, 0.15), (0.2, -0.1, 0.15)]
    if base == "planar":
        corners = [(-0.2, -0.1, 0.0), (0.2, -0.1, 0.0)]
    return Model.model_validate({
        "name": f"block_{base}", "planar": base == "planar",
        "bodies": [{"name": "block", "joint": {"type": base}, "mass": 2.0, "inertia": [0.0217, 0.0417, 0.0333],
                    "contacts": [{"name": f"c{k}", "position": list(c)} for k, c in enumerate(corners)]}],
    })


@pytest.mark.parametrize("base", ["planar", "free"])
@pytest.mark.parametrize("integrator", ["euler", "rk4"])
def test_a_body_resting_on_the_ground_stays_at_rest(base: str, integrator: str) -> None:
    block = _block(base)
    n = len(block.bodies[0].contacts)
    sink = 2.0 * 9.81 / (n * block.ground.stiffness)  # static spring compression
    q0 = D.neutral_configuration(block)
    q0[1] = 0.1 - sink
    run = simulate(block, q0=q0, duration=2.0, dt=0.001, integrator=integrator)
    assert np.abs(run.v).max() < 1e-9
    assert np.abs(run.q - q0).max() < 1e-9
    assert_close(run.contact_forces[-1].sum(axis=0), [0.0, 2.0 * 9.81, 0.0], 1e-9)


def test_a_dropped_body_comes_to_rest_on_the_ground() -> None:
    block = _block("free")
    q0 = D.neutral_configuration(block)
    q0[1] = 0.15  # 5 cm above the ground
    run = simulate(block, q0=q0, v0=[0.3, 0, 0, 0, 0, 0], duration=2.0, dt=0.001)
    assert np.abs(run.v[-200:]).max() < 1e-3
    assert abs(run.q[-1, 1] - (0.1 - 2.0 * 9.81 / (4 * block.ground.stiffness))) < 1e-4
    assert 0.0 < run.q[-1, 0] < 0.3 * 2.0  # friction stopped the slide


def test_compiled_step_equals_interpreted_step() -> None:
    if compiling.compiler() is None:
        pytest.skip("no C compiler")
    rng = np.random.default_rng(3)
    for name in ("double_pendulum", "luxo"):
        m = load_model(name)
        for integrator in ("euler", "rk4"):
            interpreted = open_loop_step(plant_of(m), integrator=integrator).function
            compiled = D.compile_function(interpreted)
            assert compiled.class_name() != interpreted.class_name()  # really the C library
            for _ in range(3):
                q, v = random_state(m, rng)
                q[:2] = rng.uniform(-0.05, 0.3, size=2)  # sometimes below ground, to exercise contact
                x, u = np.concatenate([q, v]), np.r_[0.002, rng.normal(size=m.nu)]
                for a, b in zip(compiled(x, u), interpreted(x, u), strict=True):
                    assert_close(np.array(a), np.array(b), 1e-12)


def test_compiled_rollout_equals_interpreted_rollout() -> None:
    m = load_model("hopper")
    q0 = D.neutral_configuration(m)
    q0[1] = 0.7
    runs = [simulate(m, q0=q0, duration=0.5, dt=0.001, controls=[5.0, 50.0], compiled=c) for c in (True, False)]
    assert_close(runs[0].q, runs[1].q, 1e-10)
    assert_close(runs[0].contact_forces, runs[1].contact_forces, 1e-8)
    assert runs[0].contact_forces[:, 0, 1].max() > 0  # it landed


def test_compiled_functions_are_cached_on_disk(tmp_path, monkeypatch: pytest.MonkeyPatch) -> None:
    if compiling.compiler() is None:
        pytest.skip("no C compiler")
    step = open_loop_step(plant_of(load_model("pendulum"))).function
    compiling.compile_function(step, directory=tmp_path)
    libraries = list(tmp_path.glob("open_loop_step_*.so"))
    assert len(libraries) == 1
    cache.store("dynamics.compiled").clear()
    compiling.compile_function(step, directory=tmp_path)
    assert list(tmp_path.glob("open_loop_step_*.so")) == libraries  # same expression, same file
    monkeypatch.setenv(compiling.NO_COMPILE_ENV, "1")
    assert compiling.compile_function(step) is step  # the interpreter fallback
    run = simulate(load_model("pendulum"), q0=[0.5], duration=0.3, dt=0.01)
    assert_close(run.q, simulate(load_model("pendulum"), q0=[0.5], duration=0.3, dt=0.01, compiled=False).q, 0.0)


def test_controls_are_clipped_to_the_actuator_limits() -> None:
    p = load_model("pendulum")  # hinge_motor limits are +-50 N m
    within = simulate(p, duration=0.2, dt=0.001, controls=[50.0])
    beyond = simulate(p, duration=0.2, dt=0.001, controls=np.full((200, 1), 500.0))
    assert_close(beyond.q, within.q, 1e-12)
    assert within.q[-1, 0] > 0.5


def test_trajectory_shapes() -> None:
    m = load_model("biped")
    q0 = D.neutral_configuration(m)
    q0[1] = 0.97  # feet 1 cm into the ground
    run = simulate(m, q0=q0, duration=0.05, dt=0.001)
    assert run.contact_forces[0, :, 1].min() > 100.0
    assert run.times.shape == (51,) and run.q.shape == (51, m.nq) and run.v.shape == (51, m.nv)
    assert run.controls.shape == (50, m.nu) and run.contact_forces.shape == (51, 4, 3)
    assert run.contact_names == ("heel_l", "toe_l", "heel_r", "toe_r")
    ground_force = Figure.of(m).ground_force_function(m.ground)
    for k in (0, 17, 50):
        assert_close(run.contact_forces[k], np.array(ground_force(run.q[k], run.v[k])).T, 1e-12)
    with pytest.raises(ValueError, match="controls"):
        simulate(m, duration=0.05, dt=0.001, controls=np.zeros((3, m.nu)))


def test_hopper_stands_on_its_spring_at_the_static_compression() -> None:
    hopper = load_model("hopper")
    k_leg, k_ground = hopper.bodies[2].joint.stiffness, hopper.ground.stiffness
    carried = sum(b.mass for b in hopper.bodies[:2]) * 9.81  # the spring carries all but the lower leg
    compression, sink = carried / k_leg, sum(b.mass for b in hopper.bodies) * 9.81 / k_ground
    q0 = D.neutral_configuration(hopper)
    q0[4] = -compression
    q0[1] = 0.6 - compression - sink  # hip above the foot by the two 0.3 m leg parts, less the compression
    run = simulate(hopper, q0=q0, duration=1.0, dt=0.001)
    assert np.abs(run.q - q0).max() < 1e-9
    assert_close(run.contact_forces[-1, 0], [0.0, sum(b.mass for b in hopper.bodies) * 9.81, 0.0], 1e-9)


def test_a_step_composes_symbolically() -> None:
    m = load_model("double_pendulum")
    step = open_loop_step(plant_of(m)).function
    x, u = ca.MX.sym("x", m.nq + m.nv), ca.DM([0.01, 0.0, 0.0])  # dt, then the two motors' controls
    two = ca.Function("two", [x], [step(step(x, u)[0], u)[0]])
    x0 = np.array([0.5, 0.1, 0.0, 0.0])
    once = np.array(step(x0, u)[0])
    assert_close(np.array(two(x0)), np.array(step(once, u)[0]), 1e-14)


def test_a_diverging_rollout_is_a_failed_run_that_keeps_the_finite_states() -> None:
    x, u = ca.MX.sym("x", 1), ca.MX.sym("u", 1)
    explode = Step(ca.Function("step", [x, u], [x * 1e30, ca.MX(0, 1)]), Layout.of([("x", 1)]), Layout.of([("u", 1)]),
                   Layout.of([]))
    run = drive(Rollout(explode, compiled=False), np.array([1.0]), np.zeros((40, 1)), dt=0.1)
    assert run.status == "failed" and "non-finite" in run.message
    assert np.isfinite(run.x).all() and len(run.x) == 11  # 1e300 is the last finite state
    assert run.steps == 10 and "t = 1.1 s" in run.message


def test_held_inputs_are_the_same_as_repeated_rows() -> None:
    m = load_model("acrobot")
    rollout = Rollout(open_loop_step(plant_of(m)))
    x0 = np.array([0.3, -0.2, 0.0, 0.0])
    held, _ = rollout(x0, np.array([0.002, 0.5]), 300)
    rows, _ = rollout(x0, open_loop_inputs(0.002, np.full((300, 1), 0.5)))
    assert_close(held, rows, 0.0)


def test_one_compiled_rollout_serves_every_step_length() -> None:
    m = load_model("pendulum")
    coarse = simulate(m, q0=[0.4], duration=1.0, dt=0.01)
    fine = simulate(m, q0=[0.4], duration=1.0, dt=0.001)
    assert len(cache.store("simulation.rollouts")) >= 1
    assert open_loop_rollout(plant_of(m)) is open_loop_rollout(plant_of(m))
    assert abs(coarse.q[-1, 0] - fine.q[-1, 0]) < 1e-6  # RK4: both near the exact swing


def test_a_compilation_past_its_time_limit_is_killed_and_the_interpreter_serves(tmp_path,
                                                                               monkeypatch: pytest.MonkeyPatch) -> None:
    """A stand-in compiler that starts a child (as gcc starts cc1) and never finishes: past
    PHYSANIM_COMPILE_TIMEOUT_S both are killed, the Function runs interpreted, and a marker keeps later
    processes from waiting for the same source again."""
    record = tmp_path / "runs"
    cc = tmp_path / "stuck-cc"
    cc.write_text(f'#!/bin/sh\nsleep 300 &\necho "$$ $!" >> {record}\nwait\n')
    cc.chmod(0o755)
    monkeypatch.setenv("CC", str(cc))
    monkeypatch.setenv(compiling.TIMEOUT_ENV, "1")
    cache.store("dynamics.compiled").clear()
    step = open_loop_step(plant_of(load_model("pendulum"))).function
    assert compiling.compile_function(step, directory=tmp_path) is step  # the interpreter serves
    (driver, child), = (map(int, line.split()) for line in record.read_text().splitlines())
    for pid in (driver, child):  # neither compiles on (a zombie, not yet reaped by init, counts as gone)
        stat = Path(f"/proc/{pid}/stat")
        assert not stat.exists() or stat.read_text().split(")")[1].split()[0] == "Z", pid
    assert [p.name.endswith(".too-slow") for p in tmp_path.glob("open_loop_step_*")] == [True]
    cache.store("dynamics.compiled").clear()  # a later process: it does not try again
    assert compiling.compile_function(step, directory=tmp_path) is step
    assert len(record.read_text().splitlines()) == 1
    cache.store("dynamics.compiled").clear()
