"""A rollout worker of a RolloutPool: `python -m physanim.control.worker` (see pool.py)."""

import os
import sys

from physanim.control.pool import receive, send
from physanim.lifetime import die_with_parent


def worker_main() -> None:
    """A worker: read messages from stdin until 'quit' or EOF, answer on stdout. It dies with its job's process
    (stdin closing ends it only between rollouts; a kill of the job mid-generation must end it too)."""
    die_with_parent(int(os.environ["PHYSANIM_POOL_PARENT"]) if "PHYSANIM_POOL_PARENT" in os.environ else None)
    inp, out = sys.stdin.buffer, sys.stdout.buffer
    sys.stdout = sys.stderr  # whatever else prints must not corrupt the protocol
    evaluator = None
    while True:
        try:
            kind, payload = receive(inp)
        except EOFError:
            return
        if kind == "quit":
            return
        try:
            if kind == "problem":
                evaluator = payload.evaluator()
                continue
            send(out, ("values", evaluator.map(payload)))  # type: ignore[union-attr]
        except Exception as error:  # noqa: BLE001 (the parent reports it as the job's failure)
            send(out, ("error", f"{type(error).__name__}: {error}"))


if __name__ == "__main__":
    worker_main()
