"""Tuning and reusable skills: a tuned gait beats the untuned one, reproducibly; move_forward(v) reaches v."""

import contextlib
import os
from pathlib import Path

import numpy as np
import pytest

from physanim.control.creatures import CREATURES, Fluid, OscillatorSpec, cached_gait_loop
from physanim.control.objectives import forward_speed
from physanim.control.pool import Evaluator, RolloutPool
from physanim.control.skills import builtin_skills, forward_terms, tune_gait
from physanim.motion import Motion
from physanim.tasks import locomotion, tune
from physanim.tasks.base import Solved

SMALL = {"kind": "tune", "duration": 3.0, "cma": {"generations": 6, "population": 8, "seed": 2},
         "controller": {"amplitude": 0.3, "frequency": 1.0, "phase": 0.0}}


@pytest.fixture(scope="module")
def tuning() -> Solved:
    return tune.solve(tune.TuneSpec.model_validate({**SMALL, "processes": 1}))


@pytest.fixture(scope="module")
def tuned(tuning: Solved) -> Motion:
    return tuning.motion


def test_a_tuned_oscillator_swims_further_than_the_untuned_one(tuned) -> None:
    untuned = tune.solve(tune.TuneSpec.model_validate({**SMALL, "cma": {**SMALL["cma"], "generations": 1,
                                                                     "sigma": 1e-9}, "processes": 1})).motion
    # the untuned gait (all joints in phase: a standing wave) hardly moves; the tuned one swims
    assert untuned.validity["distance_m"] < 0.05
    assert tuned.validity["distance_m"] > 0.25
    assert tuned.validity["distance_m"] > 5 * untuned.validity["distance_m"]
    assert tuned.solver.status == "succeeded" and tuned.solver.iterations == 6
    # the Motion's own rollout re-evaluates to the objective the search reported
    assert tuned.validity["objective"] == pytest.approx(tuned.solver.objective, rel=1e-9, abs=1e-12)


def test_tuning_is_reproducible_and_the_pool_changes_nothing(tuned) -> None:
    again = tune.solve(tune.TuneSpec.model_validate({**SMALL, "processes": 2})).motion
    assert again.solver_state["controller"] == tuned.solver_state["controller"]
    assert again.solver.objective == tuned.solver.objective


def test_the_tuned_controller_is_reusable(tuned) -> None:
    """The controller spec in solver_state, run again from scratch, does what the tuned motion did."""
    gait = cached_gait_loop("swimmer", 1e-3)
    spec = OscillatorSpec.model_validate(tuned.solver_state["controller"])
    Z, Y = gait.loop.rollout(gait.initial_state(), gait.inputs(3000, gait.parameters(spec, Fluid())))
    assert Z[-1, 0] == pytest.approx(tuned.coordinates["root_x"][-1], abs=1e-12)


def test_a_pool_matches_rollouts_in_this_process_and_stops_cleanly() -> None:
    gait = cached_gait_loop("swimmer", 1e-3)
    loop = gait.loop
    p0 = gait.parameters(OscillatorSpec(), Fluid())
    index = list(range(loop.p_slices["gait.amplitude"].start, loop.p_slices["gait.amplitude"].stop))
    problem = loop.problem(gait.initial_state(), gait.inputs(500, p0), index, forward_terms(0.1), gait.layout())
    xs = [np.full(4, a) for a in (0.1, 0.3, 0.5)]
    local = Evaluator(problem).map(xs)
    pool = RolloutPool(problem, 2)
    workers = list(pool.workers)
    assert pool.map(xs) == local
    pool.close()
    assert all(w.returncode == 0 for w in workers)


def test_a_spec_asking_for_more_processes_than_cores_gets_the_cores(monkeypatch) -> None:  # noqa: ANN001
    """One tune spec with `processes: 64` started 64 rollout processes (6.8 GB) on a 2-core machine."""
    from physanim.control import pool as pools

    started: list[int] = []
    monkeypatch.setattr(pools, "RolloutPool", lambda problem, n: started.append(n) or contextlib.nullcontext(
        type("P", (), {"map": None})()))
    with pools.candidate_map(object(), 64):
        pass
    assert started == [pools.available_cores()] or (pools.available_cores() == 1 and started == [])


