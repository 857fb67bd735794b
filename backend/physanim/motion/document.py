"""The Motion document: what every task returns and what the page plays.

A player needs nothing else: sample times, generalized coordinates and forces for the plots,
world poses of bodies with their display geometry for the viewport, the solver's own report,
validity figures, and handles (scene points bound to spec fields, which the page lets a person
drag to edit the task and solve again).
"""

from typing import Any, Literal

from pydantic import BaseModel, Field

from physanim.models.geometry import DisplayModel

SolverStatus = Literal["succeeded", "infeasible", "iteration_limit", "cancelled", "failed"]


class BodyTrack(BaseModel):
    """World poses of one body, one row per sample (y up)."""

    position: list[list[float]] = Field(description="[[x, y, z], ...] in metres")
    quaternion: list[list[float]] = Field(description="[[w, x, y, z], ...]")


class SolverReport(BaseModel):
    """What the solver itself said. `status` comes from its return status."""

    name: str = Field(description="solver used, e.g. 'ipopt' or 'seed-sqp'")
    status: SolverStatus
    return_status: str = Field(description="the solver's own words, e.g. IPOPT's 'Solve_Succeeded'")
    iterations: int
    objective: float | None = None
    constraint_violation: float | None = Field(default=None, description="max |c| over equality constraints and bounds")
    wall_time_s: float
    setup_s: float = Field(default=0.0, description="time this job spent building its solver; ~0 when the "
                                                   "engine had the solver of this structure built already")


class Handle(BaseModel):
    """A point in the scene bound to spec fields: dragging it edits the spec."""

    name: str
    label: str = ""
    position: list[float] = Field(description="[x, y, z] in metres, world frame")
    bind: dict[Literal["x", "y", "z"], str] = Field(
        description="world axis -> JSON path of the spec field it sets, e.g. {'x': 'end'} or {'x': 'target.x'}"
    )


class ViolatedConstraint(BaseModel):
    """A constraint that the returned iterate does not satisfy."""

    name: str
    time: float | None = Field(default=None, description="s; None for a constraint not tied to a time")
    size: float = Field(description="amount of violation, in the constraint's units")


class ValidityCheck(BaseModel):
    """One validity figure judged by the house's declared table (motion/checks.py): its unit and, for a
    figure the house knows how to judge, its limit, which side of it is bad, and whether it passed."""

    figure: str = Field(description="the key in `validity`")
    label: str = Field(description="the figure's name in words, its unit suffix dropped")
    value: float | None = Field(description="null: not a number (a figure that could not be computed; it fails its "
                                            "limit)")
    unit: str = Field(default="", description="the value's unit in words ('' for a count or a pure number)")
    limit: float | None = Field(default=None, description="None: the house has no limit for this figure")
    bad: Literal["above", "below"] | None = Field(default=None, description="which side of `limit` fails")
    passed: bool | None = Field(default=None, description="None when there is no limit to judge by")
    meaning: str = Field(default="", description="what failing means, in a sentence")
    severity: Literal["fail", "warn"] | None = Field(
        default=None, description="with a limit: 'fail' (the motion is not what it claims) or 'warn' (expected "
                                  "in some settings; `meaning` says what to do)")


class GraphEdge(BaseModel):
    """A transition of a control graph: from a state to another when its condition holds."""

    source: str
    target: str
    condition: str


class GraphSwitch(BaseModel):
    """A transition taken during the motion."""

    time: float = Field(description="s")
    source: str
    target: str


class GraphTrace(BaseModel):
    """A control graph and the path the motion took through it (for drawing and highlighting)."""

    states: list[str]
    edges: list[GraphEdge]
    state_index: list[int] = Field(description="the active state, an index into `states`, per sample")
    switches: list[GraphSwitch] = Field(description="every transition taken, in time order")


class NetworkNode(BaseModel):
    """A node of a sensor-actuator network."""

    name: str
    kind: Literal["sensor", "hidden", "actuator"]


class NetworkEdge(BaseModel):
    """A weighted connection: the source node's output, times the weight, into the target node's sum."""

    source: str
    target: str
    weight: float


