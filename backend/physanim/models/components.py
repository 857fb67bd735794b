"""Tuples of numbers whose places have names: a point's x, y, z, a quaternion's w, x, y, z.

JSON Schema has no names for the places of a tuple (`prefixItems`); each place's `title` is the
standard way to say them, so a generated form labels a point's fields x, y, z instead of 0, 1, 2.
`components("xyz", Length)` is `tuple[Length, Length, Length]` to pydantic, with the titles in the schema.
"""

from collections.abc import Iterable
from typing import Annotated, Any

from pydantic import Field


def components(names: Iterable[str], number: Any = float) -> Any:
    """tuple[number, ...] with one place per name, each place titled by its name in the JSON schema."""
    return tuple[tuple(Annotated[number, Field(title=n)] for n in names)]  # type: ignore[misc]
