"""Tests of the Meltran II model (meltran_viz.robot): IK/FK, mass and CoM, sensor head, RNEA torques."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from meltran_viz.errors import MeltranError, ModelError, ParameterError, UnreachableError
from meltran_viz.resources import urdf_path
from meltran_viz.robot import LEGS, MeltranModel

G = 9.81  # [m/s^2] Pinocchio's default gravity
COM_RADIUS = 0.005  # [m] the CoM stays within this distance of the hip (§3: "always near the hip")


@pytest.fixture(scope="module")
def robot() -> MeltranModel:
    return MeltranModel()


def _workspace() -> list[tuple[float, float]]:
    """Sole (dx, depth) [m] relative to the hip the walk needs: steps up to 0.16 m, +-4 cm stairs,
    hip 0.23-0.27 m above the support foot, i.e. sole 0.19-0.31 m below the hip."""
    return [(dx, h) for dx in np.linspace(-0.16, 0.16, 17) for h in np.linspace(0.19, 0.31, 13)]


def test_ik_fk_round_trip_over_workspace(robot: MeltranModel) -> None:
    """configuration() then frame_positions() returns the hip, both soles and the pitch to 1e-9, feet flat,
    at every workspace point within the leg's reach (none is refused by a joint limit)."""
    r_min, r_max = robot.reach
    solved = 0
    for pitch in np.radians([-2.0, 0.0, 2.0]):
        for dx, h in _workspace():
            hip = (0.3, 0.25)
            left, right = (hip[0] + dx, hip[1] - h), (hip[0] - 0.5 * dx, hip[1] - 0.24)
            if math.hypot(dx, h - robot.ankle_height) > r_max:
                continue
            q = robot.configuration(hip, float(pitch), left, right)
            fp = robot.frame_positions(q)
            for key, want in (("hip", hip), ("left_sole", left), ("right_sole", right)):
                assert fp[key] == pytest.approx(want, abs=1e-9), key
            assert q[2] == pytest.approx(pitch, abs=1e-12)
            for side in LEGS:
                rot = robot.data.oMf[robot.model.getFrameId(f"{side}_sole")].rotation
                assert np.allclose(rot, np.eye(3), atol=1e-9)
            solved += 1
    assert solved > 300


@settings(max_examples=60, deadline=None)
@given(
    st.tuples(st.floats(-1.2, 0.4), st.floats(0.15, 2.0), st.floats(-0.9, 0.9)),
    st.floats(-0.05, 0.05),
)
def test_fk_then_ik_recovers_the_joint_angles(robot: MeltranModel, angles: tuple, pitch: float) -> None:
    """For joint angles within limits with the knee bent forward and the foot flat, FK then IK gives back
    the same configuration (one consistent knee-forward branch)."""
    hip_q, knee, _ = angles
    q = np.zeros(robot.nq)
    q[:3] = (0.1, 0.3, pitch)
    for leg in robot.legs.values():
        q[list(leg.q_index)] = (hip_q, knee, -(pitch + hip_q + knee))
    fp = robot.frame_positions(q)
    q_back = robot.configuration(fp["hip"], pitch, fp["left_sole"], fp["right_sole"], check_limits=False)
    assert np.allclose(q_back, q, atol=1e-7)


@pytest.mark.parametrize(
    ("left", "right", "bad", "words"),
    [
        ((0.0, -0.10), (0.0, 0.0), "left", "distance"),  # too far: ankle 0.32 m below the hip
        ((0.0, 0.0), (0.0, 0.15), "right", "distance"),  # too close: ankle 0.07 m below the hip
        ((0.0, 0.0), (0.21, 0.15), "right", "hip_pitch"),  # reachable, but the hip would swing past its limit
    ],
)
def test_unreachable_targets_raise(robot: MeltranModel, left: tuple, right: tuple, bad: str, words: str) -> None:
    """Targets out of reach or past a joint limit raise UnreachableError naming the leg and the cause."""
    with pytest.raises(UnreachableError, match=f"{bad} leg.*{words}"):
        robot.configuration((0.0, 0.25), 0.0, left, right)


