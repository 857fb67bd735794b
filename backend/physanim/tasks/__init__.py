"""Task kinds: one module per kind, each with `Spec` (its pydantic schema, with a `kind` literal)
and `solve(spec, *, report, should_stop, warm_start) -> Motion`; optionally `prepare(spec)`,
which builds what a solve of that structure needs (a solver), so an engine can do it once in a
long-lived process and fork solves from there.

`TaskSpec` is the discriminated union of all specs on `kind`.
"""

from collections.abc import Callable
from types import ModuleType
from typing import Annotated, Any, Union

from pydantic import Field, TypeAdapter

from physanim.motion import Motion
from physanim.progress import ReportFn, StopFn, never_stop, no_report
from physanim.tasks import (
    control_graph,
    hybrid,
    inverse,
    jump,
    locomotion,
    particle,
    simulate,
    spacetime,
    tracking,
    tune,
)

# kind -> task module. Register a new kind here: one import above, one line below.
TASKS: dict[str, ModuleType] = {
    "particle": particle,
    "simulate": simulate, "inverse": inverse, "hybrid": hybrid,
    "tracking": tracking, "tune": tune, "locomotion": locomotion,
    "control_graph": control_graph,
    "spacetime": spacetime, "jump": jump,
}

TaskSpec = Annotated[Union[tuple(m.Spec for m in TASKS.values())], Field(discriminator="kind")]  # noqa: UP007
task_spec_adapter: TypeAdapter[Any] = TypeAdapter(TaskSpec)


def parse_spec(data: Any) -> Any:
    """Validate a spec given as plain data (dict) into its task's spec model."""
    return task_spec_adapter.validate_python(data)


def resolve(spec: Any, motion_of: Callable[[str], dict[str, Any] | None]) -> Any:
    """The spec with what it names by job id filled in from those jobs' Motions (motion_of(id) -> Motion
    dict or None), for the kinds that take such references; raises the kind's error naming the field."""
    hook = getattr(TASKS[spec.kind], "resolve", None)
    return spec if hook is None else hook(spec, motion_of)


def prepare(spec: Any) -> None:
    """Build (and cache in this process) what solving this spec's structure needs."""
    hook = getattr(TASKS[spec.kind], "prepare", None)
    if hook is not None:
        hook(spec)


def solve(spec: Any, *, report: ReportFn = no_report, should_stop: StopFn = never_stop,
          warm_start: dict[str, Any] | None = None) -> Motion:
    """Solve a spec. `warm_start` is the `solver_state` of an earlier Motion, when the spec names one."""
    return TASKS[spec.kind].solve(spec, report=report, should_stop=should_stop, warm_start=warm_start)
