"""What the articulated-figure tasks (simulate, inverse, hybrid) share: a model by name or inline,
signals given as samples, states named by coordinate, and the Motion they all return.

Conventions (docs/dynamics.md): q and v follow the model's coordinate and velocity names
(`Model.coordinate_names()`, `Model.velocity_names()`); a contact force is the ground's force on
a contact point in the world frame (y up), reported as the series `contact:<point>:normal` (y),
`contact:<point>:tangent_x` and, for 3D figures, `contact:<point>:tangent_z`.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Annotated, Any

import numpy as np
from pydantic import BeforeValidator, Field, PlainSerializer, ValidationInfo, field_validator

from physanim import dynamics as D
from physanim.models import Model, list_models, load_model
from physanim.motion import BodyTrack, Motion, SolverReport
from physanim.settings import get_settings
from physanim.tasks.base import SpecBase

MAX_RECORDED_SAMPLES = 2001  # what a Motion carries by default: enough to play and plot, small enough to send


def _resolve_model(value: Any) -> Any:
    """A built-in model's name becomes that model; anything else is validated as an inline Model."""
    if isinstance(value, str):
        known = list_models()
        if value not in known:
            raise ValueError(f"there is no built-in model named {value!r}; known models: {', '.join(known)} "
                             "(or give a whole model inline)")
        return load_model(value)
    return value


def _model_as_given(model: Model) -> Any:
    """A built-in model left as it is serializes back to its name, so stored specs stay short."""
    if model.name in list_models() and model == load_model(model.name):
        return model.name
    return model.model_dump(mode="json")


ModelRef = Annotated[
    Model,
    BeforeValidator(_resolve_model, json_schema_input_type=str | Model),
    PlainSerializer(_model_as_given, return_type=str | dict),
]


class Samples(SpecBase):
    """A signal given as samples: `times` and one value per time for each name, interpolated piecewise
    linearly in between and held at the first and last values outside."""

    times: list[float] = Field(min_length=1, description="sample times (s), strictly increasing")
    values: dict[str, list[float]] = Field(default_factory=dict, description="name -> one value per sample time")

    @field_validator("times")
    @classmethod
    def _increasing(cls, times: list[float]) -> list[float]:
        limit = get_settings().max_steps
        if len(times) > limit:
            raise ValueError(f"at most {limit} samples are allowed on this server, got {len(times)}")
        if any(b <= a for a, b in zip(times, times[1:], strict=False)):
            raise ValueError("sample times must be strictly increasing (s)")
        return times

    @field_validator("values")
    @classmethod
    def _one_per_time(cls, values: dict[str, list[float]], info: Any) -> dict[str, list[float]]:
        times = info.data.get("times")
        if times is not None:
            for name, series in values.items():
                if len(series) != len(times):
                    raise ValueError(f"{name!r} has {len(series)} values for {len(times)} sample times")
        return values

    def at(self, names: Sequence[str], t: np.ndarray) -> np.ndarray:
        """(len(t), len(names)): each named signal at the times t; a name without samples is zero."""
        out = np.zeros((len(t), len(names)))
        for k, name in enumerate(names):
            if name in self.values:
                out[:, k] = np.interp(t, self.times, self.values[name])
        return out


def check_names(given: Mapping[str, Any] | None, known: Sequence[str], what: str) -> None:
    """Raise a ValueError (a 422 on the calling field) for names the model does not have."""
    unknown = [n for n in (given or {}) if n not in known]
    if unknown:
        raise ValueError(f"{', '.join(map(repr, unknown))} {'is' if len(unknown) == 1 else 'are'} not "
                         f"{what} of this model; known: {', '.join(known)}")


def check_vector(value: Mapping[str, float] | Sequence[float] | None, known: Sequence[str], what: str) -> None:
    """A state given by name must use known names; given as an array, it needs one entry per name."""
    if value is None:
        return
    if isinstance(value, Mapping):
        check_names(value, known, what)
    elif len(value) != len(known):
        raise ValueError(f"give {len(known)} values ({', '.join(known)}), or a mapping from name to value; "
                         f"got {len(value)}")


def checked_initial_state(value: Mapping[str, float] | Sequence[float] | None,
                          info: ValidationInfo) -> Mapping[str, float] | Sequence[float] | None:
    """A field validator for a spec's `q0` and `v0` (after its `model`): names the model knows,
    coordinates for q0 and velocities for v0, and a q0 that makes a configuration (no zero quaternion).

    Use: `_initial_state = field_validator("q0", "v0")(checked_initial_state)`."""
    if (model := info.data.get("model")) is not None:
        if info.field_name == "q0":
            check_vector(value, model.coordinate_names(), "a coordinate")
            configuration(model, value)
        else:
            check_vector(value, model.velocity_names(), "a velocity")
    return value


