"""The `locomotion` task: a creature runs its learned skills, from a script or triggered by its sensors.

The swimmer (control/supervisor.py): the skills are the spec's own table, the table a `tune` job with
`skill` learned (`warm_start`: that job's id, copied into `skills` when the job is submitted), or the one
shipped for it. The legged creatures (control/graph/locomotion.py): Raibert's planar hopper and the planar
biped under their control graphs (`raibert_hopper`, `simbicon_walk`), each with its move_forward(v) the
shipped table of its graph's numbers (control/graph/skills.py); they go forward, rest (hop or step in
place) and seek a point on the floor.
"""

from __future__ import annotations

from typing import Any, Literal

from pydantic import Field, ValidationInfo, ValidatorFunctionWrapHandler, field_validator, model_validator

from physanim.control.creatures import Fluid, cached_gait_loop
from physanim.control.graph.locomotion import FloorSeek, check_commands, check_obstacles, run_legged
from physanim.control.graph.obstacles import Obstacle
from physanim.control.graph.scenario import rollout_of
from physanim.control.graph.skills import LEGGED, legged_scenario, shipped_table
from physanim.control.skills import SkillTable, builtin_skills
from physanim.control.supervisor import Command, Seek, check_velocities, run_supervised
from physanim.limits import DurationLimit
from physanim.progress import ReportFn, StopFn, never_stop, no_report
from physanim.tasks.base import Lookup, Solved, SpecBase, SpecReferenceError, TaskKind, with_examples


class LocomotionSpec(SpecBase):
    """A creature's skills sequenced by a script, or triggered by what it senses."""

    model_config = with_examples({"kind": "locomotion", "creature": "swimmer", "duration": 60.0,
                                  "seek": {"target": [-1.0, 1.5], "velocity": 0.15, "turn_when": 0.35,
                                           "arrive_radius": 0.15}})

    kind: Literal["locomotion"]
    creature: Literal["swimmer", "hopper", "biped"] = Field(
        default="swimmer", description="the swimmer (in water), Raibert's planar hopper or the planar biped (each "
                                       "under its control graph: raibert_hopper, simbicon_walk)")
    skills: SkillTable | None = Field(default=None, description="a learned skill table; default: the shipped one")
    warm_start: str | None = Field(default=None, max_length=64, description="id of a tune job whose skill table "
                                                                             "to use (a `tune` with `skill`)")
    script: list[Command] | None = Field(default=None, min_length=1, max_length=200)
    seek: Seek | FloorSeek | None = Field(default=None, description="the swimmer: a point in the plane to swim to; "
                                          "the hopper and the biped: a point on the floor (x) to go to and stop at")
    obstacles: list[Obstacle] = Field(default_factory=list, max_length=16, description="the hopper: boxes on the "
                                      "floor it sees ahead and leaps (a collision fails the run)")
    duration: DurationLimit = Field(default=30.0, gt=0.0, description="longest simulated time (s)")
    dt: float = Field(default=1e-3, ge=1e-4, le=1e-2, description="simulation step (s)")
    integrator: Literal["rk4", "euler"] = "rk4"
    decision_interval: float = Field(default=0.1, ge=0.01, le=5.0, description="supervisor period (s)")
    fluid: Fluid = Field(default_factory=Fluid)

    @field_validator("seek", mode="wrap")
    @classmethod
    def _seek_of_creature(cls, value: Any, handler: ValidatorFunctionWrapHandler,
                          info: ValidationInfo) -> Seek | FloorSeek | None:
        """The creature says which seek it is: validated as that one alone, so an error names its own field
        (seek.target.1), not a branch of the union."""
        form = FloorSeek if info.data.get("creature") in LEGGED else Seek
        if value is None or isinstance(value, form):
            return value
        return form.model_validate(value.model_dump() if isinstance(value, Seek | FloorSeek) else value)

    @field_validator("script", "seek")
    @classmethod
    def _learned(cls, value: list | Seek | FloorSeek | None, info: ValidationInfo) -> list | Seek | FloorSeek | None:
        """Velocities must lie in the range the skills were learned for (checked here when the table is known)."""
        if value is None:
            return value
        script = value if isinstance(value, list) else None
        if info.data.get("creature") in LEGGED:
            seek = value if isinstance(value, FloorSeek) else None
            check_commands(shipped_table(info.data["creature"]), script, seek)
            return value
        table = info.data.get("skills") or (None if info.data.get("warm_start") else
                                            builtin_skills(info.data.get("creature", "swimmer")))
        if table is not None:
            check_velocities(table, script or [], value if isinstance(value, Seek) else None)
        return value

    @model_validator(mode="after")
    def _legged_runs_its_table(self) -> LocomotionSpec:
        """A legged creature's table was calibrated with one step and integrator, and is the shipped one."""
        if self.creature not in LEGGED:
            return self
        if self.skills is not None or self.warm_start:
            raise ValueError(f"skills, warm_start: the {self.creature} runs its shipped table (a swimmer's skill "
                             "table does not drive it); leave them out")
        table = shipped_table(self.creature)
        if abs(self.dt - table.dt) > 1e-12 or self.integrator != table.integrator:
            raise ValueError(f"dt, integrator: the {self.creature}'s table was calibrated with dt = {table.dt} s and "
                             f"{table.integrator}; other steps {LEGGED[self.creature].goes.removesuffix('s')} at "
                             "other speeds")
        return self

    @model_validator(mode="after")
    def _obstacles_it_can_leap(self) -> LocomotionSpec:
        """Boxes only for a creature that leaps them, clear of its start and its target, not too tall."""
        if self.obstacles:
            check_obstacles(self.creature, self.obstacles, self.seek if isinstance(self.seek, FloorSeek) else None)
        return self

    @model_validator(mode="after")
    def _one_behaviour(self) -> LocomotionSpec:
        if self.script is not None and self.seek is not None:
            raise ValueError("give either `script` (commands over time) or `seek` (a target to swim to), not both")
        if self.script is None and self.seek is None:
            raise ValueError("give `script` (commands over time) or `seek` (a target to swim to): there is nothing "
                             "to do")
        return self


