"""Tracking: servos against the exact responses their gains predict, computed torque, carrying, formations."""

import json
from pathlib import Path

import numpy as np
import pytest

from physanim.motion import Motion
from physanim.tasks import tracking

EXAMPLES = Path(__file__).resolve().parents[3] / "examples"


def track(data: dict) -> Motion:
    return tracking.solve(tracking.TrackingSpec.model_validate(data)).motion


def particle_step(kp: float, kd: float, mass: float = 2.0, gravity: float = -9.81) -> dict:
    return {"kind": "tracking", "duration": 4.0, "dt": 1e-3, "gravity": gravity, "objects": [
        {"type": "particle", "name": "p", "mass": mass, "start": [0, 0, 0], "servo": {"kp": kp, "kd": kd},
         "target": {"keyframes": [{"time": 0, "value": [1.0, 0.5, -0.25]}]}}]}


def second_order_step(t: np.ndarray, wn: float, zeta: float) -> np.ndarray:
    """Unit step response of x'' + 2 zeta wn x' + wn^2 x = wn^2, from rest at 0."""
    if zeta < 1:
        wd = wn * np.sqrt(1 - zeta**2)
        return 1 - np.exp(-zeta * wn * t) * (np.cos(wd * t) + zeta * wn / wd * np.sin(wd * t))
    if zeta == 1:
        return 1 - np.exp(-wn * t) * (1 + wn * t)
    r1, r2 = -wn * (zeta - np.sqrt(zeta**2 - 1)), -wn * (zeta + np.sqrt(zeta**2 - 1))
    return 1 + (r2 * np.exp(r1 * t) - r1 * np.exp(r2 * t)) / (r1 - r2)


@pytest.mark.parametrize("zeta", [0.2, 1.0, 2.5])
def test_pd_particle_settles_with_the_damping_its_gains_predict(zeta: float) -> None:
    mass, kp = 2.0, 50.0
    kd = 2 * zeta * np.sqrt(kp * mass)  # damping ratio kd / (2 sqrt(kp m))
    motion = track(particle_step(kp, kd, mass))
    t = np.array(motion.times)
    expected = second_order_step(t, np.sqrt(kp / mass), zeta)
    for axis, goal in zip("xyz", [1.0, 0.5, -0.25], strict=True):  # the servo holds its weight: y is no different
        np.testing.assert_allclose(motion.coordinates[f"p.{axis}"], goal * expected, atol=1e-8)
    x = np.array(motion.coordinates["p.x"])
    overshoot = x.max() - 1.0
    if zeta < 1:  # the textbook overshoot exp(-zeta pi / sqrt(1 - zeta^2))
        assert overshoot == pytest.approx(np.exp(-zeta * np.pi / np.sqrt(1 - zeta**2)), rel=1e-3)
    else:
        assert overshoot <= 1e-12
    error = np.array(motion.forces["error:p"])
    assert error[0] == pytest.approx(np.linalg.norm([1.0, 0.5, -0.25]))
    assert motion.validity["p.final_error_m"] == pytest.approx(error[-1])


def reference_spec(controller: str = "computed_torque", kp: float = 400.0, kd: float = 40.0, **q0: float) -> dict:
    spec = json.loads((EXAMPLES / "tracking_reference.json").read_text())
    arm = spec["objects"][0]
    arm.update(controller=controller, gains={"kp": kp, "kd": kd}, q0=q0)
    return spec


def test_computed_torque_tracks_the_double_pendulum_reference() -> None:
    motion = track(reference_spec())
    assert motion.solver.status == "succeeded"
    assert motion.validity["arm.max_error_rad"] < 1e-3
    assert motion.validity["arm.max_error_rad"] < 1e-5  # the model is exact: only RK4's error at 1 ms is left
    torques = np.abs([motion.forces["arm.shoulder_motor"], motion.forces["arm.elbow_motor"]])
    assert torques.max() < 50.0  # never clipped by the motors' limits


def test_computed_torque_error_decays_as_its_gains_predict() -> None:
    """Off its reference by 0.02 rad at the shoulder, the error obeys e'' + kd e' + kp e = 0 (critically damped),
    as long as the motors do not saturate."""
    wn = 10.0
    motion = track(reference_spec(kp=wn**2, kd=2 * wn, shoulder=0.02))
    torques = np.abs([motion.forces["arm.shoulder_motor"], motion.forces["arm.elbow_motor"]])
    assert torques.max() < 50.0
    t = np.array(motion.times)
    predicted = 0.02 * (1 + wn * t) * np.exp(-wn * t)
    np.testing.assert_allclose(motion.forces["error:arm"], predicted, atol=1e-6)
    assert motion.validity["arm.final_error_rad"] < 1e-3


def test_without_the_feed_forward_a_joint_servo_lags_far_behind() -> None:
    """The same reference under a joint PD servo (gravity compensated) of comparable stiffness misses by far more."""
    motion = track(reference_spec(controller="pd", kp=400.0, kd=40.0))
    assert motion.validity["arm.max_error_rad"] > 1e-2


def test_a_reference_motion_is_tracked_like_its_keyframes() -> None:
    """Joint trajectories given as samples (e.g. another job's Motion) are tracked as well."""
    first = track(reference_spec())
    spec = reference_spec()
    arm = spec["objects"][0]
    del arm["joints"]
    arm["reference"] = {"times": first.times, "coordinates": {n.removeprefix("arm."): v
                                                              for n, v in first.coordinates.items()}}
    motion = track(spec)
    assert motion.validity["arm.max_error_rad"] < 1e-3
    np.testing.assert_allclose(motion.coordinates["arm.elbow"], first.coordinates["arm.elbow"], atol=1e-3)


