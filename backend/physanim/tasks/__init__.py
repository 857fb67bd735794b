"""Task kinds: one module per kind, each ending with `KIND = TaskKind(...)` (base.py says what a kind
provides). A new kind is one module and one entry in KINDS below.

`TaskSpec` is the discriminated union of all specs on `kind`.
"""

from collections.abc import Callable, Iterator
from typing import Annotated, Any, Literal, Union

from pydantic import BaseModel, Field, TypeAdapter, ValidationError

from physanim.control.creatures import CREATURES
from physanim.models.library import list_models, load_model, stored_model
from physanim.models.schema import Model
from physanim.motion.checks import judge
from physanim.progress import ReportFn, StopFn, never_stop, no_report
from physanim.tasks import (
    control_graph,
    fish,
    fish_behaviour,
    hybrid,
    inverse,
    jump,
    locomotion,
    particle,
    san,
    simulate,
    spacetime,
    tracking,
    transition,
    tune,
)
from physanim.tasks.base import Lookup, Reference, Solved, SpecReferenceError, TaskKind

KINDS: dict[str, TaskKind] = {k.name: k for k in (
    particle.KIND,
    simulate.KIND, inverse.KIND, hybrid.KIND,
    tracking.KIND, tune.KIND, locomotion.KIND,
    control_graph.KIND, san.KIND, fish.KIND, fish_behaviour.KIND,
    spacetime.KIND, jump.KIND, transition.KIND,
)}

TaskSpec = Annotated[Union[tuple(k.spec for k in KINDS.values())], Field(discriminator="kind")]  # noqa: UP007
task_spec_adapter: TypeAdapter[Any] = TypeAdapter(TaskSpec)

__all__ = ["KINDS", "Lookup", "Reference", "Solved", "SpecReferenceError", "TaskKind", "TaskSpec", "model_of",
           "parse_spec", "prepare", "resolve", "solve", "warm_start_of"]


def parse_spec(data: Any) -> Any:
    """Validate a spec given as plain data (dict) into its task's spec model. A true or false where the spec takes
    a number, and a number or string where it takes a true or false, are refused at their field (pydantic's lax
    mode would read true as 1, and 0 or "yes" as a boolean; the contract says number, or boolean)."""
    spec = task_spec_adapter.validate_python(data)
    wrong = list(_lax_booleans(data, spec.model_dump(mode="python"), ()))
    if wrong:
        raise ValidationError.from_exception_data("spec", [
            {"type": kind, "loc": (spec.kind, *path), "input": value} for path, value, kind in wrong])
    return spec


def _lax_booleans(raw: Any, parsed: Any, path: tuple[str | int, ...]) -> Iterator[tuple[tuple, Any, str]]:
    """Where the raw data holds a bool and the parsed spec, at the same path, a number (float_type), or the raw
    data holds anything else and the parsed spec a bool (bool_type)."""
    if isinstance(raw, bool):
        if isinstance(parsed, int | float) and not isinstance(parsed, bool):
            yield path, raw, "float_type"
    elif isinstance(parsed, bool):
        yield path, raw, "bool_type"
    elif isinstance(raw, dict) and isinstance(parsed, dict):
        for k, v in raw.items():
            if k in parsed:
                yield from _lax_booleans(v, parsed[k], (*path, k))
    elif isinstance(raw, list) and isinstance(parsed, list | tuple) and len(raw) == len(parsed):
        for i, (v, w) in enumerate(zip(raw, parsed, strict=True)):
            yield from _lax_booleans(v, w, (*path, i))


def model_of(spec: Any) -> Model | None:
    """The articulated model a spec gives: its `the_model()`, a `model` field that is a Model or a built-in's
    name, or its creature's model; None for a task without one (a particle, a mass-spring fish, a tracking
    scene of several objects)."""
    if hasattr(spec, "the_model"):
        return spec.the_model()
    creature = getattr(spec, "creature", None)
    if isinstance(getattr(creature, "model", None), Model):  # a sensor-actuator network's creature
        return creature.model
    if isinstance(creature, str) and creature in CREATURES:  # a gait creature of control/creatures.py
        return CREATURES[creature].load()
    model = getattr(spec, "model", None)
    if isinstance(model, str):  # a spec that keeps its model's name (spacetime): a built-in or a stored one
        return load_model(model) if model in list_models() else stored_model(model)
    return model if isinstance(model, Model) else None


def resolve(spec: Any, lookup: Lookup) -> Any:
    """At submission: the spec with what it names by job id filled in from those jobs (lookup(id) -> Reference
    or None); raises SpecReferenceError naming the field."""
    hook = KINDS[spec.kind].resolve
    return spec if hook is None else hook(spec, lookup)


def default_priority(spec: Any) -> Literal["interactive", "batch"]:
    """The priority class a job of this spec gets when its client names none: interactive where its kind says
    the spec is surely short, batch otherwise."""
    hook = KINDS[spec.kind].interactive
    return "interactive" if hook is not None and hook(spec) else "batch"


def prepare(spec: Any) -> None:
    """Build (and keep in this process) what solving this spec's structure needs."""
    hook = KINDS[spec.kind].prepare
    if hook is not None:
        hook(spec)


def warm_start_of(spec: Any, kind: str, text: str | None) -> BaseModel | None:
    """The warm-start state a job of `kind` kept (JSON text), read for this spec; None when the spec's kind
    keeps none, the job is of another kind, or it kept nothing."""
    model: Callable[..., Any] | None = KINDS[spec.kind].warm_start
    if model is None or text is None or kind != spec.kind:
        return None
    return model.model_validate_json(text)  # type: ignore[attr-defined]


def solve(spec: Any, *, report: ReportFn = no_report, should_stop: StopFn = never_stop,
          warm_start: BaseModel | None = None) -> Solved:
    """Solve a spec: its Motion, and the warm-start state a later job of the same structure may start from.

    Every kind's Motion passes here (jobs and the CLI alike), so its validity figures are judged here once."""
    solved = KINDS[spec.kind].solve(spec, report=report, should_stop=should_stop, warm_start=warm_start)
    solved.motion.checks = judge(solved.motion.validity)
    return solved
