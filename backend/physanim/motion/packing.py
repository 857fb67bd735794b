"""The packed form of a Motion: every field that is not a long number series stays JSON, and the
series move into little-endian binary arrays.

A long Motion is mostly numbers (a 15-body figure over 2 000 samples is about 300 000 of them),
and JSON spends ~18 bytes on each.

    bytes 0-3   b"PAM1"
    bytes 4-7   uint32: length H of the header (UTF-8 JSON)
    bytes 8-    the header, padded with spaces so the data starts at a multiple of 8
    then        the arrays, each starting at a multiple of 8 bytes from the data start

The header is {"motion": {...}, "arrays": [{"dtype": "f8" | "f4", "offset", "length", "shape"}]};
inside "motion" each packed series is replaced by {"$array": index}. `times` and `coordinates`
stay float64 (they are the motion's own numbers, compared to spec values); body poses, forces
and contact positions are float32 (7 significant digits, a tenth of a micrometre on a 1 m
figure). `solver_state` (what a warm start on the server reads, often as large as the motion)
is left out: the page warm-starts by job id; only a tune job's is kept (its tuned numbers and the
spec to run them again, which the page shows), without the search's history. The page reads it
with frontend/src/packed.js.
"""

import json
import struct
from typing import Any

import numpy as np

MEDIA_TYPE = "application/vnd.physanim.motion-packed"
MAGIC = b"PAM1"


class _Packer:
    """Collects arrays and returns the {"$array": i} references that stand for them."""

    def __init__(self) -> None:
        self.arrays: list[dict[str, Any]] = []
        self.chunks: list[bytes] = []
        self.size = 0

    def add(self, values: Any, dtype: str) -> dict[str, int]:
        data = np.asarray(values, dtype="<f8" if dtype == "f8" else "<f4")
        raw = data.tobytes()
        self.arrays.append({"dtype": dtype, "offset": self.size, "length": int(data.size), "shape": list(data.shape)})
        pad = -len(raw) % 8
        self.chunks.append(raw + b"\0" * pad)
        self.size += len(raw) + pad
        return {"$array": len(self.arrays) - 1}


def _rectangular(rows: Any) -> bool:
    return isinstance(rows, list) and len({len(r) if isinstance(r, list) else -1 for r in rows}) <= 1


def pack_motion(motion: dict[str, Any]) -> bytes:
    """A Motion (as parsed JSON) -> the packed bytes described above."""
    p = _Packer()
    out = {k: v for k, v in motion.items() if k != "solver_state"}
    if motion.get("kind") == "tune" and motion.get("solver_state"):  # what the page shows of a tuning
        out["solver_state"] = {k: v for k, v in motion["solver_state"].items() if k != "search"}
    out["times"] = p.add(motion.get("times", []), "f8")
    out["coordinates"] = {k: p.add(v, "f8") for k, v in motion.get("coordinates", {}).items()}
    out["forces"] = {k: p.add(v, "f4") for k, v in motion.get("forces", {}).items()}
    bodies = {}
    for name, track in motion.get("bodies", {}).items():
        bodies[name] = {k: p.add(v, "f4") if _rectangular(v) and v else v for k, v in track.items()}
    out["bodies"] = bodies
    if isinstance(motion.get("contacts"), dict):
        out["contacts"] = {name: {k: p.add(v, "f4") if k == "position" and _rectangular(v) and v else v
                                  for k, v in c.items()} for name, c in motion["contacts"].items()}
    header = json.dumps({"motion": out, "arrays": p.arrays}, allow_nan=False, separators=(",", ":")).encode()
    header += b" " * (-(8 + len(header)) % 8)
    return MAGIC + struct.pack("<I", len(header)) + header + b"".join(p.chunks)


def unpack_motion(data: bytes) -> dict[str, Any]:
    """The inverse of pack_motion (for tests and tools)."""
    if data[:4] != MAGIC:
        raise ValueError("not a packed Motion (no PAM1 magic)")
    (length,) = struct.unpack("<I", data[4:8])
    header = json.loads(data[8:8 + length])
    start = 8 + length
    arrays = [np.frombuffer(data, dtype="<f8" if a["dtype"] == "f8" else "<f4", count=a["length"],
                            offset=start + a["offset"]).reshape(a["shape"]).tolist() for a in header["arrays"]]

    def expand(node: Any) -> Any:
        if isinstance(node, dict):
            if set(node) == {"$array"}:
                return arrays[node["$array"]]
            return {k: expand(v) for k, v in node.items()}
        if isinstance(node, list):
            return [expand(v) for v in node]
        return node

    return expand(header["motion"])
