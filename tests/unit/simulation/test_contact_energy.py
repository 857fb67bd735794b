"""Energy gained beyond the work put in, on the spring-damper ground (simulation/validity.py): about 0 for the
house's drops and runs at a 1 ms step, without bound for a simulation that blew up, and judged so."""

import pytest

from physanim import tasks
from physanim.motion.checks import judge_one

SETTLED = 0.05  # the declared limit (motion/checks.py)


@pytest.mark.parametrize("spec", [
    {"kind": "simulate", "model": "hopper", "q0": {"base_y": 0.9}, "duration": 2.0},
    {"kind": "simulate", "model": "biped", "q0": {"base_y": 1.3}, "duration": 2.0},
    {"kind": "simulate", "model": "humanoid", "q0": {"root_y": 1.2}, "duration": 1.0},
], ids=["hopper", "biped", "humanoid"])
def test_a_drop_at_a_millisecond_gains_nothing_beyond_the_work(spec: dict) -> None:
    motion = tasks.solve(tasks.parse_spec(spec)).motion
    assert motion.solver.status == "succeeded"
    assert motion.validity["max_penetration_m"] > 0.01  # it did land: the ground was at work
    gain = motion.validity["energy_gain_beyond_work_relative"]
    assert 0.0 <= gain < SETTLED / 5, gain
    check = next(c for c in motion.checks if c.figure == "energy_gain_beyond_work_relative")
    assert check.passed is True and check.limit == SETTLED


def test_a_blown_up_simulation_gains_without_bound_and_fails_the_check() -> None:
    # semi-implicit Euler at 10 ms on the hopper's stiff ground: the foot gains energy at every bounce
    spec = {"kind": "simulate", "model": "hopper", "q0": {"base_y": 0.9}, "duration": 2.0, "dt": 0.01,
            "integrator": "euler"}
    motion = tasks.solve(tasks.parse_spec(spec)).motion
    assert motion.solver.status == "failed" and "blew up" in motion.solver.return_status
    gain = motion.validity["energy_gain_beyond_work_relative"]
    assert gain > 1e3, gain
    check = next(c for c in motion.checks if c.figure == "energy_gain_beyond_work_relative")
    assert check.passed is False and "gained energy nothing put in" in check.meaning
    assert judge_one("energy_gain_beyond_work_relative", 0.01).passed is True
