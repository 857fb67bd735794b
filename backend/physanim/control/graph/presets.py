"""Graphs the API can name ("graph": "raibert_hopper"), as data; `parameters` in a spec override theirs.

raibert_hopper (model raibert_hopper): Raibert's planar hopper (Raibert 1986; Hodgins & Raibert 1991) in five
states, flight -> touchdown -> compression -> thrust -> lift-off -> flight. In flight the hip places the
foot at x_f = xdot T_s / 2 + k (xdot - speed) ahead of the hip; in stance the hip servoes the body's
pitch (attitude); at the bottom of the compression the leg actuator pushes with `thrust`, which sets
the hop height. Touchdown is a brief limp hip, so the foot does not slip at impact.

simbicon_walk (model biped): SIMBICON (Yin, Loken & van de Panne 2007), the paper's 2D walk: states
0 and 2 last 0.3 s, states 1 and 3 end when the swing foot touches down; the right leg stands in 0
and 1, the left in 2 and 3. Swing hip in the world frame with balance feedback theta_d = theta_d0 +
c_d d + c_v v; torso upright in the world frame through the stance hip, tau_stance = -tau_torso -
tau_swing. Angles: hip positive forward, knee negative bent, ankle positive toe up.

biped_run (model biped): a run as alternating one-legged hops (Raibert 1986, ch. 4; Hodgins et al. 1995):
flight_r -> stance_r -> thrust_r -> flight_l -> ... In flight the landing leg is placed by Raibert's rule
and extended; in stance its hip servoes the torso's pitch, its knee is a spring, and from the bottom of the
compression (com_vy >= 0) knee and ankle push off; the idle leg mirrors the other about the torso. The
numbers came from a search (see docs/control_graph.md, "The run"); it needs a flying start (INITIAL_STATES).
"""

from __future__ import annotations

import copy
import math
import re
from typing import Any

_HOPPER: dict[str, Any] = {
    "parameters": {"speed": 0.0, "stance_scale": 0.8, "placement_gain": 0.08, "thrust": 40.0,
                   "attitude_kp": 300.0, "attitude_kd": 40.0},
    "memory": {"stance_start": 0.0, "last_stance": 0.2},
    "initial": "flight",
    "states": [
        {"name": "flight",
         "laws": [{"type": "foot_placement", "joint": "hip", "foot": "foot", "speed": "speed",
                   "stance_time": "last_stance * stance_scale", "gain": "placement_gain", "kp": 60.0, "kd": 3.0},
                  {"type": "pd", "joint": "leg", "target": 0.0, "kp": 1000.0, "kd": 20.0}],
         "transitions": [{"to": "touchdown", "condition": "contact(foot)", "set": {"stance_start": "t"}}]},
        {"name": "touchdown",
         "laws": [],
         "transitions": [{"to": "compression", "condition": "time >= 0.01"}]},
        {"name": "compression",
         "laws": [{"type": "attitude", "body": "body", "joint": "hip", "target": 0.0, "kp": "attitude_kp",
                   "kd": "attitude_kd"}],
         "transitions": [{"to": "thrust", "condition": "rate(leg) >= 0 and angle(leg) < -0.01"},
                         {"to": "flight", "condition": "not contact(foot)"}]},
        {"name": "thrust",
         "laws": [{"type": "attitude", "body": "body", "joint": "hip", "target": 0.0, "kp": "attitude_kp",
                   "kd": "attitude_kd"},
                  {"type": "thrust", "joint": "leg", "force": "thrust"}],
         "transitions": [{"to": "liftoff", "condition": "angle(leg) >= 0 or not contact(foot)"}]},
        {"name": "liftoff",
         "laws": [{"type": "pd", "joint": "leg", "target": 0.0, "kp": 1000.0, "kd": 20.0}],
         "transitions": [{"to": "flight", "condition": "not contact(foot)",
                          "set": {"last_stance": "t - stance_start"}}]},
    ],
}


def _simbicon_state(name: str, stance: str, swing: str, end: dict[str, Any], swing_hip: float, swing_knee: float,
                    swing_ankle: float, stance_knee: float, stance_ankle: float, cd: str, cv: str) -> dict[str, Any]:
    return {
        "name": name,
        "laws": [
            {"type": "pd", "joint": f"hip_{swing}", "frame": "world", "target": swing_hip, "kp": "hip_kp",
             "kd": "hip_kd", "balance": {"cd": cd, "cv": cv, "reference": f"foot_{stance}"}},
            {"type": "pd", "joint": f"knee_{swing}", "target": swing_knee, "kp": "knee_kp", "kd": "knee_kd"},
            {"type": "pd", "joint": f"ankle_{swing}", "target": swing_ankle, "kp": "ankle_kp", "kd": "ankle_kd"},
            {"type": "pd", "joint": f"knee_{stance}", "target": stance_knee, "kp": "knee_kp", "kd": "knee_kd"},
            {"type": "pd", "joint": f"ankle_{stance}", "target": stance_ankle, "kp": "ankle_kp", "kd": "ankle_kd"},
            {"type": "attitude", "body": "torso", "joint": f"hip_{stance}", "compensate": [f"hip_{swing}"],
             "target": "torso_target", "kp": "torso_kp", "kd": "torso_kd"},
        ],
        "transitions": [end],
    }


