"""Write the closed-loop replay examples with their reference inline, made by the project's own tasks:

- examples/tracking_luxo_replay.json: the Luxo jump to 0.4 m (`jump`, Hermite-Simpson, 40 steps) replayed
  on the simulated floor by the time-varying LQR (`controller: lqr`, its pose and end weighed up), held 1 s
  after it lands;
- examples/tracking_biped_squat_replay.json: the squat of examples/inverse_biped_squat.json (inverse
  dynamics with contact) replayed by the planar biped standing on its own feet, its torso 10 % heavier
  in the simulation than in the design and pushed from behind.

A reference could name a job instead (`"reference": {"job": "<id>"}`, whose coordinates and torques the
server copies in); examples cannot, so they carry the samples.
Run: .venv/bin/python scripts/make_replay_examples.py
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from make_transition_examples import solved  # noqa: E402

from physanim import tasks  # noqa: E402
from physanim.models.library import load_model  # noqa: E402

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
# the jump's replay weighs its pose 3x and its end state 10x the defaults: landing where it was planned, standing
# (with the defaults its nominal lands 2.2 cm off and the base 10 % heavier 5.1 cm; see docs/control.md)
LUXO_WEIGHTS = {"position": 300.0, "final": 100.0}


def reference(motion: dict, model: str) -> dict:
    """The Motion's coordinates and its actuators' torques (by actuator name, or by the actuated joint's
    name as inverse dynamics gives them), to the last digit, as `reference.job` would copy them: the
    jump's replay design is sensitive to them (rounded to a millionth, it lands 6 cm off instead of 4 mm;
    see docs/control.md)."""
    forces = motion["forces"]
    torques = {a.name: forces.get(a.name, forces.get(a.joint)) for a in load_model(model).actuators}
    return {"times": motion["times"], "coordinates": motion["coordinates"],
            "torques": {n: v for n, v in torques.items() if v is not None}}


def write(name: str, spec: dict) -> None:
    tasks.parse_spec(spec)  # the server takes it as it is
    (EXAMPLES / name).write_text(json.dumps(spec, separators=(",", ":")) + "\n")
    print(f"wrote examples/{name}")


def luxo() -> None:
    jump = solved({"kind": "jump", "model": "luxo", "target": {"x": 0.4}})
    write("tracking_luxo_replay.json", {"kind": "tracking", "duration": round(jump["times"][-1] + 1.0, 6), "objects": [
        {"type": "figure", "name": "lamp", "model": "luxo", "controller": "lqr",
         "reference": reference(jump, "luxo"), "lqr": LUXO_WEIGHTS}]})


def squat() -> None:
    spec = json.loads((EXAMPLES / "inverse_biped_squat.json").read_text())
    motion = solved(spec)
    write("tracking_biped_squat_replay.json", {"kind": "tracking", "duration": 2.5, "objects": [
        {"type": "figure", "name": "biped", "model": "biped", "controller": "lqr",
         "reference": reference(motion, "biped"),
         "mismatch": {"masses": {"torso": 1.1},
                      "pushes": [{"body": "torso", "force": [100.0, 0.0, 0.0], "start": 1.2, "duration": 0.2}]}}]})


if __name__ == "__main__":
    luxo()
    squat()
