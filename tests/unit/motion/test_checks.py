"""The house's validity checks: limits judged at, above and below; patterns over object names; figures the
table does not know get a unit and no verdict; every kind's Motion is judged by `tasks.solve` (and so by the
CLI)."""

import json
import math
import subprocess
import sys
from pathlib import Path

import pytest

from physanim import tasks
from physanim.motion.checks import LIMITS, declared, judge, judge_one

REPO = Path(__file__).resolve().parents[3]


def test_a_limit_bad_above_passes_at_it_and_fails_over_it() -> None:
    at, over, under = (judge_one("resimulated_end_error_m", v) for v in (0.01, 0.0100001, 0.005))
    assert (at.passed, over.passed, under.passed) == (True, False, True)
    assert over.limit == 0.01 and over.bad == "above" and over.unit == "m"
    assert over.label == "resimulated end error" and "1 cm" in over.meaning


def test_a_limit_bad_below_fails_under_it() -> None:
    assert [judge_one("arrived", v).passed for v in (1.0, 0.0)] == [True, False]
    clear, touching, through = (judge_one("obstacle_1_clearance_m", v) for v in (0.2, 0.0, -0.01))
    assert (clear.passed, touching.passed, through.passed) == (True, True, False)
    assert through.bad == "below" and through.unit == "m"


def test_a_flag_fails_when_set() -> None:
    assert [judge_one("fell", v).passed for v in (0.0, 1.0)] == [True, False]


def test_a_pattern_judges_a_figure_named_after_its_object() -> None:
    held, slipped = judge_one("attach0.max_stretch_m", 0.004), judge_one("attach0.max_stretch_m", 0.03)
    assert held.passed and not slipped.passed and slipped.limit == 0.01
    assert slipped.label == "attach0.max stretch"
    assert declared("max_stretch_m") is None  # the pattern needs the object's name before it


def test_an_unknown_figure_gets_its_unit_and_no_verdict() -> None:
    for figure, unit in [("lamp.rms_error_rad", "rad"), ("speed_m_s", "m/s"), ("level_1_residual_Nm", "N m"),
                         ("max_water_power_w", "W"), ("transitions", ""), ("resimulation_defect", "m or rad")]:
        c = judge_one(figure, 123.0)
        assert (c.unit, c.limit, c.bad, c.passed, c.meaning) == (unit, None, None, None, ""), figure


def test_an_open_loop_replays_drift_is_a_warning_that_names_the_closed_loop_replay() -> None:
    """spacetime/luxo.py: the whole jump replayed open loop drifts on the compliant floor (reported, not
    asserted), so its excess warns rather than fails; the planned landing itself still fails."""
    drift, landing = judge_one("resimulated_motion_end_error_m", 0.27), judge_one("landing_error_m", 0.27)
    assert (drift.passed, drift.severity) == (False, "warn") and "controller lqr" in drift.meaning
    assert (landing.passed, landing.severity) == (False, "fail")
    assert judge_one("lamp.rms_error_rad", 1.0).severity is None  # no limit, no severity


def test_a_figure_that_is_no_number_fails_its_limit() -> None:
    assert judge_one("equations_of_motion_residual", math.nan).passed is False


def test_every_declared_limit_says_what_failing_means() -> None:
    assert len({c.figure for c in LIMITS}) == len(LIMITS)
    for c in LIMITS:
        assert c.meaning and c.bad in ("above", "below") and math.isfinite(c.limit), c


def test_judge_keeps_the_tasks_order() -> None:
    checks = judge({"b_m": 1.0, "dynamics_residual_N": 2e-6, "a": 0.0})
    assert [c.figure for c in checks] == ["b_m", "dynamics_residual_N", "a"]
    assert [c.passed for c in checks] == [None, False, None]


def example(name: str, **changes) -> dict:
    return {**json.loads((REPO / "examples" / name).read_text()), **changes}


@pytest.mark.parametrize(("spec", "failing"), [
    (example("particle.json", steps=10), {"resimulated_end_error_m"}),  # 3.6 cm off at the end: too coarse
    (example("particle.json"), set()),
    (example("simulate_double_pendulum.json", duration=1.0), set()),
])
def test_every_kind_is_judged_where_it_is_solved(spec: dict, failing: set[str]) -> None:
    motion = tasks.solve(tasks.parse_spec(spec)).motion
    assert motion.solver.status == "succeeded"  # a failing check keeps the status
    assert [c.figure for c in motion.checks] == list(motion.validity)
    assert {c.figure for c in motion.checks if c.passed is False} == failing
    assert any(c.passed for c in motion.checks)


def test_the_cli_writes_the_checks(tmp_path: Path) -> None:
    spec = tmp_path / "coarse.json"
    spec.write_text(json.dumps(example("particle.json", steps=10)))
    out = tmp_path / "motion.json"
    done = subprocess.run([sys.executable, "-m", "physanim.cli", "solve", str(spec), "-o", str(out)],
                          capture_output=True, text=True, timeout=120, cwd=REPO)
    assert done.returncode == 0, done.stderr  # succeeded: the check fails, the status stays
    checks = {c["figure"]: c for c in json.loads(out.read_text())["checks"]}
    assert checks["resimulated_end_error_m"]["passed"] is False and checks["dynamics_residual_N"]["passed"] is True
