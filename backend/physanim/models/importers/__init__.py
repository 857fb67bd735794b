"""Models in: MJCF and URDF files become physanim Models, with warnings for what does not carry over.

`import_model(format, text)` is the one entry point (the API, the CLI); docs/models.md says what
carries over and how the figure is oriented.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal

import numpy as np

from physanim.models.schema import Model

Format = Literal["mjcf", "urdf"]
MAX_BYTES = 2 * 1024 * 1024  # a humanoid's MJCF is ~20 kB; anything near this is not a model we can use
Contacts = dict[str, list[list[float]]]


class ModelImportError(ValueError):
    """The file cannot be imported; the message names the line or the element and what is wrong."""


@dataclass
class Imported:
    """An imported model, what did not carry over, and how the file's frames map to the model's.

    `coordinates` maps each of the file's joints to physanim's joint (or, for a piece of a planar joint,
    its coordinate); a 1-DOF coordinate of physanim's is `signs[joint] * (the file's - zeros[joint])` (sign 1
    where not given); `up` is the rotation applied to every frame's basis (the file's up to +y)."""

    model: Model
    warnings: list[str] = field(default_factory=list)
    coordinates: dict[str, str] = field(default_factory=dict)
    zeros: dict[str, float] = field(default_factory=dict)
    signs: dict[str, float] = field(default_factory=dict)
    up: np.ndarray = field(default_factory=lambda: np.eye(3))


def import_model(format: Format, text: str, *, name: str | None = None, contacts: Contacts | None = None,
                 path: Path | None = None) -> Imported:
    """The file's text as a physanim Model. `path`, when the text was read from a file, lets the parser find
    files it includes. Raises ModelImportError for a file it cannot use."""
    if len(text.encode()) > MAX_BYTES:
        raise ModelImportError(f"the file has {len(text.encode())} bytes; at most {MAX_BYTES} are accepted")
    from pydantic import ValidationError

    _well_formed(text, path)
    if format == "mjcf":
        from physanim.models.importers.mjcf import read_mjcf as read
    elif format == "urdf":
        from physanim.models.importers.urdf import read_urdf as read
    else:
        raise ModelImportError(f"unknown format {format!r}: give 'mjcf' or 'urdf'")
    try:
        translated, warnings, up = read(text, name=name, contacts=contacts, path=path)
    except ValidationError as error:
        first = error.errors()[0]
        where = ".".join(str(p) for p in first["loc"])
        raise ModelImportError(f"the imported model is not valid at {where}: {first['msg']}") from None
    except ModelImportError:
        raise
    except ValueError as error:
        raise ModelImportError(str(error)) from None
    return Imported(translated.model, warnings, translated.coordinates, translated.zeros, translated.signs, up)


def _well_formed(text: str, path: Path | None) -> None:
    """Malformed XML (a truncated file) is named by its line and column before either parser sees it."""
    from xml.etree import ElementTree as ET

    try:
        ET.fromstring(text)
    except ET.ParseError as error:
        line, column = error.position
        raise ModelImportError(f"the XML is malformed at line {line}, column {column}: "
                               f"{str(error).split(':')[0]}") from None
