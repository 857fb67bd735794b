"""Write the transition examples with their clips inline, made by the project's own tasks:

- examples/transition_hops.json: the Luxo lamp from its hop to 0.3 m (left while it lands) into its
  hop to 0.5 m (entered while it crouches);
- examples/transition_walk_squat.json: the planar biped from the SIMBICON walk (examples/
  control_graph_walk.json without its push; left as the swinging foot passes the standing one)
  into the squat of examples/inverse_biped_squat.json (entered on the way down), in 1.5 s.

A clip could name a job instead (`"job": "<id>"`); examples cannot, so they carry the samples.
Run: .venv/bin/python scripts/make_transition_examples.py
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from physanim import tasks

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def clip(motion: dict, start: float = -np.inf, end: float = np.inf, every: int = 1, digits: int = 6) -> dict:
    """Every `every`-th sample of the motion's coordinates between start and end, rounded (a millionth of
    a metre or radian)."""
    times = np.asarray(motion["times"])
    keep = np.flatnonzero((times >= start - 1e-9) & (times <= end + 1e-9))[::every]
    return {"times": np.round(times[keep], digits).tolist(),
            "coordinates": {n: np.round(np.asarray(v)[keep], digits).tolist()
                            for n, v in motion["coordinates"].items()}}


def solved(spec: dict) -> dict:
    motion = tasks.solve(tasks.parse_spec(spec)).motion
    if motion.solver.status != "succeeded":
        raise RuntimeError(f"{spec['kind']}: {motion.solver.status}")
    return motion.model_dump(mode="json")


def write(name: str, spec: dict) -> None:
    (EXAMPLES / name).write_text(json.dumps(spec, separators=(",", ":")) + "\n")
    print(f"wrote examples/{name}")


def hops() -> None:
    near = solved({"kind": "jump", "model": "luxo", "target": {"x": 0.3}})
    far = solved({"kind": "jump", "model": "luxo", "target": {"x": 0.5}})
    write("transition_hops.json", {
        "kind": "transition", "model": "luxo", "duration": 0.6, "steps": 30,
        "first": {**clip(near), "leave": 0.85}, "second": {**clip(far), "enter": 0.2}})


def walk_squat() -> None:
    walk = json.loads((EXAMPLES / "control_graph_walk.json").read_text())
    walking = solved({**walk, "pushes": [], "duration": 5.0})
    squat = json.loads((EXAMPLES / "inverse_biped_squat.json").read_text())["trajectory"]
    names = list(walking["coordinates"])
    squatting = {"times": squat["times"],
                 "coordinates": {n: squat["values"].get(n, [0.0] * len(squat["times"])) for n in names}}
    write("transition_walk_squat.json", {
        "kind": "transition", "model": "biped", "duration": 1.5, "steps": 40,
        "first": {**clip(walking, 2.9, 4.5, every=3), "leave": 3.33}, "second": {**squatting, "enter": 0.3}})


if __name__ == "__main__":
    hops()
    walk_squat()
