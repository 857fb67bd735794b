"""iLQR over a growing horizon, cut at the reference's contact events.

A jump is decided at its take-off: the angular momentum the feet give the body in the last stance
milliseconds is kept through the flight. iLQR over the whole motion at once starts from a rollout that
has already left the floor wrongly (every start the replay has somersaults the Luxo lamp when the plan
pushes on its limits), and from there it only polishes the somersault: its cost falls a hundredfold
less than from the staged start (measured on a jump planned with torque headroom: 1700 against 18).
So the nominal is grown: iLQR first up to a little after the reference's first contact event (the
take-off), where the cost's end term asks for the reference's state and so for the take-off's momentum;
then its nominal, continued by the reference under the start's gains, starts the iLQR up to the next
event, and so on to the end. A reference without contact events (the acrobot, a squat) is one stage.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from physanim.control.lqr import Design, ilqr
from physanim.dynamics.figure import Figure

AFTER_EVENT_S = 0.1  # each stage ends this long after its contact event (its consequence in the end cost)
DOWN_M = 1e-3  # a reference's contact point this near the floor is on it


def contact_events(figure: Figure, X_ref: np.ndarray, dt: float) -> list[int]:
    """Steps at which the reference's set of contact points on the floor changes."""
    if not figure.contacts:
        return []
    nq = figure.nq
    points = np.array(figure.contact_function().map(len(X_ref))(X_ref[:, :nq].T, X_ref[:, nq:].T)[0])
    down = points[1].reshape(len(X_ref), -1).T < DOWN_M  # (contacts, steps)
    changed = np.flatnonzero(np.any(down[:, 1:] != down[:, :-1], axis=0)) + 1
    return [int(k) for k in changed]


def horizons(events: list[int], n: int, dt: float) -> list[int]:
    """The stages' ends: each event plus AFTER_EVENT_S (those closer than that to the last one merged), then n."""
    after = int(round(AFTER_EVENT_S / dt))
    ends: list[int] = []
    for k in events:
        end = k + after
        if end < n - after and (not ends or end - ends[-1] >= after):
            ends.append(end)
    return [*ends, n]


def staged_ilqr(run: Callable[..., Any], jacobians: Callable[..., Any], x0: np.ndarray, X_ref: np.ndarray,
                U_ref: np.ndarray, Q: np.ndarray, R: np.ndarray, Qf: np.ndarray, *, K0: np.ndarray, ends: list[int],
                fill: np.ndarray, **options: Any) -> Design:
    """iLQR over X_ref[:end + 1] for each end in `ends` (the last is N), each stage from the last one's nominal
    continued by the reference under `fill` gains (N, nu, nx); `options` go to each ilqr (iterations, limits,
    tol, should_stop, on_iteration)."""
    X, U, K = X_ref, U_ref, K0
    iterations, history = 0, []
    plan = None
    for end in ends:
        plan = ilqr(run, jacobians, x0, X_ref[:end + 1], U_ref[:end], Q, R, Qf, K0=K[:end],
                    start=(X[:end + 1], U[:end]), **options)
        iterations += plan.iterations
        history += plan.history
        X = np.vstack([plan.X, X_ref[end + 1:]])
        U = np.vstack([plan.U, U_ref[end:]])
        K = np.concatenate([plan.K, fill[end:]])
        if options.get("should_stop", lambda: False)():
            break
    assert plan is not None
    if len(plan.U) < len(U_ref):  # stopped before the last stage: the nominal is the continued one
        plan = Design(X, U, K, plan.cost, iterations, history)
    return Design(plan.X, plan.U, plan.K, plan.cost, iterations, history)
