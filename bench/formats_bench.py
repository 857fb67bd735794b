"""Models and motions in and out: import time of the largest test models, and export time and size
of a 2 000-sample humanoid motion in every format, beside the Motion's own JSON in the same run.

The motion is bench/studio_bench.py's humanoid walk (15 bodies, 33 coordinates, 2 000 samples, posed
by physanim's kinematics). Import models come from the test dependencies: dm_control's suite humanoid
(the largest MJCF the tests use) and example-robot-data's Panda and UR5 URDFs (given by path, so
their meshes' bounds are read). Each figure is the median of a few runs in one process.

Usage: .venv/bin/python bench/formats_bench.py [--runs N]
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from importlib import metadata
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from spacetime_bench import median_time  # noqa: E402
from studio_bench import humanoid_walk  # noqa: E402

from physanim.models.importers import import_model  # noqa: E402
from physanim.models.library import load_model  # noqa: E402
from physanim.motion import Motion  # noqa: E402
from physanim.motion.export import FORMATS  # noqa: E402


def import_files() -> list[tuple[str, str, Path]]:
    files = []
    try:
        from dm_control import suite

        files.append(("mjcf", "dm_control humanoid.xml", Path(suite.__file__).parent / "humanoid.xml"))
    except ImportError:
        pass
    for name in ("panda.urdf", "ur5_robot.urdf"):
        found = [f for f in metadata.distribution("example-robot-data").files or [] if f.name == name]
        if found:
            files.append(("urdf", name, Path(str(found[0].locate()))))
    return files


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=5)
    args = parser.parse_args()
    load = os.getloadavg()
    out: dict = {"load_before": load[0], "import": [], "export": []}
    for fmt, label, path in import_files():
        text = path.read_text()
        seconds, imported = median_time(lambda fmt=fmt, text=text, path=path: import_model(fmt, text, path=path),
                                        args.runs)
        out["import"].append({"file": label, "bodies": len(imported.model.bodies), "seconds": seconds,
                              "warnings": len(imported.warnings)})
    motion = Motion.model_validate(humanoid_walk())
    model = load_model("humanoid")
    reference, text = median_time(lambda: motion.model_dump_json().encode(), args.runs)
    out["export"].append({"format": "json (reference)", "seconds": reference, "bytes": len(text), "ratio": 1.0})
    for name, f in FORMATS.items():
        seconds, data = median_time(lambda f=f: f.write(motion, model), args.runs)
        out["export"].append({"format": name, "seconds": seconds, "bytes": len(data), "ratio": seconds / reference})
    out["load_after"] = os.getloadavg()[0]
    print(json.dumps(out, indent=1))
    print(f"\nload {out['load_before']:.2f} before, {out['load_after']:.2f} after; medians of {args.runs}")
    print("import                      bodies   time")
    for r in out["import"]:
        print(f"{r['file']:27} {r['bodies']:6d} {1e3 * r['seconds']:7.0f} ms")
    print(f"export, humanoid {len(motion.times)} samples   time      size    time / JSON's")
    for r in out["export"]:
        print(f"{r['format']:27} {1e3 * r['seconds']:7.0f} ms {r['bytes'] / 1e6:6.2f} MB {r['ratio']:8.2f}")


if __name__ == "__main__":
    main()
