"""Motions out: the file formats a Motion is written to, for animation tools and spreadsheets.

Reached by `GET /api/jobs/{id}/result?format=<name>` and `physanim solve SPEC -o motion.<suffix>`.
Each format is a writer over the Motion (and the job's model, where the format needs the joints'
placements, as BVH's skeleton does; None when the task has no articulated model).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from physanim.models.schema import Model
from physanim.motion.document import Motion


class NotExportable(ValueError):
    """This motion cannot be written in this format (said in words: e.g. a particle has no skeleton)."""


@dataclass(frozen=True)
class Format:
    name: str  # the query value: format=<name>
    suffix: str  # the file name's ending the CLI picks it by, with the dot
    media_type: str
    write: Callable[[Motion, Model | None], bytes]


# the writers import Format from here, so they come after it
from physanim.motion.export import bvh, csv, gltf  # noqa: E402

FORMATS: dict[str, Format] = {f.name: f for f in (  # each writer module adds its Format here, one a line
    csv.FORMAT,
    bvh.FORMAT,
    gltf.GLTF,
    gltf.GLB,
)}
