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
"""

from __future__ import annotations

import copy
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


PRESETS: dict[str, tuple[str, dict[str, Any]]] = {  # name: (the model it is written for, the graph)
    "raibert_hopper": ("raibert_hopper", _HOPPER),
    "simbicon_walk": ("biped", _simbicon()),
}


def preset(name: str) -> dict[str, Any]:
    """A copy of the named graph's data."""
    if name not in PRESETS:
        raise ValueError(f"there is no graph preset named {name!r}; known: {', '.join(PRESETS)}")
    return copy.deepcopy(PRESETS[name][1])