def test_mass_and_dimensions_come_from_the_model(robot: MeltranModel) -> None:
    """Total mass is 4.7 kg; d is half the 8 cm foot; the sensor head is 0.30 m ahead of the hip, below it."""
    assert robot.mass == pytest.approx(4.7, abs=1e-6)
    masses = [inertia.mass for inertia in robot.model.inertias]
    assert sum(masses) == pytest.approx(4.7, abs=1e-6)
    assert robot.d == pytest.approx(0.04, abs=1e-12)
    assert robot.sensor_offset[0] == pytest.approx(0.30, abs=1e-12)
    assert 0.0 < robot.sensor_offset[1] < 0.1
    assert robot.thigh + robot.shank + robot.ankle_height == pytest.approx(0.31, abs=1e-12)
    assert robot.nq == 9 and len(robot.joint_names) == 6


def test_link_inertias_are_physical(robot: MeltranModel) -> None:
    """Every link inertia is positive definite and obeys the triangle inequality of principal moments."""
    for inertia in robot.model.inertias[1:]:
        eig = np.linalg.eigvalsh(inertia.inertia)
        assert eig.min() > 0
        assert eig[0] + eig[1] >= eig[2] - 1e-15


def _step(robot: MeltranModel, frac: float) -> np.ndarray:
    """Nominal step on the left foot at x=0: hip -6..+6 cm, swing sole -12..+12 cm lifted up to 3 cm."""
    hip = (-0.06 + 0.12 * frac, 0.25)
    swing = (-0.12 + 0.24 * frac, 0.03 * math.sin(math.pi * frac))
    return robot.configuration(hip, 0.0, (0.0, 0.0), swing)


def test_com_stays_near_the_hip(robot: MeltranModel) -> None:
    """The CoM is within COM_RADIUS of the hip standing and all along a nominal step (§3)."""
    poses = [robot.standing(0.0, 0.0), *(_step(robot, f) for f in np.linspace(0.0, 1.0, 21))]
    for q in poses:
        assert math.hypot(*robot.com_offset(q)) < COM_RADIUS
        com, hip = robot.com(q), robot.frame_positions(q)["hip"]
        assert math.hypot(com[0] - hip[0], com[2] - hip[1]) < COM_RADIUS


def _ground_hit(robot: MeltranModel, hip: tuple[float, float], pitch: float) -> tuple[float, float]:
    """(x [m] where the sensor ray meets the ground z=0, range y_sens [m])."""
    pose = robot.sensor_pose(hip, pitch)
    y_sens = -pose.origin[1] / pose.down[1]
    return pose.origin[0] + y_sens * pose.down[0], y_sens


def test_sensor_ray_meets_ground_as_eq7(robot: MeltranModel) -> None:
    """Pitch 0: the ray meets flat ground 0.30 m ahead of the hip. Pitch 1 deg: it meets it at
    x_h + S_x - (S_y + y_sens) theta (eq 7) to first order, and eq (8) gives the ground height."""
    x_hit, y_sens = _ground_hit(robot, (0.5, 0.25), 0.0)
    assert x_hit == pytest.approx(0.5 + 0.30, abs=1e-9)
    s_x, s_y = robot.sensor_offset
    assert y_sens == pytest.approx(0.25 - s_y, abs=1e-12)
    theta = math.radians(1.0)
    x_hit, y_sens = _ground_hit(robot, (0.5, 0.25), theta)
    eq7 = 0.5 + s_x - (s_y + y_sens) * theta
    eq8 = 0.25 - y_sens - s_y - s_x * theta
    assert abs(x_hit - eq7) < theta**2  # second-order remainder, 3e-4 m
    assert abs(x_hit - (0.5 + s_x)) > 10 * theta**2  # the correction term matters
    assert abs(eq8) < theta**2