def _simbicon() -> dict[str, Any]:
    states = []
    for k, (stance, swing) in enumerate((("r", "l"), ("l", "r"))):
        a, b, nxt = 2 * k, 2 * k + 1, (2 * k + 2) % 4
        states.append(_simbicon_state(f"state{a}", stance, swing, {"to": f"state{b}", "condition": "time >= dt0"},
                                      0.5, -1.1, 0.6, -0.05, 0.0, "cd0", "cv0"))
        touch = f"contact(heel_{swing}) or contact(toe_{swing})"
        states.append(_simbicon_state(f"state{b}", stance, swing, {"to": f"state{nxt}", "condition": touch},
                                      -0.1, -0.05, 0.15, -0.1, 0.0, "cd1", "cv1"))
    return {
        "parameters": {"dt0": 0.3, "cd0": 0.0, "cv0": 0.2, "cd1": 2.2, "cv1": 0.0, "torso_target": 0.0,
                       "hip_kp": 300.0, "hip_kd": 30.0, "knee_kp": 300.0, "knee_kd": 30.0, "ankle_kp": 30.0,
                       "ankle_kd": 3.0, "torso_kp": 300.0, "torso_kd": 30.0},
        "initial": "state0",
        "states": states,
    }


def _run_flight(nxt: str, other: str) -> dict[str, Any]:
    """Flight before the `nxt` leg lands: it is placed (Raibert) and nearly straight, foot level; the `other`
    leg, just off the ground, swings forward tucked."""
    return {
        "name": f"flight_{nxt}",
        "laws": [*_run_landing_leg(nxt), *_run_swing_leg(other, nxt, "tuck_knee")],
        "transitions": [{"to": f"stance_{nxt}", "condition": f"contact(heel_{nxt}) or contact(toe_{nxt})",
                         "set": {"stance_start": "t"}}],
    }


def _run_landing_leg(side: str) -> list[dict[str, Any]]:
    return [{"type": "foot_placement", "joint": f"hip_{side}", "foot": f"heel_{side}", "speed": "speed",
             "stance_time": "last_stance * stance_scale", "gain": "placement_gain", "kp": "place_kp",
             "kd": "place_kd"},
            {"type": "pd", "joint": f"knee_{side}", "target": "land_knee", "kp": "swing_knee_kp",
             "kd": "swing_knee_kd"},
            {"type": "pd", "joint": f"ankle_{side}", "frame": "world", "target": "land_foot", "kp": "ankle_kp",
             "kd": "ankle_kd"}]


def _run_swing_leg(side: str, other: str, knee: str) -> list[dict[str, Any]]:
    """The idle leg mirrors the other leg about the torso (Raibert's biped: hip_idle = -hip_other), so the two
    hips' reactions on the torso nearly cancel while one leg sweeps back and the other forward."""
    return [{"type": "pd", "joint": f"hip_{side}", "target": f"-angle(hip_{other}) + swing_hip",
             "kp": "swing_hip_kp", "kd": "swing_hip_kd"},
            {"type": "pd", "joint": f"knee_{side}", "target": knee, "kp": "swing_knee_kp", "kd": "swing_knee_kd"},
            {"type": "pd", "joint": f"ankle_{side}", "target": 0.0, "kp": "ankle_kp", "kd": "ankle_kd"}]


def _run_stance(side: str, other: str, thrust: bool) -> dict[str, Any]:
    """Stance on `side`: the hip holds the torso's pitch (minus the swing hip's torque on the torso); the knee is
    a spring in the compression and extends in the thrust (from the bottom, com_vy >= 0), when the ankle pushes
    off too. The thrust ends when the knee is nearly straight: the leg is then tucked as the new swing leg, so
    its foot leaves the ground at once. The swing leg tucks in the compression and reaches for its landing in
    the thrust, to be placed and extended by the short flight."""
    leg = "thrust" if thrust else "stance"
    pushed = {"to": f"flight_{other}", "condition": f"angle(knee_{side}) >= thrust_end or (not contact(heel_{side}) "
              f"and not contact(toe_{side}))", "set": {"last_stance": "t - stance_start"}}
    liftoff = {"to": f"flight_{other}", "condition": f"not contact(heel_{side}) and not contact(toe_{side})",
               "set": {"last_stance": "t - stance_start"}}
    bottom = {"to": f"thrust_{side}", "condition": "com_vy >= 0 and time >= min_compression"}
    return {
        "name": f"{leg}_{side}",
        "laws": [{"type": "attitude", "body": "torso", "joint": f"hip_{side}", "compensate": [f"hip_{other}"],
                  "target": "torso_target", "kp": "torso_kp", "kd": "torso_kd"},
                 {"type": "pd", "joint": f"knee_{side}", "target": f"{leg}_knee", "kp": f"{leg}_knee_kp",
                  "kd": f"{leg}_knee_kd"},
                 {"type": "pd", "joint": f"ankle_{side}", "target": f"{leg}_ankle", "kp": f"{leg}_ankle_kp",
                  "kd": "ankle_kd"},
                 *_run_swing_leg(other, side, "land_knee" if thrust else "tuck_knee")],
        "transitions": [pushed] if thrust else [liftoff, bottom],
    }


