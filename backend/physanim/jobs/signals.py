"""Word that a job changed, from whoever wrote the change to the event streams that follow the job.

Each event stream used to read the store every 100 ms: 200 open streams made 4 000 queries a second, and
/api/health went to 1.6 s. Now the writer of a change (a job's progress, a claim, a finish) says "job X
changed" once it commits, and each API process has one listener that wakes the streams following X; a
stream reads the store when woken, and otherwise every SAFETY_POLL_S (a lost word costs latency, never an
event).

The word travels by the store's own means:
- PostgreSQL (the rq deployment, any number of hosts): NOTIFY on channel `physanim_jobs` inside the writer's
  transaction, delivered at its commit; the listener LISTENs on a connection of its own and reconnects when
  the database comes back;
- SQLite (the embedded engine, one host): a datagram to each listener's Unix socket beside the database file
  (`events-<pid>.sock`, one per API process); a socket nobody reads any more is removed by the writer that
  finds it refused.
"""

from __future__ import annotations

import asyncio
import contextlib
import logging
import os
import socket
import threading
import time
from pathlib import Path
from typing import Any

from sqlalchemy import text
from sqlalchemy.engine import Connection, make_url

log = logging.getLogger(__name__)

CHANNEL = "physanim_jobs"
SAFETY_POLL_S = 1.0  # a stream reads the store at least this often, woken or not
LISTENERS_CACHED_S = 1.0  # a writer looks for new listeners' sockets at most this often
SOCKET_PREFIX = "events-"


def _sqlite_directory(url: str) -> Path | None:
    """The directory of a SQLite database file (None in memory, or for another database)."""
    if not url.startswith("sqlite") or "///" not in url:
        return None
    path = url.split("///", 1)[1]
    return None if not path or path == ":memory:" else Path(path).resolve().parent


class Announcer:
    """The writer's side, kept by a JobStore: `during` a change's transaction, `after` its commit."""

    def __init__(self, url: str):
        self.postgres = url.startswith("postgresql")
        self.directory = _sqlite_directory(url)
        self._sockets: list[Path] = []
        self._looked = -1e9
        self._sender: socket.socket | None = None

    def during(self, connection: Connection, job_id: str) -> None:
        if self.postgres:  # delivered when the transaction commits, not at all if it rolls back
            connection.execute(text("SELECT pg_notify(:channel, :job)"), {"channel": CHANNEL, "job": job_id})

    def after(self, job_id: str) -> None:
        if self.directory is None:
            return
        now = time.monotonic()
        if now - self._looked > LISTENERS_CACHED_S:
            self._looked = now
            self._sockets = sorted(self.directory.glob(f"{SOCKET_PREFIX}*.sock"))
        if not self._sockets:
            return
        if self._sender is None:
            self._sender = socket.socket(socket.AF_UNIX, socket.SOCK_DGRAM)
            self._sender.setblocking(False)
        for path in list(self._sockets):
            try:
                self._sender.sendto(job_id.encode(), str(path))
            except (ConnectionRefusedError, FileNotFoundError):  # its API process is gone
                self._sockets.remove(path)
                with contextlib.suppress(OSError):
                    path.unlink()
            except OSError:  # a full queue (the listener is behind): the safety poll covers it
                pass


class Listener:
    """The API process's side: one thread receives the words and wakes the streams that follow those jobs."""

    def __init__(self, url: str):
        self.url = url
        self._followers: dict[str, set[tuple[asyncio.AbstractEventLoop, asyncio.Event]]] = {}
        self._lock = threading.Lock()
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None
        self._socket_path: Path | None = None

    def start(self) -> None:
        directory = _sqlite_directory(self.url)
        if directory is not None:
            target = self._receive_datagrams(directory)
        elif self.url.startswith("postgresql"):
            target = self._listen_postgres
        else:
            return  # an in-memory store: streams poll
        self._thread = threading.Thread(target=target, name="job-signals", daemon=True)
        self._thread.start()

    def stop(self) -> None:
        self._stop.set()
        if self._socket_path is not None:  # wake the receiver now rather than at its next timeout
            with contextlib.suppress(OSError), socket.socket(socket.AF_UNIX, socket.SOCK_DGRAM) as waker:
                waker.sendto(b"", str(self._socket_path))
        if self._thread is not None:
            self._thread.join(timeout=3)
        if self._socket_path is not None:
            with contextlib.suppress(OSError):
                self._socket_path.unlink()

    # -- the streams' side
    def follow(self, job_id: str) -> asyncio.Event:
        """An event set whenever the job changes (clear it before each read of the store, then wait on it)."""
        event = asyncio.Event()
        with self._lock:
            self._followers.setdefault(job_id, set()).add((asyncio.get_running_loop(), event))
        return event

    def unfollow(self, job_id: str, event: asyncio.Event) -> None:
        with self._lock:
            followers = self._followers.get(job_id, set())
            followers.difference_update({f for f in followers if f[1] is event})
            if not followers:
                self._followers.pop(job_id, None)

    def _wake(self, job_id: str) -> None:
        with self._lock:
            followers = list(self._followers.get(job_id, ()))
        for loop, event in followers:
            with contextlib.suppress(RuntimeError):  # a loop that has closed
                loop.call_soon_threadsafe(event.set)

    # -- transports
    def _receive_datagrams(self, directory: Path) -> Any:
        path = directory / f"{SOCKET_PREFIX}{os.getpid()}.sock"
        with contextlib.suppress(OSError):
            path.unlink()
        receiver = socket.socket(socket.AF_UNIX, socket.SOCK_DGRAM)
        try:
            receiver.bind(str(path))
        except OSError as error:  # e.g. a path longer than a socket address may be
            log.warning("job signals: no socket at %s (%s); event streams poll the store", path, error)
            receiver.close()
            return lambda: None
        receiver.settimeout(0.5)
        self._socket_path = path

        def run() -> None:
            with receiver:
                while not self._stop.is_set():
                    try:
                        data = receiver.recv(256)
                    except TimeoutError:
                        continue
                    except OSError:
                        return
                    if data:  # an empty datagram is stop()'s knock
                        self._wake(data.decode(errors="replace"))

        return run

    def _listen_postgres(self) -> None:
        import psycopg

        conninfo = make_url(self.url).set(drivername="postgresql").render_as_string(hide_password=False)
        pause = 0.5
        while not self._stop.is_set():
            try:
                with psycopg.connect(conninfo, autocommit=True, connect_timeout=5) as connection:
                    connection.execute(f"LISTEN {CHANNEL}")
                    pause = 0.5
                    while not self._stop.is_set():
                        for notice in connection.notifies(timeout=0.5):
                            self._wake(notice.payload)
            except psycopg.Error as error:  # the database is away: streams poll until it is back
                log.debug("job signals: %s; listening again in %.1f s", error, pause)
                self._stop.wait(pause)
                pause = min(10.0, pause * 2)
