"""From the solver's own report to a job's final status and error: never "the function returned"."""

from typing import Any

from physanim.motion import Motion


def job_outcome(motion: Motion) -> tuple[str, dict[str, Any] | None]:
    """The job status and error for a finished solve, read off the Motion's solver report."""
    report = motion.solver
    violated = [v.model_dump() for v in motion.violated_constraints]
    if report.status == "succeeded":
        return "succeeded", None
    if report.status == "cancelled":
        return "cancelled", {"code": "cancelled", "message": f"cancelled after {report.iterations} iterations",
                             "details": None}
    if report.status == "infeasible":
        worst = motion.violated_constraints[0] if motion.violated_constraints else None
        where = "" if worst is None else (
            f"; worst: {worst.name}" + ("" if worst.time is None else f" at t = {worst.time:.4g} s")
            + f" by {worst.size:.3g}")
        return "infeasible", {
            "code": "infeasible",
            "message": f"the problem is infeasible ({report.return_status}): "
                       f"{len(violated)} constraints violated{where}",
            "details": {"violated_constraints": violated, "return_status": report.return_status}}
    if report.status == "iteration_limit":
        return "failed", {
            "code": "iteration_limit",
            "message": f"the solver stopped on its iteration limit after {report.iterations} iterations "
                       f"(constraint violation {report.constraint_violation:.3g})",
            "details": {"violated_constraints": violated, "return_status": report.return_status}}
    return "failed", {"code": "solver_failed", "message": f"the solver ended with {report.return_status}",
                      "details": {"violated_constraints": violated, "return_status": report.return_status}}