def _run() -> dict[str, Any]:
    states = []
    for side, other in (("r", "l"), ("l", "r")):
        states += [_run_flight(side, other), _run_stance(side, other, False), _run_stance(side, other, True)]
    return {
        # found by a search over these numbers (random perturbations kept when the 20 s runs at 1.5, 1.75
        # and 2 m/s went better: no fall, a flight in every stride, the commanded speed), from a hand-set start
        "parameters": {"speed": 1.5, "stance_scale": 0.56, "placement_gain": 0.35, "place_kp": 670.0,
                       "place_kd": 80.0, "land_knee": -0.8, "land_foot": 0.0, "swing_hip": 0.23,
                       "swing_hip_kp": 74.0, "swing_hip_kd": 74.0, "tuck_knee": -0.63, "swing_knee_kp": 70.0,
                       "swing_knee_kd": 15.0, "ankle_kp": 100.0, "ankle_kd": 5.0, "torso_target": -0.01,
                       "torso_kp": 790.0, "torso_kd": 77.0, "min_compression": 0.035,
                       "stance_knee": -0.19, "stance_knee_kp": 200.0, "stance_knee_kd": 10.0,
                       "stance_ankle": 0.27, "stance_ankle_kp": 190.0,
                       "thrust_knee": -0.15, "thrust_knee_kp": 800.0, "thrust_knee_kd": 10.0, "thrust_end": -0.19,
                       "thrust_ankle": -0.14, "thrust_ankle_kp": 840.0},
        "memory": {"stance_start": 0.0, "last_stance": 0.25},
        "initial": "flight_r",
        "states": states,
    }


def _humanoid_state(name: str, stance: str, swing: str, end: dict[str, Any], phase: str) -> dict[str, Any]:
    """One of SIMBICON's four states on the 3D humanoid; `phase` 0 (timed, the swing leg lifts) or 1 (until the
    swing foot strikes). Coronal angles turn a leg about +x, toward the model's left (-z): `side` = +1 for a left
    swing leg, -1 for a right one, so `swing_width` abducts either swing leg."""
    side = "1" if swing == "l" else "-1"
    return {
        "name": name,
        "laws": [
            {"type": "ball_pd", "joint": f"hip_{swing}", "frame": "heading",
             "target": {"sagittal": f"swing_hip{phase} + swing_hip_per_speed * max(speed - base_speed, 0)"
                                    f" - cv{phase} * speed",
                        "coronal": f"{side} * swing_width", "twist": 0.0},
             "kp": "hip_kp", "kd": "hip_kd",
             "balance": {"cd": f"cd{phase}", "cv": f"cv{phase}", "cd_coronal": "cd_coronal",
                         "cv_coronal": "cv_coronal", "reference": f"foot_{stance}",
                         "limit": "balance_limit + limit_per_speed * max(speed - base_speed, 0)"}},
            {"type": "pd", "joint": f"knee_{swing}", "target": f"swing_knee{phase}", "kp": "knee_kp",
             "kd": "knee_kd"},
            {"type": "pd", "joint": f"ankle_{swing}", "target": f"swing_ankle{phase}", "kp": "ankle_kp",
             "kd": "ankle_kd"},
            {"type": "pd", "joint": f"knee_{stance}", "target": f"stance_knee{phase}", "kp": "knee_kp",
             "kd": "knee_kd"},
            {"type": "pd", "joint": f"ankle_{stance}", "target": "stance_ankle", "kp": "stance_ankle_kp",
             "kd": "ankle_kd"},
            {"type": "ball_pd", "joint": "waist", "kp": "waist_kp", "kd": "waist_kd"},
            {"type": "ball_pd", "joint": "shoulder_l", "target": {"coronal": "-arm_out"}, "kp": "arm_kp",
             "kd": "arm_kd"},
            {"type": "ball_pd", "joint": "shoulder_r", "target": {"coronal": "arm_out"}, "kp": "arm_kp",
             "kd": "arm_kd"},
            {"type": "pd", "joint": "elbow_l", "target": "elbow", "kp": "arm_kp", "kd": "arm_kd"},
            {"type": "pd", "joint": "elbow_r", "target": "elbow", "kp": "arm_kp", "kd": "arm_kd"},
            {"type": "attitude_3d", "body": "pelvis", "joint": f"hip_{stance}", "compensate": [f"hip_{swing}", "waist"],
             "target": {"sagittal": "pelvis_lean + lean_per_speed * max(speed - base_speed, 0)"},
             "heading": "clip(heading, -turn_rate * max(t - turn_at, 0), turn_rate * max(t - turn_at, 0))",
             "kp": "pelvis_kp", "kd": "pelvis_kd"},
        ],
        "transitions": [end],
    }


