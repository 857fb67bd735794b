"""The house's judgement of a Motion's validity figures: which it knows how to judge, by what limit.

A task fills `Motion.validity` with figures by name; this module declares, in one table, the figures
whose limit the house can justify (by exact name, or by a shell pattern over names such as
`*.max_stretch_m` for a figure prefixed with an object's name): the unit in words, the limit, which
side of it is bad, and what failing means. Every other figure gets its unit (from its name's suffix)
and no verdict: a limit nobody can justify would be a guess shown in red.

Each limit's comment says where it comes from (a tolerance the solvers use, a test that asserts it of
the house's own examples, a doc that states it). `judge(validity)` turns the figures into checks, in
the order the task gave them; `tasks.solve` calls it once for every kind.
"""

import math
from dataclasses import dataclass
from fnmatch import fnmatchcase
from typing import Literal

from physanim.motion.document import ValidityCheck


@dataclass(frozen=True)
class Limit:
    """A figure (exact name, or a pattern with `*`) the house judges, and how."""

    figure: str
    unit: str  # '' for a flag (0 or 1) or a pure count
    limit: float
    bad: Literal["above", "below"]
    meaning: str
    # "warn": a figure whose excess is expected of a correct solve in some settings and tells the user
    # something to do, not that the solve is wrong (the page says it in amber, not red)
    severity: Literal["fail", "warn"] = "fail"


GENERALIZED = "N m or N"  # a generalized force: torque at a hinge, force along a slide or a free base's axis
REPLAY_M = 0.01  # the one tolerance docs and tests give a replayed motion's landing: 1 cm (see below)

LIMITS: tuple[Limit, ...] = (
    # tests/unit/tasks/test_examples.py asserts < 1e-9 of every example; docs/dynamics.md says ~1e-13
    Limit("equations_of_motion_residual", "m/s² or rad/s²", 1e-9, "above",
          "forward dynamics of the forces found does not give back the motion's accelerations (to 1e-9)"),
    # spacetime/nlp.py and spacetime/solve.py list a constraint row as violated beyond 1e-6;
    # tests/unit/spacetime/test_luxo_jump.py asserts dynamics_residual_Nm < 1e-6
    Limit("dynamics_residual_N", "N", 1e-6, "above",
          "Newton's law is off by more than 1e-6 N at some sample, where the house calls a constraint violated"),
    Limit("dynamics_residual_Nm", GENERALIZED, 1e-6, "above",
          "the equations of motion are off by more than 1e-6 at some node, where the house calls a constraint "
          "violated"),
    # tests/unit/tasks/test_examples.py (the double pendulum, RK4 at 1 ms over 10 s) and
    # tests/unit/simulation assert < 1e-6; docs/dynamics.md: ~1e-11 passive, ~1e-7 with work done
    Limit("energy_drift_relative", "relative", 1e-6, "above",
          "a passive figure's energy drifted by more than 1e-6 of its scale: the step is too long to trust"),
    Limit("energy_balance_error_relative", "relative", 1e-6, "above",
          "energy and the work done disagree by more than 1e-6 of their scale: the step is too long to trust"),
    # simulation/validity.contact_energy_validity: at most 0 in the continuous dynamics (the ground's damping and
    # friction only take); measured on the house's drops at 1 ms RK4: hopper 0, humanoid 2e-5, biped from 0.3 m
    # 0.005 (tests/unit/simulation/test_contact_energy.py); a blown-up run 3e7 and beyond. 0.05: ten times the worst
    Limit("energy_gain_beyond_work_relative", "relative", 0.05, "above",
          "the figure gained energy nothing put in (more than 5 % of its scale) on the ground: the simulation "
          "blew up, or the step is too long for the ground's stiffness"),
    # tests/unit/tasks/test_examples.py: the squat's feet flat on the ground explain it all, < 1e-8
    Limit("unexplained_base_force_N", "N", 1e-8, "above",
          "the motion needs a force at its base that no contact explains: something unseen holds it"),
    Limit("unexplained_base_moment_Nm", "N m", 1e-8, "above",
          "the motion needs a moment at its base that no contact explains: something unseen turns it"),
    # the same kind of figure as the base's (a force nothing can apply), so the same tolerance
    Limit("unactuated_joint_force_max", GENERALIZED, 1e-8, "above",
          "a joint without an actuator needs a force to move this way: nothing in the model applies it"),
    # dynamics/contact_split.py: the excess over the actuators' range; tests/unit/tasks/test_inverse.py
    # asserts 0 for a motion within the limits
    Limit("actuator_limit_excess", GENERALIZED, 0.0, "above",
          "the motion needs more torque or force than its actuators can give"),
    # docs/spacetime.md and tests/api/test_jump_api.py, tests/unit/spacetime/test_luxo_jump.py and
    # test_bspline_agrees.py: the replayed flight lands within 1 cm of the target (0.1 mm at 40 flight
    # steps; "the obstacle example lands 1.7 cm off at 40 steps: give it more")
    Limit("resimulated_flight_landing_error_m", "m", REPLAY_M, "above",
          "the flight replayed from its take-off lands more than 1 cm from the target"),
    Limit("resimulated_flight_base_error_m", "m", REPLAY_M, "above",
          "the flight replayed from its take-off ends more than 1 cm from the planned base position"),
    # the whole jump replayed open loop from the start on the spring-damper ground: spacetime/luxo.py
    # says this drifts ("large; reported, not asserted": open-loop torques on a compliant floor, the
    # default example ends 0.27 m off), so an excess is a warning with the remedy, not a failed solve
    Limit("resimulated_motion_end_error_m", "m", REPLAY_M, "above",
          "the jump's own torques, replayed open loop from the start on the compliant floor, end more than "
          "1 cm from the target (open-loop replays drift); a tracking job with controller lqr and reference "
          "{job: this job's id} replays it in closed loop", severity="warn"),
    # the planned landing itself: within 1e-6 in tests/unit/spacetime/test_luxo_jump.py, held to the
    # replayed landing's 1 cm here (a solver's success meets it by far)
    Limit("landing_error_m", "m", REPLAY_M, "above", "the jump lands more than 1 cm from its target"),
    # the particle's forces integrated on a 10x finer step (README): the same replay tolerance as the jump's
    Limit("resimulated_end_error_m", "m", REPLAY_M, "above",
          "the forces found, integrated on a finer step, miss the end by more than 1 cm: too few steps"),
    # docs/san.md, docs/control_graph.md (fell 0 or 1); the examples' tests assert fell == 0
    Limit("fell", "", 0.0, "above", "the figure fell"),
    # control/graph/locomotion.py: 1 when the run ended on an obstacle; a clearance below 0 is a hit
    # (tests/unit/control assert obstacle_1_clearance_m < 0 of a hit and > 0 of a leap)
    Limit("obstacles_hit", "", 0.0, "above", "the figure ran into an obstacle"),
    Limit("obstacle_*_clearance_m", "m", 0.0, "below", "the figure passed through an obstacle"),
    # tasks/fish_behaviour.py says "it swam through one" below 0
    Limit("min_clearance_m", "m", 0.0, "below", "the fish swam through an obstacle"),
    # tests/unit/control/test_servo_tracking.py: "the grasps hold" within 1 cm
    Limit("*.max_stretch_m", "m", 0.01, "above", "a grasp stretched more than 1 cm: it did not hold"),
    # docs/control_graph.md ("settle within 10 %") and four skill tests assert < 0.1 and < 0.05 m/s
    Limit("move_forward_speed_error_max", "relative", 0.1, "above",
          "a move_forward settled more than 10 % off its commanded speed"),
    Limit("rest_speed_max_mps", "m/s", 0.05, "above", "a rest still moved faster than 5 cm/s"),
    # the seek examples' tests assert arrived == 1
    Limit("arrived", "", 1.0, "below", "the figure did not reach its seek target in the time given"),
)

