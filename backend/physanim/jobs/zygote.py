"""The zygote: a long-lived process that job processes are forked from.

It has casadi and the tasks imported, and after each fork it runs the task's `prepare(spec)`
(building the solver of that problem structure, kept in its caches), so the next job of that
structure inherits a built solver: a re-solve after moving a target does not build again. Each job
still runs in its own process: a crash or a kill touches one job only.

Protocol over one Pipe, parent -> zygote: ("run", job_id, spec, database_url, timeout_s),
("quit",). Zygote -> parent: ("started", job_id, pid), ("exit", job_id, exitcode), with a
negative exitcode -N for "killed by signal N", as multiprocessing reports it.
A job process stops cooperatively on SIGUSR1 (the handler only sets a flag that the solver's
iteration callback reads; CasADi would swallow an exception raised there).
"""

import contextlib
import logging
import os
import signal
import sys
from typing import Any

from physanim.lifetime import die_with_parent, lead_process_group

log = logging.getLogger(__name__)
# Solves yield the CPU to the server that shares their machine: the API stays responsive under load.
JOB_NICENESS = 10


def _run_child(job_id: str, database_url: str, timeout_s: float | None) -> int:
    from physanim.jobs.runner import run_job
    from physanim.jobs.store import JobStore

    stop = {"requested": False}

    def on_stop(signum: int, frame: Any) -> None:
        stop["requested"] = True

    os.nice(JOB_NICENESS)
    signal.signal(signal.SIGUSR1, on_stop)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl+C in the server's terminal is the server's
    store = JobStore(database_url)
    try:
        run_job(store, job_id, lambda: stop["requested"], timeout_s=timeout_s)
        return 0
    finally:
        store.close()


def _prepare(spec: dict[str, Any]) -> None:
    from physanim import tasks

    try:
        tasks.prepare(tasks.parse_spec(spec))
    except Exception:  # the job itself will meet the same problem and report it
        log.exception("prepare failed; the job will build what it needs")


def zygote_main(conn: Any, preload: list[str], server_pid: int | None = None) -> None:
    """Entry point of the zygote process: it dies with the server, and each job process with it."""
    die_with_parent(server_pid)
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    for module in preload:
        __import__(module)
    children: dict[int, str] = {}
    while True:
        while children:  # reap every finished job process, and say so
            try:
                pid, status = os.waitpid(-1, os.WNOHANG)
            except ChildProcessError:
                break
            if pid == 0:
                break
            code = -os.WTERMSIG(status) if os.WIFSIGNALED(status) else os.WEXITSTATUS(status)
            conn.send(("exit", children.pop(pid, "?"), code))
        if not conn.poll(0.02):
            continue
        try:
            message = conn.recv()
        except EOFError:
            message = ("quit",)
        if message[0] == "quit":  # nothing of its own to flush: skip tearing down CasADi and the other imports
            sys.stdout.flush()
            sys.stderr.flush()
            os._exit(0)
        _, job_id, spec, database_url, timeout_s = message
        zygote = os.getpid()
        pid = os.fork()
        if pid == 0:
            code = 1
            try:
                die_with_parent(zygote)
                lead_process_group()  # a kill of the job kills the compiler it runs too
                conn.close()
                code = _run_child(job_id, database_url, timeout_s)
            except BaseException:  # noqa: BLE001 (a child must never return into the zygote's loop)
                log.exception("job process failed")
            finally:
                sys.stdout.flush()
                sys.stderr.flush()
                os._exit(code)
        children[pid] = job_id
        with contextlib.suppress(OSError):  # (the parent's half of the usual race: either call makes the group)
            os.setpgid(pid, pid)
        conn.send(("started", job_id, pid))
        # After the fork: the job does not wait for this (it builds what the cache lacks itself),
        # but the next job of the same structure is forked with it built. Tasks keep prepare cheap.
        _prepare(spec)