def _humanoid_walk() -> dict[str, Any]:
    states = []
    for k, (stance, swing) in enumerate((("r", "l"), ("l", "r"))):
        a, b, nxt = 2 * k, 2 * k + 1, (2 * k + 2) % 4
        timer = {"to": f"state{b}", "condition": "time >= dt0 + dt0_per_speed * max(speed - base_speed, 0)"}
        states.append(_humanoid_state(f"state{a}", stance, swing, timer, "0"))
        touch = " or ".join(f"contact({p}_{swing}_{e})" for p in ("heel", "toe") for e in ("in", "out"))
        states.append(_humanoid_state(f"state{b}", stance, swing,
                                      {"to": f"state{nxt}", "condition": f"time >= 0.05 and ({touch})"}, "1"))
    return {
        "parameters": HUMANOID_WALK_PARAMETERS.copy(),
        "initial": "state0",
        "states": states,
    }


# Found by a search (tmp scripts, recorded here): from SIMBICON's 2D numbers (Yin et al. 2007: dt0 0.3, swing hip 0.5 /
# -0.1, swing knee -1.1 / -0.05, swing ankle 0.6 / 0.15, cd1 2.2, cv0 0.2) and hand-set gains, which fell at 1.5 s,
# a (1+1) random search (each number moved with probability 0.4 by 8 % of its range, kept when better) over the 26
# numbers of the gait and the gains: 150 walks of 8 s scored by the time before a fall (the pelvis below 0.75 m or
# tilted 0.7 rad), then 400 walks of 20 s scored by that less the error of the 0.6 m/s speed, the lateral drift and
# the yaw excursion (rounded to 3 decimals). Then two numbers were set by hand from what failed, not searched: that
# walk fell after a 100 N side push from its right (the swing leg, abducted ever further by the coronal feedback,
# lifted its foot off the floor and never landed), so each plane's feedback is clipped to `balance_limit` 0.4 rad
# (0.6 and 0.8 still fell); clipped, a 90 degree turn at 0.5 rad/s sped it up to 1.1 m/s and it fell, so the desired
# heading turns at `turn_rate` 0.3 rad/s. Faster commands fell (0.7 m/s and up), so above `base_speed` four numbers
# move with the command, (speed - base_speed) times a slope: the step time, the swing hip's angle, the pelvis's lean
# and the feedback's clip; the slopes were found by another (1+1) search (200 candidates, each number moved with
# probability 0.6 by 10 % of its range), scored by walks of 20 s commanded 0.75, 0.9 and 1 m/s from the preset's
# start: the time before a fall less the speed error. Below base_speed nothing moves; at it the walk is unchanged.
# Checked by tests/unit/control/graph/test_humanoid_walk.py.
HUMANOID_WALK_PARAMETERS: dict[str, float] = {
    "speed": 0.6, "heading": 0.0, "turn_at": 0.0, "turn_rate": 0.3, "dt0": 0.289, "swing_hip0": 0.52,
    "swing_hip1": 0.034, "swing_knee0": -1.166, "swing_knee1": -0.113, "swing_ankle0": 0.52, "swing_ankle1": 0.087,
    "stance_knee0": -0.049, "stance_knee1": -0.199, "stance_ankle": 0.001, "cd0": 0.287, "cv0": 0.262, "cd1": 2.199,
    "cv1": 0.142, "cd_coronal": 0.612, "cv_coronal": 0.646, "swing_width": 0.029, "hip_kp": 264.448,
    "hip_kd": 44.202, "knee_kp": 326.494, "knee_kd": 49.965, "ankle_kp": 67.13, "ankle_kd": 6.0,
    "stance_ankle_kp": 58.111, "waist_kp": 500.0, "waist_kd": 50.0, "arm_kp": 50.0, "arm_kd": 5.0, "arm_out": 0.1,
    "elbow": 0.3, "balance_limit": 0.4, "pelvis_lean": -0.004, "pelvis_kp": 776.96, "pelvis_kd": 68.422,
    # above base_speed, the numbers move with the command (the walk at base_speed is the one searched for above)
    "base_speed": 0.6, "dt0_per_speed": -0.072, "swing_hip_per_speed": 0.337, "lean_per_speed": -0.538,
    "limit_per_speed": 0.515,
}


