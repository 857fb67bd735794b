"""The task protocol: what every kind of task is and provides, and what every spec shares.

A kind is a `TaskKind`: its name, its spec model (pydantic, with a `kind` literal), and functions:
- `solve(spec, *, report, should_stop, warm_start) -> Solved`: the Motion, and the typed state a
  later job of the same structure may start from (kept by the job store beside the result, never
  inside the Motion);
- `prepare(spec)` (optional): build what a solve of that structure needs (a solver, a compiled
  rollout) in this process, so an engine can do it once in a long-lived process and fork solves
  from there;
- `resolve(spec, lookup) -> spec` (optional): at submission, copy into the spec what it names by job
  id (a motion to track, a skill table), or raise SpecReferenceError naming the field;
- `warm_start`: the model of the state its solves keep for warm starts (None: they keep none);
- `interactive(spec) -> bool` (optional): whether a job of this spec is surely short (seconds, no
  compilation), so by default it is queued as an interactive job (jobs/scheduling.py); None: batch.
A task module is thin: spec -> domain calls -> Motion. It imports no casadi.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Generic, TypeVar

from pydantic import BaseModel, ConfigDict

from physanim.limits import DurationLimit, StepsLimit, dt_within_step_limit, step_count
from physanim.motion import Motion

__all__ = ["DurationLimit", "Reference", "Solved", "SpecBase", "SpecReferenceError", "StepsLimit", "TaskKind",
           "dt_within_step_limit", "step_count", "with_examples"]


def _kind_first(schema: dict[str, Any]) -> None:
    """A spec's JSON schema lists `kind` first, as a person reads a spec (specs that extend a domain
    declaration add their `kind` after its fields)."""
    properties = schema.get("properties", {})
    if "kind" in properties:
        schema["properties"] = {"kind": properties["kind"], **{k: v for k, v in properties.items() if k != "kind"}}
    if "kind" in schema.get("required", []):
        schema["required"] = ["kind", *(r for r in schema["required"] if r != "kind")]


class SpecBase(BaseModel):
    """Every task spec: strict about unknown fields and about NaN or infinite numbers."""

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False, json_schema_extra=_kind_first)


def with_examples(*examples: dict[str, Any]) -> ConfigDict:
    """A spec's config with schema examples: the studio opens a kind on its first (a spec the server accepts
    as it is)."""

    def extra(schema: dict[str, Any]) -> None:
        schema["examples"] = list(examples)
        _kind_first(schema)

    return ConfigDict(json_schema_extra=extra)


class SpecReferenceError(ValueError):
    """A spec names something by id (another job) that cannot be used; `loc` is the field that names it."""

    def __init__(self, loc: tuple[str | int, ...], message: str):
        super().__init__(message)
        self.loc = loc


@dataclass(frozen=True)
class Reference:
    """What a spec may read of another, finished job: its Motion (parsed JSON)."""

    kind: str
    motion: dict[str, Any]


Lookup = Callable[[str], Reference | None]


@dataclass
class Solved:
    """A solve's result: the Motion, and the typed state later solves of the same structure start from."""

    motion: Motion
    warm_start: BaseModel | None = None


S = TypeVar("S", bound=SpecBase)


@dataclass(frozen=True)
class TaskKind(Generic[S]):
    name: str
    spec: type[S]
    solve: Callable[..., Solved]
    prepare: Callable[[S], None] | None = None
    resolve: Callable[[S, Lookup], S] | None = None
    warm_start: type[BaseModel] | None = None
    interactive: Callable[[S], bool] | None = None
