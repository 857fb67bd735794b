"""Who is asking: the API key of a request, its owner, and what an owner may see and submit.

A key travels as `Authorization: Bearer <key>` (or `X-API-Key: <key>`). With PHYSANIM_REQUIRE_KEYS a
request to /api/jobs without a known key is a 401; without it (the embedded single-user default,
served on 127.0.0.1) a request without a key is the open server's user, who sees every job. A key
that is sent is always checked: an unknown or revoked one is a 401 either way, never ignored.
Jobs belong to the owner that submitted them; only that owner (or an admin) lists, reads, follows
and cancels them: anyone else is told there is no such job.

Per owner, submissions are rate limited (a token bucket: a burst of `submit_rate_per_minute`,
refilled evenly) and the queued and running jobs are capped; both answer 429 with Retry-After. The
buckets live in this process: an API scaled to several processes allows each its own rate.
"""

from __future__ import annotations

import logging
import math
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Annotated

from fastapi import Depends, Request, Security
from fastapi.security import APIKeyHeader, HTTPAuthorizationCredentials, HTTPBearer

from physanim.api.errors import TooManyRequests, Unauthorized
from physanim.jobs.store import Job, JobStore
from physanim.settings import Settings, get_settings

_bearer = HTTPBearer(auto_error=False, description="an API key (physanim keys create --owner NAME)")
_header = APIKeyHeader(name="X-API-Key", auto_error=False, description="the same key, in a header of its own")
MAX_KEY_CHARS = 200
log = logging.getLogger("physanim.api")


@dataclass(frozen=True)
class Principal:
    owner: str | None  # None: the open server's user
    admin: bool

    def may_see(self, job: Job) -> bool:
        return self.admin or job.owner == self.owner

    @property
    def lists(self) -> str | None:
        """Whose jobs a list shows: None for every job (an admin, the open server's user)."""
        return None if self.admin else self.owner


OPEN = Principal(owner=None, admin=True)


def _principal(request: Request, bearer: HTTPAuthorizationCredentials | None = Security(_bearer),  # noqa: B008
               header: str | None = Security(_header)) -> Principal:
    settings: Settings = getattr(request.app.state, "settings", None) or get_settings()  # an app built bare
    secret = bearer.credentials if bearer is not None else header
    if not secret:
        if settings.require_keys:
            raise Unauthorized("this server needs an API key: send Authorization: Bearer <key> (an operator "
                               "creates one with `physanim keys create --owner NAME`)")
        return OPEN
    key = request.app.state.store.key_of(secret) if len(secret) <= MAX_KEY_CHARS and secret.isprintable() else None
    if key is None:
        raise Unauthorized("this API key is not known to the server, or it was revoked")
    return Principal(owner=key.owner, admin=key.admin)


PrincipalDep = Annotated[Principal, Depends(_principal)]


class SubmitLimits:
    """Per-owner token buckets for submissions, and the cap on an owner's unfinished jobs."""

    def __init__(self, rate_per_minute: int, max_unfinished: int):
        self.capacity, self.rate = float(rate_per_minute), rate_per_minute / 60.0
        self.max_unfinished = max_unfinished
        self._buckets: dict[str | None, tuple[float, float]] = {}  # owner -> (tokens, when)
        self._lock = threading.Lock()  # routes run in the threadpool

    def admit(self, store: JobStore, owner: str | None) -> None:
        """Take one submission's token, or raise TooManyRequests saying when to try again."""
        unfinished = store.unfinished_count(owner)
        if unfinished >= self.max_unfinished:
            raise TooManyRequests(f"{unfinished} of your jobs are queued or running, the most one owner may have "
                                  f"(PHYSANIM_MAX_UNFINISHED_JOBS); wait for one to finish or cancel one", 5)
        with self._lock:
            now = time.monotonic()
            tokens, when = self._buckets.get(owner, (self.capacity, now))
            tokens = min(self.capacity, tokens + (now - when) * self.rate)
            if tokens < 1.0:
                self._buckets[owner] = (tokens, now)
                wait = math.ceil((1.0 - tokens) / self.rate)
                raise TooManyRequests(f"more than {int(self.capacity)} submissions a minute "
                                      f"(PHYSANIM_SUBMIT_RATE_PER_MINUTE); try again in {wait} s", wait)
            self._buckets[owner] = (tokens - 1.0, now)


class StreamQuota:
    """The event streams each owner holds open in this process, at most `most` at once."""

    def __init__(self, most: int):
        self.most = most
        self._open: dict[str | None, int] = {}
        self._lock = threading.Lock()

    def take(self, owner: str | None) -> Callable[[], None]:
        """One stream's place for `owner` (TooManyRequests when it holds `most`), and how to give it back (once;
        later calls do nothing)."""
        with self._lock:
            if self._open.get(owner, 0) >= self.most:
                raise TooManyRequests(f"{self.most} event streams of yours are open already, the most one owner "
                                      "may hold (PHYSANIM_MAX_EVENT_STREAMS); close one", 5)
            self._open[owner] = self._open.get(owner, 0) + 1
        given = threading.Event()

        def give_back() -> None:
            with self._lock:
                if not given.is_set():
                    given.set()
                    self._open[owner] -= 1

        return give_back

    def open_count(self, owner: str | None) -> int:
        with self._lock:
            return self._open.get(owner, 0)


def announce_access(store: JobStore, settings: Settings) -> None:
    """Say at start-up who may use the server; create the deployment's admin key from its secret."""
    if settings.admin_key and store.key_of(settings.admin_key) is None:
        store.add_key("admin", admin=True, secret=settings.admin_key)
        log.info("physanim: created the admin key given in PHYSANIM_ADMIN_KEY (owner 'admin')")
    if settings.require_keys:
        log.info("physanim: API keys required on /api/jobs (%d live keys)", sum(not k.revoked for k in store.keys()))
    else:
        log.warning("physanim: serving OPEN: no API key needed, every client sees and cancels every job "
                    "(the single-user default; set PHYSANIM_REQUIRE_KEYS=1 to require keys)")
