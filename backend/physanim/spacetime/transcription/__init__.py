"""Transcriptions of a declared spacetime problem into an NLP, selectable by name.

- `finite_differences`: the seed's scheme, samples of q at the knots (finite_differences.py);
- `hermite_simpson`: collocation with q, v, a at knots and midpoints (hermite_simpson.py).

Both write the equations of motion, contact and declared constraints over nodes (assemble.py),
so they differ only in how q, v and a at a node follow from the variables.
"""

from collections.abc import Callable
from typing import Literal

from physanim.spacetime.problem import Problem
from physanim.spacetime.transcription import finite_differences, hermite_simpson
from physanim.spacetime.transcription.base import Transcribed
from physanim.spacetime.transcription.guess import Guess, default_guess

TranscriptionName = Literal["finite_differences", "hermite_simpson"]

TRANSCRIPTIONS: dict[str, Callable[[Problem, str], Transcribed]] = {
    "finite_differences": finite_differences.transcribe,
    "hermite_simpson": hermite_simpson.transcribe,
}


def transcribe(problem: Problem, method: TranscriptionName) -> Transcribed:
    """The NLP of this problem's structure under `method` (values come per solve, as parameters and bounds)."""
    return TRANSCRIPTIONS[method](problem, problem.structure_key(method))


__all__ = ["TRANSCRIPTIONS", "Guess", "Transcribed", "TranscriptionName", "default_guess", "transcribe"]
