"""Finite differences and Hermite-Simpson converge to the same motion as the grid is refined.

A pendulum swung from hanging at rest to 2 rad at rest in 1.5 s with the least squared torque:
the seed's one-sided velocities at the ends make finite differences first-order accurate, so
their distance to (fourth-order) Hermite-Simpson halves with each halving of the step.
"""

import numpy as np
import pytest

from physanim.models.library import load_model
from physanim.spacetime import solve as engine
from physanim.spacetime.problem import Problem


def swing(steps: int) -> Problem:
    return Problem.model_validate({
        "model": load_model("pendulum").model_dump(),
        "phases": [{"name": "swing", "steps": steps, "duration": 1.5}],
        "constraints": [{"type": "pose", "at": "start", "q": {"hinge": 0.0}, "v": {"hinge": 0.0}},
                        {"type": "pose", "at": "end", "q": {"hinge": 2.0}, "v": {"hinge": 0.0}}]})


def test_the_two_transcriptions_agree_better_and_better() -> None:
    times = np.linspace(0.0, 1.5, 13)
    gaps, objectives = [], []
    for steps in (10, 20, 40, 80):
        fd = engine.solve(swing(steps), transcription="finite_differences")
        hs = engine.solve(swing(steps), transcription="hermite_simpson")
        assert fd.result.status == hs.result.status == "succeeded"
        q_fd, q_hs = np.interp(times, fd.t, fd.q[:, 0]), np.interp(times, hs.t, hs.q[:, 0])
        gaps.append(float(np.max(np.abs(q_fd - q_hs))))
        objectives.append((fd.result.objective, hs.result.objective))
    ratios = np.array(gaps[:-1]) / np.array(gaps[1:])
    assert np.all(ratios > 1.7), (gaps, ratios)  # first order: about 2 per halving
    assert gaps[-1] < 0.06
    # Hermite-Simpson has converged already; finite differences approach its optimum
    assert objectives[-1][1] == pytest.approx(objectives[-2][1], rel=1e-5)
    fd_errors = [abs(f - objectives[-1][1]) for f, _ in objectives]
    assert fd_errors == sorted(fd_errors, reverse=True)