@settings(max_examples=50, deadline=None)
@given(st.floats(-1.0, 1.0), st.floats(0.1, 0.4), st.floats(-0.1, 0.1))
def test_sensor_pose_matches_model_frame(robot: MeltranModel, x: float, z: float, pitch: float) -> None:
    """The closed-form sensor_pose equals the sensor_head frame of the full FK (origin and -z axis)."""
    q = np.zeros(robot.nq)
    q[:3] = (x, z, pitch)
    frame = robot.model.getFrameId("sensor_head")
    pin.framesForwardKinematics(robot.model, robot.data, q)
    placement = robot.data.oMf[frame]
    pose = robot.sensor_pose(robot.hip_position(q), pitch)
    assert pose.origin == pytest.approx((placement.translation[0], placement.translation[2]), abs=1e-12)
    down = -placement.rotation[:, 2]
    assert pose.down == pytest.approx((down[0], down[2]), abs=1e-12)


def _gravity_torques_by_hand(robot: MeltranModel, q: np.ndarray, support: str) -> np.ndarray:
    """Static torques from link masses and world CoMs: a support-leg joint holds g * sum m_i (x_i - x_j)
    of every link above it (nearer the body); a swing-leg joint holds -g * sum m_i (x_i - x_j) below it."""
    model, data = robot.model, robot.data
    pin.forwardKinematics(model, data, q)
    links = [(model.inertias[i].mass, (data.oMi[i] * model.inertias[i].lever)[0]) for i in range(1, model.njoints)]
    tau = np.zeros(6)
    for leg in robot.legs.values():
        for k, jid in enumerate(leg.joint_ids):
            x_j = data.oMi[jid].translation[0]
            below = set(leg.joint_ids[k:])
            side = [(m, x) for i, (m, x) in enumerate(links, start=1) if (i in below) != (leg.name == support)]
            sign = 1.0 if leg.name == support else -1.0
            tau[robot.joint_names.index(model.names[jid])] = sign * G * sum(m * (x - x_j) for m, x in side)
    return tau


@pytest.mark.parametrize("support", LEGS)
@pytest.mark.parametrize("frac", [0.0, 0.3, 0.7, 1.0])
def test_static_torques_match_hand_calculation(robot: MeltranModel, support: str, frac: float) -> None:
    """v = a = 0: RNEA joint torques equal the lever-arm sums of link weights; the ZMP is under the CoM and
    the ground carries the whole weight."""
    q = _step(robot, frac)
    if support == "right":  # mirror: right foot supports, left swings
        q = robot.configuration(robot.hip_position(q), 0.0, robot.frame_positions(q)["right_sole"], (0.0, 0.0))
    zero = np.zeros(robot.model.nv)
    tau = robot.joint_torques(q, zero, zero, support)
    assert tau == pytest.approx(_gravity_torques_by_hand(robot, q, support), abs=1e-9)
    assert robot.zmp(q, zero, zero, support) == pytest.approx(robot.com(q)[0], abs=1e-9)
    fx, fz, _ = robot.contact_wrench(q, zero, zero, support)
    assert (fx, fz) == pytest.approx((0.0, robot.mass * G), abs=1e-9)


@settings(max_examples=50, deadline=None)
@given(st.lists(st.floats(-2.0, 2.0), min_size=18, max_size=18), st.sampled_from(LEGS))
def test_dynamic_zmp_matches_centroidal_momentum(robot: MeltranModel, va: list, support: str) -> None:
    """For any motion, the ZMP from the RNEA contact wrench equals the one from Newton-Euler on the whole
    robot: x_c - ((z_c - z_sole) F_x + dL_y/dt) / F_z with F = m (c'' + g)."""
    q = _step(robot, 0.4)
    v, a = np.array(va[:9]), np.array(va[9:])
    model, data = robot.model, robot.data
    pin.centerOfMass(model, data, q, v, a)
    c, ddc = data.com[0].copy(), data.acom[0].copy()
    dl_y = pin.computeCentroidalMomentumTimeVariation(model, data, q, v, a).angular[1]
    fx, fz = robot.mass * ddc[0], robot.mass * (ddc[2] + G)
    sole_z = robot.frame_positions(q)[f"{support}_sole"][1]
    want = c[0] - ((c[2] - sole_z) * fx + dl_y) / fz
    assert robot.zmp(q, v, a, support) == pytest.approx(want, abs=1e-9)


