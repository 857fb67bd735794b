"""Search the bridge numbers of the humanoid_walk_run control graph (the accelerating strides between the walk and
the run) by a seeded CMA-ES (control/tuning.py's cma_tune), one process: every candidate one compiled rollout with
other numbers (control/graph/scenario.run), RK4 at 1 ms from the preset's standing start.

A candidate's score (lower is better) is minus: the time before a fall (the pelvis below 0.7 m, or its pitch or roll
beyond 0.7 rad) or before the pelvis is `GHOST_M` behind or ahead of a ghost that leaves with it when the walk hands
over to the bridge and then moves at the commanded speed; a candidate that lasts the whole run earns 2 more, less the
running speed's relative error over the last 8 s (beyond 5 %, times 10), less the share of strides without a flight
there, less `--duty-weight` x the largest duty factor beyond 0.45. The candidate's score is the mean and the worst
of its starts' scores (SCENARIOS), averaged.

Usage: python scripts/tune_humanoid_walk_run.py [--generations 40] [--seed 1] [--sigma 0.15] [--out best.json]
[--start start.json | --from-run] (numbers to start from; default the preset's) [--scenarios preset,lower,...]
(the starts scored; default all). Prints the best numbers, rounded as the preset writes them. Not run by the
tests; the numbers it found are written in control/graph/presets.py.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path

import numpy as np
from scipy.spatial.transform import Rotation

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "backend"))

from physanim.control.graph.presets import HUMANOID_WALK_RUN_PARAMETERS  # noqa: E402
from physanim.control.graph.scenario import parameter_vector, rollout_of, run  # noqa: E402
from physanim.control.tuning import cma_tune  # noqa: E402
from physanim.dynamics import Figure  # noqa: E402
from physanim.tasks import parse_spec  # noqa: E402

DURATION, DT, RUN_FROM = 24.0, 1e-3, 16.0  # s; the running part scored from RUN_FROM
BASE = {"kind": "control_graph", "graph": "humanoid_walk_run", "duration": DURATION, "dt": DT}
GHOST_M, FALL_Y, FALL_TILT, LOADED_N = 2.5, 0.7, 0.7, 20.0
FIXED = ("acc_waist_kp", "acc_waist_kd", "acc_arm_kp", "acc_arm_kd", "acc_arm_out", "acc_heading")
BOUNDS = {"acc_dv": (0.0, 1.5), "acc_handoff": (2.0, 3.0), "acc_stance_scale": (0.2, 0.8),
          "acc_placement_gain": (0.0, 0.6), "acc_foot_in": (-0.05, 0.05), "acc_min_compression": (0.02, 0.12),
          "acc_thrust_end": (-0.3, 0.1), "acc_v0": (0.8, 1.8), "acc_v1": (2.0, 3.0)}


def bounds(name: str, value: float) -> tuple[float, float]:
    if name in BOUNDS:
        return BOUNDS[name]
    if name.endswith(("_kp", "_kd")):
        return 0.4 * value, 1.6 * value
    return value - max(0.3, 0.5 * abs(value)), value + max(0.3, 0.5 * abs(value))


def tuned_names() -> list[str]:
    return [n for n in HUMANOID_WALK_RUN_PARAMETERS if n.startswith("acc_") and n not in FIXED]


# the starts a candidate is scored from (--scenarios picks some): the preset's, its pelvis 4 mm lower (about the
# deepest start a spec accepts: 1 cm inside the floor) or 1 cm higher, and the command's ramp from other times (each
# its own walk, so its own state at the handover; --scenarios takes any change_T too)
SCENARIOS = {"preset": {}, "lower": {"q0": {"root_y": 0.961}}, "higher": {"q0": {"root_y": 0.975}},
             **{f"change_{t:g}": {"parameters": {"change_at": t}} for t in (5.0, 6.0, 7.0, 9.0, 10.0, 11.0)}}


class Entry:
    """One start: the walk's last step before the bridge (the walk's numbers are not searched, so that state is
    every candidate's) and the parameter vector's entries of that start (change_at)."""

    def __init__(self, spec, names: list[str], base: np.ndarray) -> None:  # noqa: ANN001
        self.names, (_, self.p0) = names, parameter_vector(spec)
        self.own = {i: v for i, (a, v) in enumerate(zip(base, self.p0, strict=True)) if a != v}
        states = [s.name for s in spec.graph.states]
        nq, nv = spec.model.nq, spec.model.nv
        bridge = np.array([s.startswith("accel_") for s in states])
        running = np.array([not s.startswith(("accel_", "state")) for s in states])
        whole = run(spec, parameters=self.p0)
        mode = np.rint(whole.x[:, nq + nv]).astype(int)
        self.entry = int(np.argmax(bridge[mode] | running[mode])) - 1
        self.z0 = whole.x[self.entry]


class Bridge:
    """Candidates rolled out from each start's handover, 1 s at a time, stopped at a fall or at the ghost."""

    def __init__(self, spec, scenarios: list[str], duty_weight: float = 5.0) -> None:  # noqa: ANN001
        self.duty_weight = duty_weight
        self.spec, self.rollout = spec, rollout_of(spec)
        self.names, self.p0 = parameter_vector(spec)
        self.nq, self.nv = spec.model.nq, spec.model.nv
        states = [s.name for s in spec.graph.states]
        self.running = np.array([not s.startswith(("accel_", "state")) for s in states])
        self.points = Figure.of(spec.model).contacts
        self.entries = {}
        for name in scenarios:
            extra = SCENARIOS[name] if name in SCENARIOS else {"parameters": {"change_at": float(name[7:])}}
            sub = parse_spec({**BASE, **{k: v for k, v in extra.items() if k != "parameters"},
                              "parameters": extra.get("parameters", {})})
            self.entries[name] = Entry(sub, self.names, self.p0)

    def score(self, p: np.ndarray, detail: bool = False) -> float | dict:
        """Minus the scores' mean and worst, averaged (detail: each start's figures)."""
        infos = {}
        for name, entry in self.entries.items():
            q = p.copy()
            for i, v in entry.own.items():
                q[i] = v
            infos[name] = self.one(entry, q)
        totals = [i["score"] for i in infos.values()]
        total = 0.5 * (float(np.mean(totals)) + min(totals))
        return {"score": total, **infos} if detail else -total

    def one(self, entry: Entry, p: np.ndarray) -> dict:
        value = dict(zip(self.names, p, strict=True))
        steps = int(round(DURATION / DT)) - entry.entry
        x0, t0 = entry.z0[0], entry.entry * DT
        xs, ys, z, done, stop, ghost_at = [entry.z0[None, :]], [], entry.z0, 0, None, x0
        while done < steps and stop is None:
            n = min(1000, steps - done)
            X, Y = self.rollout(z, p, n)
            xs.append(X), ys.append(Y)
            q, t = X[:, :self.nq], t0 + (done + 1 + np.arange(n)) * DT
            finite = np.isfinite(X).all(axis=1)
            _, pitch, roll = Rotation.from_quat(np.column_stack([q[:, 4:7], q[:, 3]])).as_euler("YZX").T
            command = np.minimum(value["speed"],
                                 value["walk_speed"] + value["accel"] * np.maximum(t - value["change_at"], 0))
            ghost = ghost_at + np.cumsum(command * DT)
            ghost_at = ghost[-1]
            bad = ~finite | (q[:, 1] < FALL_Y) | (np.abs(pitch) > FALL_TILT) | (np.abs(roll) > FALL_TILT)
            bad |= np.abs(q[:, 0] - ghost) > GHOST_M
            if bad.any():
                stop = int(np.argmax(bad))
                done += stop
                break
            z, done = X[-1], done + n
        x = np.vstack(xs)
        elapsed = done * DT
        last = x[min(done, len(x) - 1), 0]
        travel = float(last - x0) if np.isfinite(last) else 0.0
        total = elapsed + 0.5 * max(travel, 0.0) / value["speed"]
        info = {"t_stop": round(t0 + elapsed, 3), "travel": round(travel, 2)}
        if stop is None:
            y = np.vstack(ys)
            mode = np.rint(x[:, self.nq + self.nv]).astype(int)
            k = int(RUN_FROM / DT) - entry.entry
            q = x[:, :self.nq]
            speed = float((q[-1, 0] - q[k, 0]) / (DURATION - RUN_FROM))
            n = y.shape[0]
            normal = y[:, -3 * len(self.points):].reshape(n, len(self.points), 3)[:, :, 1]
            on = {s: normal[:, [i for i, c in enumerate(self.points) if f"_{s}_" in c]].sum(axis=1) > LOADED_N
                  for s in "lr"}
            air = ~(on["l"] | on["r"])
            misses, strides, duty = 0, 0, 0.0
            for s in "lr":
                down = [j for j in range(k, n) if on[s][j] and not on[s][j - 20:j].any()]
                for a, b in zip(down[:-1], down[1:], strict=False):
                    strides += 1
                    misses += int(not (np.convolve(air[a:b], np.ones(10), "valid") >= 10).any())
                    duty = max(duty, float(on[s][a:b].mean()))
            error = abs(speed - value["speed"]) / value["speed"]
            ran = bool(self.running[mode].any())
            total += (2.0 - max(error - 0.05, 0.0) * 10 - (misses / max(strides, 1))
                      - self.duty_weight * max(duty - 0.45, 0.0) - (0.0 if ran else 1.0))
            info |= {"speed": round(speed, 3), "strides": strides, "misses": misses, "duty": round(duty, 3),
                     "ran": ran}
        info["score"] = total
        return info


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--generations", type=int, default=40)
    parser.add_argument("--population", type=int, default=12)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--sigma", type=float, default=0.15)
    parser.add_argument("--start", type=Path)
    parser.add_argument("--duty-weight", type=float, default=5.0, help="the score's cost of a duty factor over 0.45")
    parser.add_argument("--from-run", action="store_true",
                        help="start the bridge at the run's numbers (acc_X = run_X; acc_dv 0.3, acc_handoff 2.6, "
                             "acc_v0 1, acc_v1 2.5), as the first search did, instead of the preset's")
    parser.add_argument("--scenarios", default=",".join(SCENARIOS), help="the starts scored (of SCENARIOS)")
    parser.add_argument("--out", type=Path)
    args = parser.parse_args()
    spec = parse_spec(BASE)
    bridge = Bridge(spec, args.scenarios.split(","), args.duty_weight)
    names, p0 = bridge.names, bridge.p0.copy()
    start = json.loads(args.start.read_text()) if args.start else {}
    if args.from_run:
        start = {**{n: float(p0[names.index(f"run_{n[4:]}")]) for n in tuned_names() if f"run_{n[4:]}" in names},
                 "acc_dv": 0.3, "acc_handoff": 2.6, "acc_v0": 1.0, "acc_v1": 2.5, **start}
    for n, v in start.items():
        p0[names.index(n)] = v
    tuned = tuned_names()
    index = [names.index(n) for n in tuned]
    lower, upper = map(np.array, zip(*(bounds(n, HUMANOID_WALK_RUN_PARAMETERS[n]) for n in tuned), strict=True))
    print("start:", bridge.score(p0, detail=True), flush=True)
    began = time.time()

    best_so_far = [np.inf]

    def objective(xs: list[np.ndarray]) -> list[float]:
        values = []
        for x in xs:
            p = p0.copy()
            p[index] = np.round(x, 3)
            values.append(bridge.score(p))
            if values[-1] < best_so_far[0] and args.out:  # the best so far, on disk as it is found
                best_so_far[0] = values[-1]
                args.out.write_text(json.dumps({**start, **dict(zip(tuned, np.round(x, 3).tolist(), strict=True))},
                                               indent=1))
        return values

    def report(progress) -> None:  # noqa: ANN001
        print(f"{time.time() - began:6.0f} s load {os.getloadavg()[0]:.1f}: {progress.message}", flush=True)

    result = cma_tune(objective, x0=np.clip(p0[index], lower, upper), lower=lower, upper=upper, sigma0=args.sigma,
                      population=args.population, generations=args.generations, seed=args.seed, report=report)
    best = {n: round(float(v), 3) for n, v in zip(tuned, result.x, strict=True)}
    p = p0.copy()
    p[index] = list(best.values())
    print("best:", bridge.score(p, detail=True))
    print(json.dumps({**start, **best}))
    if args.out:
        args.out.write_text(json.dumps({**start, **best}, indent=1))


if __name__ == "__main__":
    main()