def _humanoid_points(side: str) -> list[str]:
    return [f"{p}_{side}_{e}" for p in ("heel", "toe") for e in ("in", "out")]


def _humanoid_touch(side: str) -> str:
    return " or ".join(f"contact({p})" for p in _humanoid_points(side))


def _humanoid_off(side: str) -> str:
    return " and ".join(f"not contact({p})" for p in _humanoid_points(side))


def _humanoid_upper() -> list[dict[str, Any]]:
    """Waist held straight; each arm swings against the leg on its own side (its thigh's pitch times
    `arm_swing`), elbows bent: the arms take up some of the legs' yaw and pitch reactions on the torso."""
    return [{"type": "ball_pd", "joint": "waist", "kp": "waist_kp", "kd": "waist_kd"},
            *({"type": "ball_pd", "joint": f"shoulder_{s}",
               "target": {"sagittal": f"-arm_swing * pitch(thigh_{s})", "coronal": f"{c}arm_out"},
               "kp": "arm_kp", "kd": "arm_kd"} for s, c in (("l", "-"), ("r", ""))),
            *({"type": "pd", "joint": f"elbow_{s}", "target": "elbow", "kp": "arm_kp", "kd": "arm_kd"}
              for s in ("l", "r"))]


def _humanoid_idle_leg(side: str, other: str, knee: str) -> list[dict[str, Any]]:
    """The idle leg's thigh mirrors the other thigh about the vertical (its pitch, heading frame), as biped_run's
    does about the torso: one leg sweeps forward as the other sweeps back."""
    return [{"type": "ball_pd", "joint": f"hip_{side}", "frame": "heading",
             "target": {"sagittal": f"-pitch(thigh_{other}) + swing_hip"}, "kp": "swing_hip_kp",
             "kd": "swing_hip_kd"},
            {"type": "pd", "joint": f"knee_{side}", "target": knee, "kp": "swing_knee_kp", "kd": "swing_knee_kd"},
            {"type": "pd", "joint": f"ankle_{side}", "target": 0.0, "kp": "ankle_kp", "kd": "ankle_kd"}]


def _humanoid_run_flight(nxt: str, other: str) -> dict[str, Any]:
    """Flight before the `nxt` leg lands: placed by foot_placement_3d (Raibert, both directions; `width` out to
    the midline from its hip), knee nearly straight, foot level; the `other` leg tucked."""
    width = "-foot_in" if nxt == "r" else "foot_in"  # +z is the model's right: toward the midline
    return {
        "name": f"flight_{nxt}",
        "laws": [{"type": "foot_placement_3d", "joint": f"hip_{nxt}", "foot": f"heel_{nxt}_in", "speed": "speed",
                  "width": width, "stance_time": "last_stance * stance_scale", "gain": "placement_gain",
                  "kp": "place_kp", "kd": "place_kd"},
                 {"type": "pd", "joint": f"knee_{nxt}", "target": "land_knee", "kp": "swing_knee_kp",
                  "kd": "swing_knee_kd"},
                 {"type": "pd", "joint": f"ankle_{nxt}", "frame": "world", "target": "land_foot", "kp": "ankle_kp",
                  "kd": "ankle_kd"},
                 *_humanoid_idle_leg(other, nxt, "tuck_knee"), *_humanoid_upper()],
        "transitions": [{"to": f"stance_{nxt}", "condition": _humanoid_touch(nxt), "set": {"stance_start": "t"}}],
    }


def _humanoid_run_stance(side: str, other: str, thrust: bool) -> dict[str, Any]:
    """Stance on `side`, compression (`stance_X`, until com_vy >= 0 after min_compression) or thrust (`thrust_X`,
    until the knee is back at thrust_end or the foot is off): the stance hip servoes the pelvis (attitude_3d:
    lean `run_lean`, yaw to `heading`) taking off the idle hip's and the waist's torques; the knee is a spring
    about stance_knee, then extends toward thrust_knee with the ankle pushing off."""
    leg = "thrust" if thrust else "stance"
    end = {"set": {"last_stance": "t - stance_start"}}
    pushed = {"to": f"flight_{other}", "condition": f"angle(knee_{side}) >= thrust_end or ({_humanoid_off(side)})",
              **end}
    liftoff = {"to": f"flight_{other}", "condition": f"time >= min_compression and {_humanoid_off(side)}", **end}
    bottom = {"to": f"thrust_{side}", "condition": "com_vy >= 0 and time >= min_compression"}
    return {
        "name": f"{leg}_{side}",
        "laws": [{"type": "pd", "joint": f"knee_{side}", "target": f"{leg}_knee", "kp": f"{leg}_knee_kp",
                  "kd": f"{leg}_knee_kd"},
                 {"type": "pd", "joint": f"ankle_{side}", "target": f"{leg}_ankle", "kp": f"{leg}_ankle_kp",
                  "kd": "ankle_kd"},
                 *_humanoid_idle_leg(other, side, "land_knee" if thrust else "tuck_knee"), *_humanoid_upper(),
                 {"type": "attitude_3d", "body": "pelvis", "joint": f"hip_{side}",
                  "compensate": [f"hip_{other}", "waist"],
                  "target": {"sagittal": "run_lean"}, "heading": "heading", "kp": "pelvis_kp", "kd": "pelvis_kd"}],
        "transitions": [pushed] if thrust else [liftoff, bottom],
    }


