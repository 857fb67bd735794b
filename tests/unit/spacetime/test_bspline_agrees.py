"""The control-point transcription against Hermite-Simpson on the Luxo jump and the acrobot.

Its torques are linear between collocation nodes (Hermite-Simpson's quadratic through knot,
midpoint and knot), so its cost converges as h^2 from below: at 40 steps the jump costs 1.8
against Hermite-Simpson's 3.0, at 240 steps 5.16 against 5.39 (bench/spacetime_bspline_bench.py
prints the whole ladder). Hermite-Simpson has converged to 1 % by 120 steps; the spline at 240
steps meets it within 5 % with under a third of the variables Hermite-Simpson needs at 240.
"""

import json
from pathlib import Path

import numpy as np
import pytest

from physanim import tasks
from physanim.spacetime import solve as engine
from physanim.spacetime.luxo import LuxoJump, solve_jump
from physanim.spacetime.transcription import transcribe

EXAMPLES = Path(__file__).resolve().parents[3] / "examples"


def test_the_luxo_jump_agrees_with_hermite_simpson_with_a_third_of_the_variables() -> None:
    spline, spline_motion = solve_jump(LuxoJump(transcription="bspline", steps=240))
    reference, reference_motion = solve_jump(LuxoJump(transcription="hermite_simpson", steps=120))
    assert spline.result.status == reference.result.status == "succeeded"
    assert spline.result.objective == pytest.approx(reference.result.objective, rel=0.05)
    hermite_simpson_240 = transcribe(spline.problem, "hermite_simpson").nlp.x.numel()
    assert spline.result.x.size <= hermite_simpson_240 / 3
    for solution, motion in ((spline, spline_motion), (reference, reference_motion)):
        landing = solution.q[np.flatnonzero(solution.phase == 2)[0], 0]
        assert landing == pytest.approx(0.3, abs=1e-6)  # the same landing: on the target
        assert motion.validity["resimulated_flight_landing_error_m"] < 0.01  # and the flight is physical
    # takeoff as late as the lamp can: the same crouch depth within a centimetre
    assert spline_motion.validity["com_dip_before_takeoff_m"] == pytest.approx(
        reference_motion.validity["com_dip_before_takeoff_m"], abs=0.01)


@pytest.mark.parametrize("transcription", ["finite_differences", "hermite_simpson", "bspline"])
def test_the_acrobot_swings_up_through_every_transcription(transcription: str) -> None:
    spec = tasks.parse_spec({**json.loads((EXAMPLES / "spacetime_acrobot.json").read_text()),
                             "transcription": transcription})
    solution = engine.solve(spec.problem(), transcription=transcription, max_iterations=spec.max_iterations)
    assert solution.result.status == "succeeded"
    np.testing.assert_allclose(solution.q[-1], [np.pi, 0.0], atol=1e-6)  # upright
    if transcription != "finite_differences":  # whose end velocity is a difference with a ghost knot
        np.testing.assert_allclose(solution.v[-1], [0.0, 0.0], atol=1e-6)
    (motor,) = spec.problem().model.actuators
    assert np.all(solution.u >= motor.lower - 1e-6) and np.all(solution.u <= motor.upper + 1e-6)
