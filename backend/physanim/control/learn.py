"""Learn a creature's skill table and ship it: `python -m physanim.control.learn swimmer`.

The table in builtin/ is this script's output (the same learner the `tune` task's `skill` option
runs), so anyone can regenerate or improve it; it only saves a locomotion job the learning time.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

from physanim.control.creatures import CREATURES, Fluid, OscillatorSpec, gait_loop
from physanim.control.pool import available_cores
from physanim.control.skills import learn_skills

# a travelling wave to start from: the tuner refines it at the first grid velocity
START = OscillatorSpec(amplitude=0.4, frequency=1.0, phase=[0.0, -0.8, -1.6, -2.4])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("creature", choices=sorted(CREATURES))
    parser.add_argument("--velocities", type=float, nargs="+", default=[0.05, 0.1, 0.15, 0.2], help="m/s")
    parser.add_argument("--turn-rate", type=float, default=0.4, help="rad/s")
    parser.add_argument("--generations", type=int, default=30)
    parser.add_argument("--duration", type=float, default=6.0, help="s per rollout")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("-o", "--output", type=Path, default=None)
    args = parser.parse_args()
    started = time.perf_counter()
    gait = gait_loop(CREATURES[args.creature], dt=1e-3)
    table, results = learn_skills(gait, velocities=args.velocities, turn_rate=args.turn_rate, fluid=Fluid(),
                                  start=START, duration=args.duration, generations=args.generations, population=None,
                                  seed=args.seed, processes=available_cores(),
                                  report=lambda p: print(p.message, flush=True))
    out = args.output or Path(__file__).parent / "builtin" / f"{args.creature}_skills.json"
    out.write_text(table.model_dump_json(indent=1) + "\n")
    print(f"{len(results)} gaits tuned in {time.perf_counter() - started:.1f} s -> {out}")


if __name__ == "__main__":
    main()