def _humanoid_run() -> dict[str, Any]:
    states = []
    for side, other in (("r", "l"), ("l", "r")):
        states += [_humanoid_run_flight(side, other), _humanoid_run_stance(side, other, False),
                   _humanoid_run_stance(side, other, True)]
    return {"parameters": HUMANOID_RUN_PARAMETERS.copy(), "memory": {"stance_start": 0.0, "last_stance": 0.2},
            "initial": "flight_r", "states": states}


# Found by a search (tmp scripts, recorded here), from hand-set numbers (which fell at 0.6 s), over the 32 numbers
# below within ranges (the gains' and angles' plausible spans); every run 1 ms RK4 from the flying start, a fall being
# the pelvis below 0.7 m or its pitch or roll beyond 0.7 rad. (1) A seeded (1+1) random search (each number moved
# with probability 0.3 by 10 % of its range), 6 s and 10 s runs scored by the time before a fall: about 1000 runs
# found only a hop in place (it survived, at -0.3 m/s), so (2) the score's clock also stops when the pelvis is 1 m
# behind (or ahead of) a ghost running at the commanded speed, and the search became a seeded CMA-ES (pycma, popsize
# 12, the numbers scaled to their ranges): 2 m/s, sigma 0.15, 8 s runs (a 3 s run first; only survivors ran on),
# scored by the time before the fall or the ghost, then less the speed error over the second half, the lateral drift
# and the yaw, plus the share of time in the air (up to 0.3); 20 s runs from there on (sigma 0.06-0.08), the score
# also less the share of strides without a flight or with a duty factor from 0.45 up: at 2 m/s, 2.5 m/s (each start
# at its speed) and 3 m/s. The best at 3 m/s fell when its numbers were rounded to 3 decimals, and its start 1 cm
# lower, so (3) a CMA-ES (sigma 0.04, 10 candidates a generation, 18 generations) scored each candidate, its numbers
# rounded as written here, by the mean over six 20 s runs: commands 2.9, 3 and 3.1 m/s and starts 5 mm lower or
# higher, at 2.95 or 3.05 m/s. About 4000 runs in all. Checked by tests/unit/control/graph/test_humanoid_run.py.
HUMANOID_RUN_PARAMETERS: dict[str, float] = {
    "speed": 3.0, "heading": 0.0, "stance_scale": 0.396, "placement_gain": 0.251, "foot_in": 0.005,
    "place_kp": 1324.8, "place_kd": 130.6, "land_knee": -0.498, "land_foot": 0.298, "swing_hip": 0.157,
    "swing_hip_kp": 251.1, "swing_hip_kd": 72.183, "tuck_knee": -0.931, "swing_knee_kp": 161.8,
    "swing_knee_kd": 8.667, "ankle_kp": 98.788, "ankle_kd": 4.441, "run_lean": -0.068, "pelvis_kp": 1744.9,
    "pelvis_kd": 169.9, "min_compression": 0.058, "stance_knee": -0.105, "stance_knee_kp": 996.5,
    "stance_knee_kd": 12.805, "stance_ankle": 0.198, "stance_ankle_kp": 588.6, "thrust_knee": -0.251,
    "thrust_knee_kp": 1726.3, "thrust_knee_kd": 20.625, "thrust_end": -0.024, "thrust_ankle": -0.573,
    "thrust_ankle_kp": 566.2, "arm_swing": 0.625, "elbow": 1.142, "waist_kp": 500.0, "waist_kd": 50.0,
    "arm_kp": 50.0, "arm_kd": 5.0, "arm_out": 0.1,
}


_NOT_EXPRESSIONS = ("type", "joint", "body", "foot", "frame", "reference", "compensate", "name", "to")