# A figure's unit from its name's last part, for figures without a limit (longest suffix first, so
# "_m_s" is a speed, not a length). Case matters: "_Nm" is a torque, "_m" a length.
SUFFIX_UNITS: tuple[tuple[str, str], ...] = (
    ("_body_lengths_per_s", "body lengths/s"), ("_body_lengths", "body lengths"), ("_rad_s", "rad/s"),
    ("_m_s", "m/s"), ("_mps", "m/s"), ("_per_s", "/s"), ("_relative", "relative"), ("_Nm", "N m"),
    ("_N", "N"), ("_J", "J"), ("_w", "W"), ("_W", "W"), ("_rad", "rad"), ("_deg", "°"), ("_kg", "kg"),
    ("_m", "m"), ("_s", "s"),
)
# Figures the suffix does not say (docs/dynamics.md, docs/spacetime.md)
NAMED_UNITS = {"resimulation_defect": "m or rad", "resimulated_end_error": "m or rad",
               "body_lengths": "body lengths"}


def declared(figure: str) -> Limit | None:
    """The table's entry for a figure: an exact name first, then the first pattern that matches."""
    exact = next((c for c in LIMITS if c.figure == figure), None)
    return exact or next((c for c in LIMITS if "*" in c.figure and fnmatchcase(figure, c.figure)), None)


def unit_of(figure: str) -> tuple[str, str]:
    """(label, unit) of a figure without a limit: its unit read off its name's suffix ('' if none)."""
    if figure in NAMED_UNITS:
        return figure.replace("_", " "), NAMED_UNITS[figure]
    suffix, unit = next(((s, u) for s, u in SUFFIX_UNITS if figure.endswith(s) and len(figure) > len(s)), ("", ""))
    return figure[:len(figure) - len(suffix)].replace("_", " "), unit


def judge_one(figure: str, value: float) -> ValidityCheck:
    """One figure judged: passed is None without a limit; a figure that is not a number fails its limit."""
    label, unit = unit_of(figure)
    c = declared(figure)
    if c is None:
        return ValidityCheck(figure=figure, label=label, value=value, unit=unit)
    # at the limit passes; NaN compares false both ways, so it is caught apart
    passed = math.isfinite(value) and (value <= c.limit if c.bad == "above" else value >= c.limit)
    return ValidityCheck(figure=figure, label=label, value=value, unit=c.unit, limit=c.limit, bad=c.bad,
                         passed=passed, meaning=c.meaning, severity=c.severity)


def judge(validity: dict[str, float | None]) -> list[ValidityCheck]:
    """Every validity figure as a check, in the task's order (None, a figure read back from JSON where it was not
    a number, is NaN again: it fails its limit)."""
    return [judge_one(k, math.nan if v is None else float(v)) for k, v in validity.items()]
