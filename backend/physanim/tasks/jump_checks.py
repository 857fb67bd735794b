"""Validity figures of a jump: how well it lands, and whether its own torques reproduce it.

- `landing_error_m`: the optimized base at touchdown against the target (the constraint);
- `resimulated_flight_landing_error_m`: the last flight re-simulated with `dynamics.simulate` on a
  10x finer step, without contact, from the optimized take-off state, under the optimized
  torques: the base's distance from the target at the optimized touchdown time. Only gravity and
  the torques act in flight, so this tests the transcription's dynamics and nothing else;
- `resimulated_flight_base_error_m`: the same replay's base against the optimized base (x, y);
- `resimulated_motion_end_error_m`: the whole motion re-simulated from its start, stance phases
  on the model's spring-damper ground (smoothed Coulomb friction, no static friction): the base's
  final distance from the target. Open-loop torques on a compliant floor drift, so this is large;
  it is reported, not asserted;
- `com_dip_before_takeoff_m`: how far the centre of mass sinks below its start height before
  take-off (anticipation).
"""

from __future__ import annotations

import numpy as np

from physanim.spacetime.solve import Solution
from physanim.spacetime.terms import model_terms
from physanim.spacetime.validity import resimulate, resimulate_phase


def com_heights(solution: Solution) -> np.ndarray:
    terms = model_terms(solution.problem.model)
    return np.asarray(terms.com.map(solution.t.size)(solution.q.T, solution.v.T)[0])[1]


def jump_validity(solution: Solution, target_x: float) -> dict[str, float]:
    names = [p.name for p in solution.problem.phases]
    landing = names.index("landing")
    i_land = int(np.flatnonzero(solution.phase == landing)[0])
    figures = {"landing_error_m": abs(float(solution.q[i_land, 0]) - target_x)}
    try:
        flight, q_end = resimulate_phase(solution, landing - 1)
        figures["resimulated_flight_landing_error_m"] = abs(float(flight.q[-1, 0]) - target_x)
        figures["resimulated_flight_base_error_m"] = float(np.linalg.norm(flight.q[-1, :2] - q_end[:2]))
        whole = resimulate(solution)
        figures["resimulated_motion_end_error_m"] = abs(float(whole.q[-1, 0]) - target_x)
    except (ValueError, RuntimeError):  # a failed solve's last iterate may not be simulable; say nothing
        pass
    heights = com_heights(solution)
    before = solution.phase == 0
    figures["com_dip_before_takeoff_m"] = float(heights[0] - np.min(heights[before]))
    return figures