def resolve(spec: LocomotionSpec, lookup: Lookup) -> LocomotionSpec:
    """The skill table of the tune job `warm_start` names, copied into `skills` (the spec keeps what it ran)."""
    if spec.skills is not None or not spec.warm_start:
        return spec
    found = lookup(spec.warm_start)
    table = (found.motion.get("solver_state") or {}).get("skills") if found is not None else None
    if table is None:
        raise SpecReferenceError(("warm_start",), f"job {spec.warm_start!r} has no skill table (run a tune job with "
                                                  "`skill` first, and wait for it to finish)")
    # validated again as a whole: the learned velocities must cover the script's
    return LocomotionSpec.model_validate({**spec.model_dump(mode="json"), "skills": table})


def solve(spec: LocomotionSpec, *, report: ReportFn = no_report, should_stop: StopFn = never_stop,
          warm_start: Any = None) -> Solved:
    if spec.skills is None and spec.warm_start:
        raise ValueError(f"warm_start: the skill table of job {spec.warm_start} is copied in by the server when the "
                         "job is submitted (POST /api/jobs); without one, give `skills`")
    if spec.creature in LEGGED:
        return Solved(run_legged(spec, shipped_table(spec.creature), report=report, should_stop=should_stop))
    table = spec.skills or builtin_skills(spec.creature)
    if table is None:
        raise ValueError(f"no skill table is shipped for '{spec.creature}'; give `skills` or `warm_start`")
    return Solved(run_supervised(spec, table, report=report, should_stop=should_stop))


def prepare(spec: LocomotionSpec) -> None:
    if spec.creature in LEGGED:
        rollout_of(legged_scenario(spec.creature, spec.dt, spec.integrator))
    else:
        cached_gait_loop(spec.creature, spec.dt, spec.integrator)


KIND = TaskKind("locomotion", LocomotionSpec, solve, prepare=prepare, resolve=resolve)
