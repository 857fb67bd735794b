"""run_job on its own: how a job past its deadline ends, whatever the solver made of the stop; what a job
leaves for the warm start of the next."""

import json

from physanim import tasks
from physanim.jobs import runner
from physanim.jobs.store import JobStore

ITERATING = {"kind": "particle", "steps": 400, "duration": 2.0, "end": 2.0, "max_force": 2.1}


def claimed(store: JobStore, spec: dict) -> str:
    job = store.create(spec["kind"], spec)
    assert store.claim(job.id, "test")
    return job.id


def test_a_stop_at_the_deadline_is_a_timeout(store: JobStore) -> None:
    job_id = claimed(store, ITERATING)
    assert runner.run_job(store, job_id, lambda: False, timeout_s=1e-9) == "failed"
    job = store.get(job_id)
    assert job.error["code"] == "timeout"
    assert job.error["details"]["return_status"] == "User_Requested_Stop"


def solver_ending_with(return_status: str, monkeypatch) -> None:  # noqa: ANN001
    """Make the task's solve end as a failed solver would, with this IPOPT return status."""
    real_solve = tasks.solve

    def solve_then_fail(spec, **kw):  # noqa: ANN001, ANN202
        solved = real_solve(spec, **kw)
        solved.motion.solver.status, solved.motion.solver.return_status = "failed", return_status
        return solved

    monkeypatch.setattr(runner.tasks, "solve", solve_then_fail)


def test_a_solver_error_after_the_deadline_is_a_timeout(store: JobStore, monkeypatch) -> None:  # noqa: ANN001
    """RQ's hard time limit is a signal that raises in whatever Python runs next; IPOPT may then
    end with an error status of its own rather than User_Requested_Stop (seen once in CI)."""
    solver_ending_with("NonIpopt_Exception_Thrown", monkeypatch)
    job_id = claimed(store, ITERATING)
    assert runner.run_job(store, job_id, lambda: False, timeout_s=1e-9) == "failed"
    job = store.get(job_id)
    assert job.error["code"] == "timeout", job.error
    assert job.error["details"]["return_status"] == "NonIpopt_Exception_Thrown"
    assert "NonIpopt_Exception_Thrown" in job.error["message"]


def test_a_solver_error_before_the_deadline_stays_a_solver_failure(store: JobStore, monkeypatch) -> None:  # noqa: ANN001
    solver_ending_with("Restoration_Failed", monkeypatch)
    job_id = claimed(store, ITERATING)
    assert runner.run_job(store, job_id, lambda: False, timeout_s=600) == "failed"
    assert store.get(job_id).error["code"] == "solver_failed"


def test_an_infeasible_problem_stays_infeasible_past_the_deadline(store: JobStore) -> None:
    job_id = claimed(store, {**ITERATING, "steps": 40, "max_force": 0.5})
    status = runner.run_job(store, job_id, lambda: False, timeout_s=None)
    assert status == "infeasible" and store.get(job_id).error["code"] == "infeasible"


def test_a_jump_leaves_its_warm_start_beside_its_result_and_the_next_one_reads_it(store: JobStore) -> None:
    first = claimed(store, {"kind": "jump", "steps": 24})
    assert runner.run_job(store, first, lambda: False) == "succeeded"
    kind, text = store.warm_start_json(first)
    assert kind == "jump" and '"lam_g"' in text
    assert set(json.loads(store.result_json(first))["solver_state"]) == {  # the primal and dual values are not
        "structure", "transcription", "warm_started", "started_from_earlier"}  # in the Motion
    moved = claimed(store, {"kind": "jump", "steps": 24, "target": {"x": 0.35}, "warm_start": first})
    assert runner.run_job(store, moved, lambda: False) == "succeeded"
    assert json.loads(store.result_json(moved))["solver_state"]["warm_started"]
    particle = claimed(store, {"kind": "particle"})
    assert runner.run_job(store, particle, lambda: False) == "succeeded" and store.warm_start_json(particle) is None
    other_kind = claimed(store, {"kind": "jump", "steps": 24, "warm_start": particle})
    assert runner.run_job(store, other_kind, lambda: False) == "succeeded"
    assert not json.loads(store.result_json(other_kind))["solver_state"]["warm_started"]


def test_a_crash_tells_the_client_why_without_traceback_or_paths_and_the_log_has_both(store: JobStore, monkeypatch,
                                                                                         caplog) -> None:  # noqa: ANN001
    """Issue 20: job errors showed server tracebacks and file paths to every client."""
    source = "/work/main/.venv/lib/python3.11/site-packages/casadi/core/function.cpp"

    def crash(*args, **kwargs):  # noqa: ANN002, ANN003, ANN202
        raise RuntimeError(f"Error in Function::call for 'step' [MXFunction] at {source}:1401: NaN detected")

    monkeypatch.setattr(tasks, "solve", crash)
    job_id = claimed(store, ITERATING)
    with caplog.at_level("ERROR", logger="physanim.jobs.runner"):
        assert runner.run_job(store, job_id, lambda: False) == "failed"
    error = store.get(job_id).error
    assert error["code"] == "exception"
    message = error["message"]
    assert message.startswith("RuntimeError: Error in Function::call for 'step'") and "NaN detected" in message
    assert "function.cpp:1401" in message and "/work" not in message and "site-packages" not in message
    assert "Traceback" not in message and "File " not in message and job_id in message
    [record] = [r for r in caplog.records if job_id in r.getMessage()]
    assert record.exc_info is not None and source in str(record.exc_info[1])  # the operator sees it all


def test_progress_is_written_beside_the_solver_in_order_before_the_status(store: JobStore, monkeypatch) -> None:  # noqa: ANN001
    """A solver's report hands its progress to a writer thread: a slow store does not hold the solver back
    (40 reports into a store taking 20 ms a write cost the solver well under one write each), and every
    report is stored, in order, before the job's final status."""
    import time

    from physanim.progress import Progress

    real_add = store.add_progress
    writes: list[int] = []

    def slow_add(job_id: str, progress, **iterate) -> None:  # noqa: ANN001, ANN003
        time.sleep(0.02)
        writes.append(len(progress) if isinstance(progress, list) else 1)
        real_add(job_id, progress, **iterate)

    monkeypatch.setattr(store, "add_progress", slow_add)
    spent: list[float] = []
    real_solve = tasks.solve

    def reporting_solve(spec, *, report, **kw):  # noqa: ANN001, ANN202
        started = time.perf_counter()
        for k in range(40):
            report(Progress(iteration=k, objective=float(k)))
        spent.append(time.perf_counter() - started)
        return real_solve(spec, report=lambda p: None, **kw)

    monkeypatch.setattr(runner.tasks, "solve", reporting_solve)
    job_id = claimed(store, {"kind": "particle", "steps": 60, "end": 1.0})
    assert runner.run_job(store, job_id, lambda: False) == "succeeded"
    assert spent[0] < 40 * 0.02 / 4, spent  # the solver did not wait for the writes
    assert sum(writes) == 40 and len(writes) < 40  # all written, in batches
    events = store.events_after(job_id, 0)
    assert [data["iteration"] for _, kind, data in events if kind == "progress"] == list(range(40))
    assert events[-1][1] == "status"