def test_zmp_refuses_a_lifting_foot(robot: MeltranModel) -> None:
    """When the body accelerates down faster than gravity the ground cannot pull: zmp raises."""
    zero, a = np.zeros(robot.model.nv), np.zeros(robot.model.nv)
    a[1] = -2.0 * G
    with pytest.raises(MeltranError, match="lifts"):
        robot.zmp(robot.standing(0.0, 0.0), zero, a, "left")


def test_bad_support_and_missing_frame(robot: MeltranModel, tmp_path: Path) -> None:
    """An unknown support foot is a ParameterError; a URDF without the sensor_head frame is a ModelError."""
    zero = np.zeros(robot.model.nv)
    with pytest.raises(ParameterError, match="support"):
        robot.joint_torques(robot.standing(0.0, 0.0), zero, zero, "middle")
    broken = tmp_path / "broken.urdf"
    broken.write_text(urdf_path().read_text().replace('"sensor_head"', '"sonar"'))
    with pytest.raises(ModelError, match="sensor_head"):
        MeltranModel(broken)
    with pytest.raises(ModelError, match="no such file"):
        MeltranModel(tmp_path / "absent.urdf")


def test_model_loads_into_viser(robot: MeltranModel) -> None:
    """The visual model loads into a viser scene through Pinocchio's ViserVisualizer and displays a pose."""
    viser = pytest.importorskip("viser")
    from pinocchio.visualize import ViserVisualizer

    server = viser.ViserServer(host="127.0.0.1", port=0, verbose=False)
    try:
        viz = ViserVisualizer(robot.model, robot.collision_model, robot.visual_model)
        viz.initViewer(viewer=server)
        viz.loadViewerModel()
        viz.display(_step(robot, 0.5))
        names = [g.name for g in robot.visual_model.geometryObjects]
        assert len(names) > 20
        assert all(f"pinocchio/visual/{name}" in viz.frames for name in names)
    finally:
        server.stop()


def test_threads_sharing_one_model_get_their_own_workspace() -> None:
    """Browser sessions share one model: forward kinematics from several threads at once stays exact."""
    import threading

    model = MeltranModel()
    poses = [((0.01 * k, 0.25), 0.0, (0.01 * k - 0.05, 0.0), (0.01 * k + 0.05, 0.0)) for k in range(8)]
    expected = [model.frame_positions(model.configuration(*pose))["left_sole"] for pose in poses]
    wrong: list[int] = []

    def work(k: int) -> None:
        for _ in range(1500):
            got = model.frame_positions(model.configuration(*poses[k]))["left_sole"]
            if abs(got[0] - expected[k][0]) > 1e-9 or abs(got[1] - expected[k][1]) > 1e-9:
                wrong.append(k)

    threads = [threading.Thread(target=work, args=(k,)) for k in range(len(poses))]
    for t in threads:
        t.start()
    for t in threads:
        t.join(timeout=60)
    assert not wrong


@pytest.mark.parametrize("kind", ["upright", "mixed", "tilted", "empty"])
def test_sensor_poses_are_sensor_pose_bit_for_bit(kind: str) -> None:
    """MeltranModel.sensor_poses gives, at every instant, exactly sensor_pose's origin and beam direction:
    with the body upright throughout (the scalar path), partly tilted, tilted throughout, and for no instant."""
    model = MeltranModel()
    rng = np.random.default_rng(4)
    n = 0 if kind == "empty" else 40
    hips = np.column_stack((rng.uniform(-0.4, 2.0, n), rng.uniform(0.2, 0.5, n)))
    pitch = {"upright": np.zeros(n), "tilted": rng.uniform(-0.1, 0.1, n), "empty": np.zeros(0)}.get(
        kind, np.where(rng.random(n) < 0.5, 0.0, rng.uniform(-0.1, 0.1, n))
    )
    origins, downs = model.sensor_poses(hips, pitch)
    assert origins.shape == downs.shape == (n, 2)
    for i, (hip, p) in enumerate(zip(hips.tolist(), pitch.tolist(), strict=True)):
        pose = model.sensor_pose((hip[0], hip[1]), p)
        assert (tuple(origins[i]), tuple(downs[i])) == (pose.origin, pose.down)