def _renamed(data: Any, names: dict[str, str], states: dict[str, str] | None = None) -> Any:
    """A copy of graph data (states, laws, transitions) with the names in its expressions replaced (a name by
    another name or by a parenthesised expression) and, with `states`, its transitions' targets renamed."""
    def expression(text: str) -> str:
        return re.sub(r"(?<![A-Za-z0-9_])[A-Za-z_][A-Za-z0-9_]*(?![A-Za-z0-9_])",
                      lambda m: names.get(m.group(0), m.group(0)), text)

    if isinstance(data, list):
        return [_renamed(v, names, states) for v in data]
    if not isinstance(data, dict):
        return expression(data) if isinstance(data, str) else data
    out: dict[str, Any] = {}
    for key, value in data.items():
        if key == "to" and states is not None:
            out[key] = states.get(value, value)
        elif key == "name" and states is not None:
            out[key] = states.get(value, value)
        elif key in _NOT_EXPRESSIONS:
            out[key] = copy.deepcopy(value)
        else:
            out[key] = _renamed(value, names, states)
    return out


# the speed command of humanoid_walk_run: walk_speed until change_at, then up at `accel` (m/s^2) to `speed`
_COMMAND = "min(speed, walk_speed + accel * max(t - change_at, 0))"
_RUN_SHARED = ("speed", "heading")  # the run's numbers the whole graph shares (the others get a prefix)
# the bridge's numbers go from its own (acc_X, at com_vx <= acc_v0) to the run's (run_X, from acc_v1) with the speed
_BLEND = "clip((com_vx - acc_v0) / (acc_v1 - acc_v0), 0, 1)"


def _humanoid_walk_run() -> dict[str, Any]:
    """The walk's four states, then (once the command passes `run_above`, at a swing foot's strike) accelerating
    run strides (the run's six states, own numbers, foot placement asking for `acc_dv` more than the current
    speed), handing over in flight to the run's six states when com_vx reaches `acc_handoff`."""
    walk, run = _humanoid_walk(), _humanoid_run()
    walk_names = {"speed": f"min({_COMMAND}, walk_top)"}
    states = []
    for state in _renamed(walk["states"], walk_names):
        for tr in state["transitions"]:
            if tr["to"] in ("state0", "state2"):  # the swing foot strikes: the first stance of the bridge instead
                side = "l" if tr["to"] == "state2" else "r"
                state["transitions"].insert(0, {"to": f"accel_stance_{side}",
                                                "condition": f"({tr['condition']}) and {_COMMAND} >= run_above",
                                                "set": {"stance_start": "t"}})
                break
        states.append(state)
    own = [n for n in HUMANOID_RUN_PARAMETERS if n not in _RUN_SHARED]
    bridge_states = {s["name"]: f"accel_{s['name']}" for s in run["states"]}
    blended = {n: f"(acc_{n} + (run_{n} - acc_{n}) * {_BLEND})" for n in own}
    bridge = _renamed(run["states"], {**blended, "speed": "com_vx + acc_dv"}, bridge_states)
    for state in bridge:
        if state["name"].startswith("accel_flight_"):
            state["transitions"].insert(0, {"to": state["name"].removeprefix("accel_"),
                                            "condition": "com_vx >= acc_handoff"})
    running = _renamed(run["states"], {**{n: f"run_{n}" for n in own}, "speed": _COMMAND})
    parameters = {**{k: v for k, v in HUMANOID_WALK_PARAMETERS.items() if k != "speed"},
                  **HUMANOID_WALK_RUN_PARAMETERS,
                  **{f"run_{n}": HUMANOID_RUN_PARAMETERS[n] for n in own}}
    return {"parameters": parameters, "memory": {"stance_start": 0.0, "last_stance": 0.2}, "initial": "state0",
            "states": [*states, *bridge, *running]}


