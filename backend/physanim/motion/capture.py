"""A motion given as a BVH clip in a spec: the text, how its joints are called in the model, its length unit.

Specs take it where they take sampled coordinates (an inverse task's trajectory, a tracking figure's
reference) and turn it into those samples when they are validated; motion/bvh_read.py says how channels
become coordinates. What does not fit the model is a ValidationError at `bvh` or `mapping`, in words.
"""

from __future__ import annotations

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from physanim.models.checks import FieldErrors
from physanim.models.schema import Model
from physanim.motion.bvh_read import BvhError, coordinates, read_bvh


class MotionCapture(BaseModel):
    """A motion given as a BVH clip (a motion-capture file, or physanim's own BVH export), its joints mapped
    onto the model's by name."""

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False)

    bvh: str = Field(min_length=1, max_length=50_000_000, description="the BVH file's text")
    mapping: dict[str, str] = Field(default_factory=dict, description="BVH joint name -> model joint name, for "
                                    "the joints called otherwise in the clip; other BVH joints match by name, and "
                                    "BVH joints no model joint takes are ignored")
    scale: float = Field(default=1.0, gt=0.0, le=1e3, description="metres per BVH length unit (0.01 for a clip "
                         "in centimetres)")

    def coordinates(self, model: Model) -> tuple[np.ndarray, dict[str, np.ndarray]]:
        """(times, {coordinate: values}) of the model over the clip's frames, frame k at k * Frame Time."""
        try:
            return coordinates(read_bvh(self.bvh), model, self.mapping, self.scale)
        except BvhError as error:
            errors = FieldErrors()
            # value_error: the 422's sentence then does not repeat the input (the whole clip)
            errors.add((error.part,), self.mapping if error.part == "mapping" else "", "value_error", str(error))
            errors.raise_if_any("MotionCapture")
            raise  # unreachable: raise_if_any raised
