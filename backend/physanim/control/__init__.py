"""Controllers as declared systems, closed-loop simulation, tuning, and reusable skills.

controller (declaration, cascade), library (PD servo, computed torque, linear feedback,
oscillator), paths (keyframed targets), plant (merged models and force terms: drag, springs,
separation), closed_loop (the compiled closed-loop step and its rollout), objectives, tuning
(CMA-ES), pool (rollouts in worker processes), creatures (the swimmer and its gait), skills
(move_forward / turn tables), recording (rollout -> Motion).
"""

from physanim.control.closed_loop import ClosedLoop, LoopBuilder, Signals, ToActuators, ToDofs
from physanim.control.controller import Controller, Parameter, cascade, declare
from physanim.control.library import computed_torque, linear_feedback, oscillator, pd_servo
from physanim.control.paths import Keyframe, KeyframedPath
from physanim.control.plant import Plant, PointSpring, ResistiveDrag, Separation, merge_models

__all__ = [
    "ClosedLoop",
    "Controller",
    "Keyframe",
    "KeyframedPath",
    "LoopBuilder",
    "Parameter",
    "Plant",
    "PointSpring",
    "ResistiveDrag",
    "Separation",
    "Signals",
    "ToActuators",
    "ToDofs",
    "cascade",
    "computed_torque",
    "declare",
    "linear_feedback",
    "merge_models",
    "oscillator",
    "pd_servo",
]
