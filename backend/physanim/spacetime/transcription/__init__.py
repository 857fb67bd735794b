"""Transcriptions of a declared spacetime problem into an NLP, selectable by name.

- `finite_differences`: the seed's scheme, samples of q at the knots (finite_differences.py);
- `hermite_simpson`: collocation with q, v, a at knots and midpoints (hermite_simpson.py);
- `bspline`: control points of cubic B-splines, phase by phase (bspline.py, splines.py).

All write the equations of motion, contact and declared constraints over nodes (assemble.py),
so they differ only in how q, v and a at a node follow from the variables.
"""

from collections.abc import Callable
from typing import Literal

from physanim.spacetime.problem import Problem
from physanim.spacetime.transcription import bspline, finite_differences, hermite_simpson
from physanim.spacetime.transcription.base import Transcribed
from physanim.spacetime.transcription.guess import Guess, default_guess
from physanim.spacetime.transcription.splines import Knots, SplineLayout, default_control_points

TranscriptionName = Literal["finite_differences", "hermite_simpson", "bspline"]

TRANSCRIPTIONS: dict[str, Callable[..., Transcribed]] = {
    "finite_differences": finite_differences.transcribe,
    "hermite_simpson": hermite_simpson.transcribe,
    "bspline": bspline.transcribe,
}


def default_layout(problem: Problem, control_points: list[int] | None = None) -> SplineLayout:
    """Knots on collocation nodes, as uniform as they allow, per phase: the given control points, else a
    span per collocation interval."""
    counts = control_points or [default_control_points(p.steps) for p in problem.phases]
    return SplineLayout.on_nodes(counts, [p.steps for p in problem.phases])


def structure_key(problem: Problem, method: TranscriptionName, layout: SplineLayout | None = None) -> str:
    """The key of this problem's NLP under `method` (a spline layout is structure too)."""
    if method != "bspline":
        return problem.structure_key(method)
    return problem.structure_key(f"bspline {(layout or default_layout(problem)).key()}")


def transcribe(problem: Problem, method: TranscriptionName, layout: SplineLayout | None = None) -> Transcribed:
    """The NLP of this problem's structure under `method` (values come per solve, as parameters and bounds)."""
    key = structure_key(problem, method, layout)
    if method == "bspline":
        return bspline.transcribe(problem, key, layout or default_layout(problem))
    return TRANSCRIPTIONS[method](problem, key)


__all__ = ["TRANSCRIPTIONS", "Guess", "Knots", "SplineLayout", "Transcribed", "TranscriptionName", "default_guess",
           "default_layout", "structure_key", "transcribe"]