def test_two_arms_carry_a_bar_and_sag_by_its_weight_over_their_stiffness() -> None:
    """Cartesian servos with gravity compensation of the arms' own weight: at rest, each hand carries half the
    bar, so it hangs below its target by (m_bar g / 2) / kp."""
    spec = json.loads((EXAMPLES / "tracking_carry.json").read_text())
    spec["duration"] = 6.0
    motion = track(spec)
    kp = spec["objects"][0]["gains"]["kp"]
    sag = 1.0 * 9.81 / 2 / kp
    for arm in ("left", "right"):
        assert motion.validity[f"{arm}.final_error_m"] == pytest.approx(sag, rel=0.01)
    assert motion.validity["attach0.max_stretch_m"] < 0.01  # the grasps hold
    bar_y = motion.bodies["bar.bar"].position[-1][1]
    assert bar_y == pytest.approx(1.2 - sag, abs=2e-3)  # the bar went up with the hands


def crossing(separation: bool) -> dict:
    """Two particles swap places along the same line: they meet half-way unless they keep apart."""
    def path(a: float, b: float) -> dict:
        return {"keyframes": [{"time": 0, "value": [a, 1, 0]}, {"time": 2, "value": [b, 1, 0]}]}
    rules = [{"type": "separation", "radius": 0.6, "stiffness": 400}] if separation else []
    return {"kind": "tracking", "duration": 3.0, "coordination": rules, "objects": [
        {"type": "particle", "name": "a", "start": [-1, 1, 0], "target": path(-1, 1), "servo": {"kp": 30, "kd": 8}},
        {"type": "particle", "name": "b", "start": [1, 1, 0.01], "target": path(1, -1), "servo": {"kp": 30, "kd": 8}}]}


def test_separation_keeps_particles_from_colliding() -> None:
    apart = track(crossing(True))
    assert apart.validity["min_separation_m"] > 0.3
    together = track({**crossing(False), "coordination": [
        {"type": "separation", "radius": 0.6, "stiffness": 0}]})
    assert together.validity["min_separation_m"] < 0.05


def test_a_formation_follows_its_leader_at_its_offsets() -> None:
    spec = json.loads((EXAMPLES / "tracking_formation.json").read_text())
    spec["duration"] = 8.0  # the leader's path ends at 5 s: let everyone settle
    motion = track(spec)
    leader_end = np.array(spec["objects"][0]["target"]["keyframes"][-1]["value"])
    for member, offset in spec["coordination"][0]["offsets"].items():
        end = np.array(motion.bodies[f"{member}.mass"].position[-1])
        np.testing.assert_allclose(end, leader_end + offset, atol=5e-3)
    assert motion.validity["min_separation_m"] > 0.4
    assert {h.name for h in motion.handles} == {f"leader.target.{k}" for k in range(4)}
    assert motion.handles[1].bind == {"x": "objects.0.target.keyframes.1.value.0",
                                      "y": "objects.0.target.keyframes.1.value.1",
                                      "z": "objects.0.target.keyframes.1.value.2"}


def test_the_targets_are_a_ghost_beside_what_tracked_them() -> None:
    """The formation's particles: the ghost puts each at its target (the leader on its keyframed path, each
    member at the leader's target plus its offset) at the Motion's samples, posed through the scene; a
    joint servo's arm: its target pose is its keyframes' curve; a cartesian arm's target is a point, not a
    pose, and no ghost (its keyframes are handles)."""
    spec = json.loads((EXAMPLES / "tracking_formation.json").read_text())
    motion = track(spec)
    (ghost,) = motion.ghosts
    assert ghost.name == "targets" and len(ghost.coordinates["leader.x"]) == len(motion.times)
    keyframes, on_samples = spec["objects"][0]["target"]["keyframes"], 0
    for key in keyframes:  # the ghost passes through the leader's keyframes, where a sample falls on them
        k = int(np.argmin(np.abs(np.asarray(motion.times) - key["time"])))
        if abs(motion.times[k] - key["time"]) < 1e-9:
            leader = [ghost.coordinates[f"leader.{a}"][k] for a in "xyz"]
            np.testing.assert_allclose(leader, key["value"], atol=1e-9)
            for member, offset in spec["coordination"][0]["offsets"].items():
                at = [ghost.coordinates[f"{member}.{a}"][k] for a in "xyz"]
                np.testing.assert_allclose(at, np.add(key["value"], offset), atol=1e-9)
                np.testing.assert_allclose(ghost.bodies[f"{member}.mass"].position[k], at, atol=1e-9)
            on_samples += 1
    assert on_samples >= 3  # the keyframes fall on samples: the checks above ran
    lag = max(abs(a - b) for a, b in zip(ghost.coordinates["leader.x"], motion.coordinates["leader.x"], strict=True))
    assert lag > 0.01  # the servo lags its target: the ghost is not the motion
    arm = reference_spec("pd", kp=5.0, kd=1.0)  # a weak servo, far from its targets
    slack = track(arm)
    (pose,) = slack.ghosts
    t = np.asarray(slack.times)
    hits = 0
    for joint, path in arm["objects"][0]["joints"].items():
        for key in path["keyframes"]:
            k = int(np.argmin(np.abs(t - key["time"])))
            if abs(t[k] - key["time"]) < 1e-9:
                assert pose.coordinates[f"arm.{joint}"][k] == pytest.approx(key["value"][0], abs=1e-9)
                hits += 1
    assert hits >= 6  # the keyframes fall on samples: the check above ran
    assert max(abs(a - b) for a, b in zip(pose.coordinates["arm.shoulder"], slack.coordinates["arm.shoulder"],
                                          strict=True)) > 0.3
    carry = json.loads((EXAMPLES / "tracking_carry.json").read_text())
    assert track(carry).ghosts == []
