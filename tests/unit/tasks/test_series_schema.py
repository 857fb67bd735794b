"""The `x-series` schema extension (models/fields.py time_series): the spec fields that hold signals over time
declare their layout, so the studio's curve editor finds them from the schema. Each declaration is checked
against a small spec of its kind: the field has the declared shape, and the Motion carries each signal's series
in the declared group under the declared name, following the signal (a sample moved moves the series there)."""

from typing import Any

import numpy as np
import pytest

from physanim import tasks


def declarations(schema: dict[str, Any]) -> dict[str, dict[str, Any]]:
    """{where: declaration} of every x-series in a schema (its properties and its $defs' properties)."""
    out = {}
    places = {"": schema, **{f"$defs.{k}": v for k, v in schema.get("$defs", {}).items()}}
    for where, node in places.items():
        for name, prop in node.get("properties", {}).items():
            if "x-series" in prop:
                out[f"{where}.{name}".lstrip(".")] = prop["x-series"]
    return out


def test_the_kinds_with_signals_over_time_declare_them_and_no_other_does() -> None:
    found = {kind: declarations(k.spec.model_json_schema()) for kind, k in tasks.KINDS.items()}
    assert found["simulate"] == {"controls": {"layout": "samples", "motion": "forces", "min_samples": 1}}
    assert found["inverse"] == {"trajectory": {"layout": "samples", "motion": "coordinates", "min_samples": 3}}
    assert found["hybrid"] == {
        "motion": {"layout": "columns", "times": "times", "motion": "coordinates", "min_samples": 2},
        "force": {"layout": "columns", "times": "times", "motion": "forces", "min_samples": 2}}
    assert found["tracking"]["$defs.Figure.joints"] == {"layout": "keyframes", "motion": "coordinates",
                                                         "qualified_by": "name", "min_samples": 1}
    # the columns' times field is a sibling list of numbers
    assert tasks.KINDS["hybrid"].spec.model_json_schema()["properties"]["times"]["type"] == "array"
    for kind in ("spacetime", "particle", "jump"):
        assert found[kind] == {}, kind


def at(motion: Any, group: str, name: str, t: float) -> float:
    series = getattr(motion, group)[name]
    return float(np.interp(t, motion.times[:len(series)], series))


SIMULATE = {"kind": "simulate", "model": "pendulum", "duration": 0.6, "dt": 0.002, "contact": False,
            "controls": {"times": [0.0, 0.3, 0.6], "values": {"hinge_motor": [0.0, 2.0, 0.0]}}}
INVERSE = {"kind": "inverse", "model": "pendulum",
           "trajectory": {"times": [0.0, 0.25, 0.5, 0.75], "values": {"hinge": [0.0, 0.3, 0.5, 0.4]}}}
HYBRID = {"kind": "hybrid", "model": "double_pendulum", "times": [0.0, 0.3, 0.6], "dt": 0.002, "contact": False,
          "motion": {"shoulder": [0.0, 0.4, 0.2]}, "force": {"elbow": [0.0, 1.0, 0.0]}}
TRACKING = {"kind": "tracking", "duration": 0.6, "dt": 0.002, "objects": [
    {"type": "figure", "name": "arm", "model": "pendulum", "gains": {"kp": 400, "kd": 40},
     "joints": {"hinge": {"keyframes": [{"time": 0.0, "value": [0.0]}, {"time": 0.3, "value": [0.6]},
                                        {"time": 0.6, "value": [0.6]}], "interpolation": "linear"}}}]}


def points(spec: dict[str, Any], decl: dict[str, Any], field: str) -> dict[str, list[tuple[float, float]]]:
    """{motion series name: [(time, value)]} as the declaration says to read the field (first object for tracking)."""
    if decl["layout"] == "samples":
        s = spec[field]
        return {n: list(zip(s["times"], v, strict=True)) for n, v in s["values"].items()}
    if decl["layout"] == "columns":
        return {n: list(zip(spec[decl["times"]], v, strict=True)) for n, v in spec[field].items()}
    obj = spec["objects"][0]
    return {f"{obj[decl['qualified_by']]}.{n}": [(k["time"], k["value"][0]) for k in path["keyframes"]]
            for n, path in obj[field].items()}


@pytest.mark.parametrize(("spec", "field"), [(SIMULATE, "controls"), (INVERSE, "trajectory"), (HYBRID, "motion"),
                                             (HYBRID, "force"), (TRACKING, "joints")])
def test_each_declared_signal_shows_in_the_motion_where_the_declaration_says(spec: dict, field: str) -> None:
    kind = tasks.KINDS[spec["kind"]]
    schema = kind.spec.model_json_schema()
    decl = next(d for where, d in declarations(schema).items() if where.endswith(field))
    motion = tasks.solve(tasks.parse_spec(spec)).motion
    assert motion.solver.status == "succeeded", motion.solver
    tol = 0.05 if decl["layout"] == "keyframes" else 1e-6  # a tracked joint lags its target a little
    for name, given in points(spec, decl, field).items():
        assert name in getattr(motion, decl["motion"]), (name, decl)
        for t, value in given[1:-1]:  # inside: the ends of a force series sit on the step's midpoint
            assert at(motion, decl["motion"], name, t) == pytest.approx(value, abs=tol), (name, t)
