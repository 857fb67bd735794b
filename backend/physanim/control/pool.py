"""Rollouts of one compiled closed loop for many parameter vectors, here or in a pool of processes.

A RolloutProblem is everything a rollout needs, in a form that travels between processes: the
loop's compiled rollout (it pickles as its step's serialized function; a worker compiles it again,
which finds the shared library the parent built in the on-disk cache), the initial state, the step
inputs W, which entries of the parameters a candidate sets, and the objective.

The pool's workers are plain child processes (`python -m physanim.control.worker`) talking
length-prefixed pickles over their stdin and stdout. Not multiprocessing: a job already runs in
a forked (daemonic) process, which multiprocessing forbids to have children. A worker exits
when its stdin closes, so it never outlives the job, even one that is killed.
"""

from __future__ import annotations

import os
import pickle
import struct
import subprocess
import sys
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from typing import Any, BinaryIO

import numpy as np

from physanim.control.objectives import Layout, ObjectiveTerm, evaluate_terms
from physanim.simulation import Rollout


@dataclass
class RolloutProblem:
    rollout: Rollout
    z0: np.ndarray
    W: np.ndarray  # (N, nw) step inputs with the untuned parameters in place
    columns: np.ndarray  # columns of W that a candidate's entries overwrite (every row)
    terms: list[ObjectiveTerm]
    layout: Layout
    sources: np.ndarray | None = None  # the candidate's entry each column takes (one number, several columns)

    def evaluator(self) -> Evaluator:
        """What a worker process evaluates candidates with (any problem a pool takes has one)."""
        return Evaluator(self)


class Evaluator:
    """Rollouts of one problem in this process."""

    def __init__(self, problem: RolloutProblem):
        self.problem = problem

    def rollout(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        p = self.problem
        W = p.W.copy()
        x = np.asarray(x, dtype=float)
        W[:, p.columns] = x if p.sources is None else x[p.sources]
        return p.rollout(p.z0, W)

    def objective(self, x: np.ndarray) -> float:
        Z, Y = self.rollout(x)
        value = evaluate_terms(self.problem.terms, self.problem.layout, Y, Z)
        return value if np.isfinite(value) else 1e30  # a diverged rollout is simply a bad candidate

    def map(self, xs: list[np.ndarray]) -> list[float]:
        return [self.objective(x) for x in xs]


def available_cores() -> int:
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:
        return os.cpu_count() or 1


class WorkerDied(RuntimeError):
    pass


def send(stream: BinaryIO, message: Any) -> None:
    data = pickle.dumps(message, protocol=pickle.HIGHEST_PROTOCOL)
    stream.write(struct.pack("<Q", len(data)) + data)
    stream.flush()


def receive(stream: BinaryIO) -> Any:
    head = stream.read(8)
    if len(head) < 8:
        raise EOFError
    (size,) = struct.unpack("<Q", head)
    return pickle.loads(stream.read(size))


class RolloutPool:
    """`processes` worker processes evaluating one problem (anything with an evaluator() whose map()
    gives a value per candidate, and that pickles); map() splits candidates among them."""

    def __init__(self, problem: Any, processes: int):
        env = {**os.environ, "OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1",
               "PHYSANIM_POOL_PARENT": str(os.getpid())}
        self.workers: list[subprocess.Popen] = []
        try:
            for _ in range(processes):
                self.workers.append(subprocess.Popen([sys.executable, "-m", "physanim.control.worker"], env=env,
                                                     stdin=subprocess.PIPE, stdout=subprocess.PIPE))
            for w in self.workers:
                send(w.stdin, ("problem", problem))
        except BaseException:
            self.close()
            raise

    def map(self, xs: list[np.ndarray]) -> list[float]:
        parts = np.array_split(np.arange(len(xs)), len(self.workers))
        busy = []
        for w, part in zip(self.workers, parts, strict=True):
            if len(part):
                send(w.stdin, ("map", [xs[i] for i in part]))
                busy.append((w, part))
        out: list[float] = [0.0] * len(xs)
        for w, part in busy:
            try:
                kind, values = receive(w.stdout)
            except (EOFError, OSError, pickle.UnpicklingError) as error:
                raise WorkerDied(f"a rollout worker (pid {w.pid}) died: exit code {w.poll()}") from error
            if kind == "error":
                raise RuntimeError(f"a rollout worker failed: {values}")
            for i, value in zip(part, values, strict=True):
                out[i] = value
        return out

    def close(self) -> None:
        """Ask each worker to quit, then end the ones still alive (by pid: only this pool's own)."""
        for w in self.workers:
            try:
                if w.stdin:
                    send(w.stdin, ("quit", None))
                    w.stdin.close()
            except (OSError, ValueError):
                pass
        for w in self.workers:
            try:
                w.wait(timeout=5)
            except subprocess.TimeoutExpired:
                w.kill()
                w.wait(timeout=5)
            if w.stdout:
                w.stdout.close()
        self.workers = []

    def __enter__(self) -> RolloutPool:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


CandidateMap = Callable[[list[np.ndarray]], list[float]]


@contextmanager
def candidate_map(problem: Any, processes: int) -> Iterator[CandidateMap]:
    """The objective of a batch of candidates: over a RolloutPool of `processes` workers (never more than this
    machine's cores: a spec asking for 64 on 2 cores got 64 processes and 6.8 GB), or in this process when
    there is one."""
    processes = min(processes, available_cores())
    if processes <= 1:
        yield problem.evaluator().map
        return
    with RolloutPool(problem, processes) as pool:
        yield pool.map