class NetworkTrace(BaseModel):
    """A sensor-actuator network and its nodes' outputs over the motion (for drawing, lighting and editing:
    the numbers are the network's own, as a spec's `network` takes them)."""

    nodes: list[NetworkNode]
    edges: list[NetworkEdge]
    activity: list[list[int]] = Field(description="per node (in `nodes` order), its output, 0 or 1, per sample")
    hidden: int
    weights: list[list[float]] = Field(description="rows: hidden then actuator nodes; columns: every node")
    thresholds: list[float]
    delays: list[float] = Field(description="s")
    hysteresis: float


class SurfaceTrace(BaseModel):
    """A deforming body (a mass-spring fish): its nodes are bodies of the Motion (`bodies[node]`), and this
    says how to draw the skin between them and which springs are muscles."""

    nodes: list[str] = Field(description="node names, in the order `faces` index them")
    faces: list[tuple[int, int, int]] = Field(description="triangles of the surface, counter-clockwise from outside")
    muscles: list[tuple[str, int, int]] = Field(description="(muscle, node a, node b); its activation over time is "
                                                            "the force series `muscle:<name>` (0 to 1)")


class ControlPoints(BaseModel):
    """The control points of a control-point (B-spline) spacetime solution: each coordinate is, phase by
    phase, a cubic B-spline; its control point j sits on a plot at its Greville abscissa (the mean of its
    knots). Dragging one on the page asks the curve to pass through the new value at that time (a `pose`
    constraint, a keyframe), and re-solves."""

    times: list[float] = Field(description="s: each control point's Greville abscissa, phase after phase")
    phase: list[int] = Field(description="the phase of each control point")
    coordinates: dict[str, list[float]] = Field(description="coordinate name -> each control point's value")


class Seam(BaseModel):
    """An instant where one part of a composed motion meets the next (a clip and a transition)."""

    time: float = Field(description="s")
    label: str


class Ghost(BaseModel):
    """Another motion over the same sample times, drawn faint beside the result (a baseline it is
    compared with)."""

    name: str
    label: str = ""
    coordinates: dict[str, list[float]] = Field(description="one value per sample of the Motion")
    forces: dict[str, list[float]] = Field(default_factory=dict, description="what this motion needs, per sample")
    bodies: dict[str, BodyTrack]


class Motion(BaseModel):
    """The result of every task."""

    kind: str = Field(description="the task kind that produced it")
    times: list[float] = Field(description="sample times (s)")
    coordinates: dict[str, list[float]] = Field(description="generalized coordinates, one value per sample")
    forces: dict[str, list[float]] = Field(description="applied generalized forces/torques, one value per sample")
    bodies: dict[str, BodyTrack]
    model: DisplayModel
    solver: SolverReport
    validity: dict[str, float | None] = Field(default_factory=dict, description="physical-consistency figures "
                                              "(null: not a number, a figure that could not be computed)")
    checks: list[ValidityCheck] = Field(default_factory=list, description="each validity figure with its unit and, "
                                        "where the house has one, its limit and verdict (a succeeded job keeps "
                                        "its status when a check fails; the check says so)")
    handles: list[Handle] = Field(default_factory=list)
    violated_constraints: list[ViolatedConstraint] = Field(default_factory=list)
    graph: GraphTrace | None = Field(default=None, description="the control graph and its active state over "
                                     "time, for motions a control graph made")
    network: NetworkTrace | None = Field(default=None, description="the sensor-actuator network and its nodes' "
                                         "outputs over time, for motions a network made")
    surface: SurfaceTrace | None = Field(default=None, description="the skin and muscles of a deforming body, "
                                         "for motions of a mass-spring body")
    control_points: ControlPoints | None = Field(default=None, description="the control points of a "
                                                 "control-point (bspline) spacetime solution")
    seams: list[Seam] = Field(default_factory=list, description="where the parts of a composed motion meet")
    ghosts: list[Ghost] = Field(default_factory=list, description="baselines drawn beside the result")
    solver_state: dict[str, Any] | None = Field(
        default=None, description="what the solve found beside the motion: the structure it solved and whether "
                                  "it was warm-started, a tuned controller, a skill table, a graph's numbers (what a "
                                  "later job warm-starts from stays on the server, beside the result)")
