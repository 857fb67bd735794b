"""Task kinds: each module holds its spec schema and `solve(spec, report, should_stop) -> Motion`.

`TaskSpec` is the discriminated union of all specs (on `kind`); `solve` dispatches on it.
"""

from collections.abc import Callable
from typing import Annotated, Any

from pydantic import Field, TypeAdapter

from physanim.motion import Motion
from physanim.progress import ReportFn, StopFn, never_stop, no_report
from physanim.tasks import particle

SOLVERS: dict[str, Callable[..., Motion]] = {
    "particle": particle.solve,
}

TaskSpec = Annotated[particle.ParticleSpec, Field(discriminator="kind")]
task_spec_adapter: TypeAdapter[Any] = TypeAdapter(TaskSpec)


def parse_spec(data: Any) -> Any:
    """Validate a spec given as plain data (dict) into its task's spec model."""
    return task_spec_adapter.validate_python(data)


def solve(spec: Any, *, report: ReportFn = no_report, should_stop: StopFn = never_stop) -> Motion:
    return SOLVERS[spec.kind](spec, report=report, should_stop=should_stop)