# The command and the bridge's numbers (the walk's and the run's are theirs, the run's prefixed run_). The bridge's
# acc_ numbers were found by scripts/tune_humanoid_walk_run.py, a seeded CMA-ES (popsize 12, the numbers scaled to
# their ranges and rounded to 3 decimals before each run), every candidate rolled out from each start's handover (the
# walk's numbers are not searched) to 24 s and scored by the time before a fall or a 2.5 m lag behind a ghost at the
# command, then the running speed over 16-24 s, the strides without a flight and the largest duty factor; a
# candidate's score the mean and the worst of its starts'. Three runs, each from the last's best: (1) --from-run
# --seed 1 --sigma 0.15 --generations 40, five starts (the preset's, the pelvis 4 mm lower or 1 cm higher, the ramp
# from 6 or 10 s), from the run's own numbers (which fell at 11.8 s, in the bridge's third second): its best
# survived all five, but ramps from 5, 7 or 9 s fell; (2) --seed 2 --sigma 0.1 --generations 30, nine starts (ramps
# also from 5, 7, 9 and 11 s): all nine survived, one stride with a duty factor of 0.8; (3) --seed 3 --sigma 0.05
# --generations 20 --duty-weight 20, the same nine: duty factors 0.21-0.23 in all nine. About 1100 candidates. The
# waist's and arms' gains and arm_out are the run's, not searched. Checked by
# tests/unit/control/graph/test_humanoid_walk_run.py; of ramps from 4 to 12 s in 0.25 s steps, 6 of 33 fall.
HUMANOID_WALK_RUN_PARAMETERS: dict[str, float] = {
    "speed": 3.0, "walk_speed": 0.6, "change_at": 8.0, "accel": 0.5, "walk_top": 1.0, "run_above": 1.0,
    "acc_dv": 0.002, "acc_handoff": 2.908, "acc_v0": 1.131, "acc_v1": 2.481, "acc_stance_scale": 0.438,
    "acc_placement_gain": 0.502, "acc_foot_in": -0.027, "acc_place_kp": 562.395, "acc_place_kd": 97.029,
    "acc_land_knee": -0.605, "acc_land_foot": 0.299, "acc_swing_hip": 0.277, "acc_swing_hip_kp": 52.126,
    "acc_swing_hip_kd": 34.521, "acc_tuck_knee": -0.71, "acc_swing_knee_kp": 327.928, "acc_swing_knee_kd": 6.173,
    "acc_ankle_kp": 104.372, "acc_ankle_kd": 2.752, "acc_run_lean": -0.021, "acc_pelvis_kp": 791.895,
    "acc_pelvis_kd": 280.802, "acc_min_compression": 0.035, "acc_stance_knee": -0.356, "acc_stance_knee_kp": 568.361,
    "acc_stance_knee_kd": 12.213, "acc_stance_ankle": 0.544, "acc_stance_ankle_kp": 777.63, "acc_thrust_knee": -0.106,
    "acc_thrust_knee_kp": 742.464, "acc_thrust_knee_kd": 32.483, "acc_thrust_end": 0.002, "acc_thrust_ankle": -0.56,
    "acc_thrust_ankle_kp": 828.315, "acc_arm_swing": 0.749, "acc_elbow": 1.724, "acc_waist_kp": 500.0,
    "acc_waist_kd": 50.0, "acc_arm_kp": 50.0, "acc_arm_kd": 5.0, "acc_arm_out": 0.1,
}


PRESETS: dict[str, tuple[str, dict[str, Any]]] = {  # name: (the model it is written for, the graph)
    "raibert_hopper": ("raibert_hopper", _HOPPER),
    "simbicon_walk": ("biped", _simbicon()),
    "biped_run": ("biped", _run()),
    "humanoid_walk": ("humanoid", _humanoid_walk()),
    "humanoid_run": ("humanoid", _humanoid_run()),
    "humanoid_walk_run": ("humanoid", _humanoid_walk_run()),
}


# the initial state each preset is written for: the spec's q0 and v0 when it gives none (the model's neutral
# configuration stands its figures inside the floor). The hopper starts 0.2 m up; the walk stands on its feet
# (the stance sinks 5 mm into the spring floor) moving at 0.3 m/s; the run starts in flight at its commanded
# speed, the right leg reaching forward to land, the left behind.
INITIAL_STATES: dict[str, dict[str, dict[str, float]]] = {
    "raibert_hopper": {"q0": {"base_y": 0.8}},
    "simbicon_walk": {"q0": {"base_y": 0.975}, "v0": {"base_x": 0.3}},
    "biped_run": {"q0": {"base_y": 1.03, "hip_r": 0.1, "knee_r": -0.35, "ankle_r": 0.25, "hip_l": -0.3,
                         "knee_l": -0.6},
                  "v0": {"base_x": 1.5}},
    "humanoid_walk": {"q0": {"root_y": 0.965}, "v0": {"root_vx": 0.6}},
    "humanoid_walk_run": {"q0": {"root_y": 0.965}, "v0": {"root_vx": 0.6}},
    # in flight at the run's speed, the pelvis 1 m up, the right thigh 0.25 rad forward (knee -0.3) to land, the
    # left 0.3 rad back (knee -1): rotations about z as unit quaternions (cos, sin of the half angle)
    "humanoid_run": {"q0": {"root_y": 1.0, "hip_r_qw": math.cos(0.125), "hip_r_qz": math.sin(0.125), "knee_r": -0.3,
                            "hip_l_qw": math.cos(-0.15), "hip_l_qz": math.sin(-0.15), "knee_l": -1.0},
                     "v0": {"root_vx": 3.0}},
}


def preset(name: str) -> dict[str, Any]:
    """A copy of the named graph's data."""
    if name not in PRESETS:
        raise ValueError(f"there is no graph preset named {name!r}; known: {', '.join(PRESETS)}")
    return copy.deepcopy(PRESETS[name][1])