def measured_speed(gait_spec: OscillatorSpec, duration: float = 8.0) -> float:
    gait = cached_gait_loop("swimmer", 1e-3)
    n = int(duration / gait.loop.dt)
    Z, Y = gait.loop.rollout(gait.initial_state(), gait.inputs(n, gait.parameters(gait_spec, Fluid())))
    layout = gait.layout()
    first = int(2.0 / gait.loop.dt)
    return forward_speed(Y[first:, slice(*layout.y["com"])], Y[first:, slice(*layout.y["heading"])][:, 0],
                         gait.loop.dt)


@pytest.mark.parametrize("velocity", [0.05, 0.125, 0.175])  # a grid point, and two between grid points
def test_move_forward_reaches_its_velocity(velocity: float) -> None:
    table = builtin_skills("swimmer")
    assert measured_speed(table.forward(velocity)) == pytest.approx(velocity, rel=0.1)


def test_move_forward_is_learned_from_scratch_by_tuning() -> None:
    """The learner behind the shipped table: one grid point, a small budget, from a generic travelling wave."""
    gait = cached_gait_loop("swimmer", 1e-3)
    start = OscillatorSpec(amplitude=0.4, phase=[0.0, -0.8, -1.6, -2.4])
    result, learned, _ = tune_gait(gait, start=start, fluid=Fluid(), tuned=["gait.amplitude", "gait.frequency",
                                                                            "gait.phase"],
                                   terms=forward_terms(0.1), duration=5.0, generations=10, population=10, sigma=0.25,
                                   seed=1, processes=1)
    assert measured_speed(learned) == pytest.approx(0.1, rel=0.1)
    assert result.objective < result.initial_objective


def test_a_script_runs_its_commands_and_a_turn_turns_by_its_angle() -> None:
    spec = locomotion.LocomotionSpec.model_validate({"kind": "locomotion", "duration": 30, "script": [
        {"command": "move_forward", "velocity": 0.1, "duration": 6},
        {"command": "turn", "velocity": 0.1, "angle": 1.5}, {"command": "rest", "duration": 1}]})
    motion = locomotion.solve(spec).motion
    heading = np.array(motion.forces["heading"])
    command = np.array(motion.forces["command"])
    turning = np.flatnonzero(command == 2.0)
    assert turning.size and np.all(command[:turning[0]] == 1.0) and command[-1] == 0.0
    turned = heading[turning[-1] + 1] - heading[turning[0]]
    assert turned == pytest.approx(1.5, abs=0.1)  # ends within one decision interval of the angle
    assert motion.validity["move_forward_speed_error_max"] < 0.1


def test_seek_turns_towards_a_target_on_its_left_and_arrives() -> None:
    spec = locomotion.LocomotionSpec.model_validate({"kind": "locomotion", "duration": 40,
                                                     "seek": {"target": [0.3, 1.8]}})
    motion = locomotion.solve(spec).motion
    command = np.array(motion.forces["command"])
    assert command[0] == 2.0  # the target is to the left of the heading: the first thing it does is turn left
    assert motion.validity["arrived"] == 1.0
    assert motion.validity["final_distance_to_target_m"] < 0.3
    assert motion.handles[0].bind == {"x": "seek.target.0", "y": "seek.target.1"}


def test_the_creature_table_covers_what_it_claims() -> None:
    table = builtin_skills("swimmer")
    assert table.creature == "swimmer" and CREATURES["swimmer"].model == "swimmer"
    assert table.velocity_range("move_forward") == (0.05, 0.2)
    with pytest.raises(ValueError, match="outside the learned range"):
        table.forward(0.3)


def worker_children() -> list[int]:
    """Rollout workers whose parent is this process (Linux /proc)."""
    found = []
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            ppid = int((entry / "stat").read_text().rsplit(")", 1)[1].split()[1])
            if ppid == os.getpid() and b"physanim.control.worker" in (entry / "cmdline").read_bytes():
                found.append(int(entry.name))
        except (OSError, IndexError, ValueError):
            continue
    return found