def configuration(model: Model, value: Mapping[str, float] | Sequence[float] | None) -> np.ndarray:
    """q from a mapping (coordinates not named stay at the neutral configuration) or an array; unit quaternions."""
    q = D.neutral_configuration(model)
    if isinstance(value, Mapping):
        names = model.coordinate_names()
        for name, x in value.items():
            q[names.index(name)] = x
    elif value is not None:
        q = np.asarray(value, dtype=float)
    return normalize_quaternions(model, q)


def normalize_quaternions(model: Model, q: np.ndarray) -> np.ndarray:
    """q (one state or a batch) with each quaternion scaled to unit length."""
    q = np.array(q, dtype=float)
    for i in D.articulation(model).quaternion_slices():
        norm = np.linalg.norm(q[..., i:i + 4], axis=-1, keepdims=True)
        if np.any(norm < 1e-9):
            raise ValueError(f"the quaternion {model.coordinate_names()[i][:-3]} has zero length")
        q[..., i:i + 4] /= norm
    return q


def velocity(model: Model, value: Mapping[str, float] | Sequence[float] | None) -> np.ndarray:
    """v from a mapping (velocities not named are zero) or an array."""
    v = np.zeros(model.nv)
    if isinstance(value, Mapping):
        names = model.velocity_names()
        for name, x in value.items():
            v[names.index(name)] = x
    elif value is not None:
        v = np.asarray(value, dtype=float)
    return v


def recorded(n_steps: int, every: int | None) -> np.ndarray:
    """Indices of the samples a Motion keeps out of n_steps + 1: every k-th, and always the last."""
    k = every or max(1, -(-n_steps // (MAX_RECORDED_SAMPLES - 1)))
    return np.unique(np.r_[np.arange(0, n_steps + 1, k), n_steps])


def floating_base_dofs(model: Model) -> list[int]:
    """Velocity indices of the DOFs of root planar and free joints: the ones no actuator can drive."""
    out, v = [], 0
    for b in model.bodies:
        if b.parent is None and b.joint.type in ("planar", "free"):
            out += list(range(v, v + b.joint.nv))
        v += b.joint.nv
    return out


def base_parts(model: Model) -> tuple[list[int], list[int]]:
    """The floating base's translational and rotational velocity indices (planar: x, y | theta; free: v | w)."""
    linear, angular, v = [], [], 0
    for b in model.bodies:
        if b.parent is None and b.joint.type in ("planar", "free"):
            split = 2 if b.joint.type == "planar" else 3
            linear += list(range(v, v + split))
            angular += list(range(v + split, v + b.joint.nv))
        v += b.joint.nv
    return linear, angular


def scalar_dofs(model: Model) -> dict[int, int]:
    """v index -> q index of every DOF whose coordinate is one number with q' = v (hinges, slides, planar x y theta)."""
    q_names = model.coordinate_names()
    return {k: q_names.index(n) for k, n in enumerate(model.velocity_names()) if n in q_names}


def step_report(name: str, status: str, steps: int, wall_time_s: float, message: str) -> SolverReport:
    """The solver report of a time-stepping computation: iterations are steps."""
    return SolverReport(name=name, status=status, return_status=message, iterations=steps, objective=None,
                        constraint_violation=None, wall_time_s=wall_time_s)


def articulated_motion(kind: str, model: Model, times: np.ndarray, q: np.ndarray, forces: Mapping[str, np.ndarray],
                       solver: SolverReport, validity: Mapping[str, float]) -> Motion:
    """The Motion of an articulated figure: coordinates by name, forces by name, world poses of every body."""
    poses = D.body_poses(model, q) if len(q) else {b.name: (np.zeros((0, 3)), np.zeros((0, 4))) for b in model.bodies}
    return Motion(
        kind=kind,
        times=np.asarray(times, dtype=float).tolist(),
        coordinates={name: q[:, k].tolist() for k, name in enumerate(model.coordinate_names())},
        forces={name: np.asarray(series, dtype=float).tolist() for name, series in forces.items()},
        bodies={name: BodyTrack(position=p.tolist(), quaternion=quat.tolist()) for name, (p, quat) in poses.items()},
        model=model.display(),
        solver=solver,
        validity={k: float(v) for k, v in validity.items()},
    )
