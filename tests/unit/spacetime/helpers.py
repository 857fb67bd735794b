"""Problems shared by the spacetime tests."""

from physanim.models.schema import Model
from physanim.spacetime.problem import Problem


def particle_model(mass: float, gravity: float) -> Model:
    """The seed's particle as a model: one body on a prismatic joint along x, gravity along x, a force on it."""
    return Model.model_validate({
        "name": "particle", "planar": True, "gravity": [gravity, 0.0, 0.0],
        "bodies": [{"name": "particle", "joint": {"name": "x", "type": "prismatic", "axis": [1, 0, 0]}, "mass": mass}],
        "actuators": [{"name": "f", "joint": "x"}]})


def particle_problem(*, mass: float, start: float, end: float, duration: float, steps: int, gravity: float,
                     rest: bool) -> Problem:
    """From `start` to `end` in `duration` with `steps` samples (steps - 1 intervals), as lazily as possible."""
    at_rest = {"v": {"x": 0.0}} if rest else {}
    return Problem.model_validate({
        "model": particle_model(mass, gravity).model_dump(),
        "phases": [{"name": "move", "steps": steps - 1, "duration": duration}],
        "constraints": [{"type": "pose", "name": "A", "at": "start", "q": {"x": start}, **at_rest},
                        {"type": "pose", "name": "B", "at": "end", "q": {"x": end}, **at_rest}],
        "objectives": [{"type": "torque_squared"}]})