def test_a_stopped_tune_ends_cancelled_and_leaves_no_worker_behind() -> None:
    asked = []

    def should_stop() -> bool:
        asked.append(worker_children())
        return len(asked) > 2  # after two generations

    motion = tune.solve(tune.TuneSpec.model_validate({**SMALL, "processes": 2}), should_stop=should_stop).motion
    assert motion.solver.status == "cancelled" and motion.solver.iterations == 2
    assert len(asked[0]) == 2  # the pool was there while it ran
    assert worker_children() == []
    assert motion.solver_state["controller"]["type"] == "oscillator"  # the best so far is still a result


def test_the_symbolic_objective_is_the_numeric_one() -> None:
    """Shooting differentiates a CasADi form of the objective: it must equal the numpy form, term by term."""
    import casadi as ca

    from physanim.control.objectives import ObjectiveTerm, evaluate_terms, symbolic_objective

    gait = cached_gait_loop("swimmer", 1e-3)
    W = gait.inputs(1500, gait.parameters(OscillatorSpec(amplitude=0.4, phase=[0, -0.8, -1.6, -2.4]), Fluid()))
    Z, Y = gait.loop.rollout(gait.initial_state(), W)
    layout = gait.layout()
    terms = [ObjectiveTerm(type="distance", after=0.3), ObjectiveTerm(type="speed", value=0.1, after=0.5),
             ObjectiveTerm(type="turn_rate", value=0.2, after=0.2), ObjectiveTerm(type="effort", after=0.1),
             ObjectiveTerm(type="reach", target=(1.0, 0.5, 0.0)),
             ObjectiveTerm(type="upright", coordinate="root_theta", value=0.1, after=0.4)]
    for term in terms:
        numeric = evaluate_terms([term], layout, Y, Z)
        symbolic = float(symbolic_objective([term], layout, ca.DM(Y.T), ca.DM(Z.T)))
        assert symbolic == pytest.approx(numeric, rel=1e-12, abs=1e-15), term.type


def test_shooting_refines_a_gait_with_gradients_through_the_rollout() -> None:
    spec = tune.TuneSpec.model_validate({
        "kind": "tune", "method": "shooting", "iterations": 4, "duration": 2.5,
        "controller": {"amplitude": 0.4, "phase": [0.0, -0.8, -1.6, -2.4]},
        "objective": [{"type": "speed", "value": 0.1, "weight": 100.0, "after": 1.0}]})
    motion = tune.solve(spec).motion
    assert motion.solver.name == "ipopt-shooting" and motion.solver.status == "succeeded"
    assert motion.validity["objective"] < 0.1 * motion.validity["initial_objective"]
    assert motion.validity["objective"] == pytest.approx(motion.solver.objective, rel=1e-9)


def test_a_warm_started_tune_starts_where_the_last_one_ended(tuning, tuned) -> None:
    assert tuning.warm_start.controller.model_dump() == tuned.solver_state["controller"]
    again = tune.solve(tune.TuneSpec.model_validate({**SMALL, "processes": 1, "warm_start": "job-id"}),
                       warm_start=tuning.warm_start).motion
    assert again.validity["initial_objective"] == pytest.approx(tuned.solver.objective, rel=1e-12)
    assert again.solver.objective <= tuned.solver.objective
    other = tune.solve(tune.TuneSpec.model_validate({**SMALL, "processes": 1, "tune": [{"name": "amplitude"}],
                                                 "cma": {**SMALL["cma"], "generations": 1}}),
                       warm_start=tuning.warm_start).motion  # another structure: the state does not apply
    assert other.validity["initial_objective"] == pytest.approx(
        tune.solve(tune.TuneSpec.model_validate({**SMALL, "processes": 1, "cma": {**SMALL["cma"], "generations": 1}})
                   ).motion.validity["initial_objective"], rel=1e-12)
