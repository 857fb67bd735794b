"""A job's progress written beside its solver, not in its way.

A solver reports every iteration, and a report written in the solver's own call cost it a transaction each
(0.28 s of a 40-iteration Luxo jump job, measured for issue 19). Here the solver's report only hands the
progress to a thread, which writes whatever has gathered since its last write in one transaction, so the
solver goes on at once and a burst of reports costs one write. `close` writes what is left and waits: the
runner calls it before the job's final status, so every progress event precedes the status event.

A progress that carries the solver's current iterate (a spacetime solve's, every few iterations) hands it
over too; only the latest one gathered is written (the store keeps one per job, while it runs).
"""

from __future__ import annotations

import logging
import threading
from typing import Any

from physanim.jobs.store import JobStore
from physanim.progress import Progress

log = logging.getLogger(__name__)


class ProgressWriter:
    """`report(progress)` for one job's solver; the writes happen on a thread of its own."""

    def __init__(self, store: JobStore, job_id: str):
        self.store, self.job_id = store, job_id
        self._pending: list[dict[str, Any]] = []
        self._iterate: dict[str, Any] | None = None
        self._ready = threading.Condition()
        self._closed = False
        self._thread = threading.Thread(target=self._run, name=f"progress-{job_id[:8]}", daemon=True)
        self._thread.start()

    def report(self, progress: Progress) -> None:
        with self._ready:
            self._pending.append(progress.as_dict())
            if progress.iterate is not None:
                self._iterate = progress.iterate
            self._ready.notify()

    def close(self) -> None:
        """Write what is left, and stop."""
        with self._ready:
            self._closed = True
            self._ready.notify()
        self._thread.join()

    def _run(self) -> None:
        while True:
            with self._ready:
                while not self._pending and not self._closed:
                    self._ready.wait()
                batch, self._pending = self._pending, []
                iterate, self._iterate = self._iterate, None
                closing = self._closed
            if batch:
                try:
                    self.store.add_progress(self.job_id, batch, iterate=iterate)
                except Exception:  # the store away for a moment: progress is lost, the job goes on
                    log.warning("job %s: %d progress reports not written", self.job_id, len(batch), exc_info=True)
            if closing:
                with self._ready:
                    if not self._pending:
                        return
