"""The Motion every task returns (document), its one builder for articulated figures (build), the
builder for mass-spring bodies (mass_spring), and its
packed binary form (packing)."""

from physanim.motion.document import (
    BodyTrack,
    ControlPoints,
    Ghost,
    GraphEdge,
    GraphSwitch,
    GraphTrace,
    Handle,
    Motion,
    NetworkEdge,
    NetworkNode,
    NetworkTrace,
    Seam,
    SolverReport,
    SolverStatus,
    SurfaceTrace,
    ViolatedConstraint,
)

__all__ = [
    "BodyTrack",
    "ControlPoints",
    "Ghost",
    "GraphEdge",
    "GraphSwitch",
    "GraphTrace",
    "Handle",
    "Motion",
    "NetworkEdge",
    "NetworkNode",
    "NetworkTrace",
    "Seam",
    "SolverReport",
    "SolverStatus",
    "SurfaceTrace",
    "ViolatedConstraint",
]
