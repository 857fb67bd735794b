"""The Motion every task returns (document), its one builder for articulated figures (build), the
builder for mass-spring bodies (mass_spring), its
packed binary form (packing), and the house's judgement of its validity figures (checks)."""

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
    ValidityCheck,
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
    "ValidityCheck",
    "ViolatedConstraint",
]
