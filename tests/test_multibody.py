"""Physics of the multibody plant (contacts.py, multibody.py) against closed-form answers."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from meltran_viz import plant as plant_module
from meltran_viz import simulate
from meltran_viz.contacts import ContactStepper, Ground
from meltran_viz.controller import ConstraintLine, SwingPath
from meltran_viz.lipm import Orbit
from meltran_viz.multibody import CONTACT_POINTS, MultibodyPlant
from meltran_viz.params import GRAVITY, WalkParams
from meltran_viz.plant import Motion
from meltran_viz.resources import preset_path
from meltran_viz.robot import MeltranModel, _root_joint
from meltran_viz.swing import Profile, Quintic
from meltran_viz.terrain import Segment, Terrain

DT = 1e-3  # [s]
HALF = 0.05  # [m] half side of the test block
FLAT = Terrain(segments=(Segment(2.0, 0.0),), goal=1.0, x0=-0.3)


def _block_model() -> pin.Model:
    """A 1 kg cube of side 0.1 m on a PX-PZ-RY base (joint 1)."""
    model = pin.Model()
    jid = model.addJoint(0, _root_joint(), pin.SE3.Identity(), "block")
    model.appendBodyToJoint(jid, pin.Inertia.FromBox(1.0, 2 * HALF, 2 * HALF, 2 * HALF), pin.SE3.Identity())
    return model


def _block(mu: float = 0.8) -> ContactStepper:
    """The cube with contacts at its four corners (in the x-z plane), on the flat tread."""
    corners = [(1, np.array([sx * HALF, 0.0, sz * HALF])) for sx in (-1, 1) for sz in (-1, 1)]
    return ContactStepper(_block_model(), corners, Ground(FLAT), mu, DT)


def _energy(stepper: ContactStepper, q: np.ndarray, v: np.ndarray) -> float:
    """Kinetic plus potential energy [J]."""
    kin = pin.computeKineticEnergy(stepper.model, stepper.data, q, v)
    return float(kin + pin.computePotentialEnergy(stepper.model, stepper.data, q))


def _run(stepper: ContactStepper, q: np.ndarray, v: np.ndarray, n: int) -> tuple[np.ndarray, np.ndarray]:
    """(n+1, nq) configurations and (n+1, nv) velocities of n unactuated steps."""
    qs, vs = [q], [v]
    tau = np.zeros(stepper.model.nv)
    for _ in range(n):
        step = stepper.step(qs[-1], vs[-1], tau)
        qs.append(step.q)
        vs.append(step.v)
    return np.array(qs), np.array(vs)


def test_block_free_fall_follows_z0_minus_half_g_t2() -> None:
    """A block released 0.5 m above the ground falls as z = z0 - g t^2 / 2 (within the O(dt) of the scheme)."""
    qs, _ = _run(_block(), np.array([0.0, 0.5, 0.0]), np.zeros(3), 200)
    t = DT * np.arange(201)
    assert np.allclose(qs[:, 1], 0.5 - 0.5 * GRAVITY * t**2, atol=GRAVITY * t[-1] * DT)
    assert np.allclose(qs[:, [0, 2]], 0.0)


def test_block_slides_with_deceleration_mu_g_and_stops_at_v2_over_2mug() -> None:
    """A block sliding at 1 m/s on a tread decelerates at mu g and stops after v0^2 / (2 mu g)."""
    mu = 0.5
    qs, vs = _run(_block(mu), np.array([0.0, HALF, 0.0]), np.array([1.0, 0.0, 0.0]), 400)
    decel = -(vs[101, 0] - vs[1, 0]) / (100 * DT)
    assert decel == pytest.approx(mu * GRAVITY, rel=1e-3)
    assert qs[-1, 0] == pytest.approx(1.0 / (2 * mu * GRAVITY), abs=2e-3)
    assert abs(vs[-1, 0]) < 1e-6
    assert np.all(np.abs(qs[:, 1] - HALF) < 1e-4)  # it neither sinks nor lifts


def test_no_energy_gain_without_actuation() -> None:
    """A spinning, sliding block dropped on the tread never gains energy: E(t) <= E(0), and E decreases overall.

    It comes to rest on one of its faces (its centre HALF above the tread).
    """
    stepper = _block(0.6)
    q0, v0 = np.array([0.0, 0.15, 0.3]), np.array([0.8, 0.0, 4.0])
    qs, vs = _run(stepper, q0, v0, 1500)
    energy = np.array([_energy(stepper, q, v) for q, v in zip(qs, vs, strict=True)])
    assert energy.max() <= energy[0] + 1e-6
    assert energy[-1] < energy[0] - 0.1
    assert qs[-1, 1] == pytest.approx(HALF, abs=1e-3)
    assert np.abs(vs[-1]).max() < 1e-3


def test_touchdown_does_not_bounce() -> None:
    """A flat block dropped from 2 cm lands and stays down: after first contact it never rises 0.1 mm."""
    qs, vs = _run(_block(), np.array([0.0, HALF + 0.02, 0.0]), np.zeros(3), 300)
    landed = int(np.argmax(qs[:, 1] < HALF + 1e-4))
    assert landed > 0
    assert np.all(qs[landed:, 1] < HALF + 1e-4)
    assert np.all(qs[landed:, 1] > HALF - 1e-3)  # and penetrates less than 1 mm
    assert np.all(np.abs(vs[landed + 1 :, 1]) < 1e-3)


# -- the robot -----------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def robot() -> MeltranModel:
    return MeltranModel()


def _rest(params: WalkParams, x_bar: float = 0.0) -> Motion:
    """Standing on the left foot at x = 0 with the right foot beside it; eq (3) holds x_bar."""
    line = ConstraintLine((0.0, params.y_c), (1.0, params.y_c))
    return Motion("left", (0.0, 0.0), Orbit(x_bar, 0.0, 0.0, params.t_c), 0.0, line, None, 1e9, None, (0.0, 0.0))


def test_robot_free_fall_com_drops_half_g_t2(robot: MeltranModel) -> None:
    """Lifted 10 cm, the servoed robot's CoM falls as g t^2 / 2 (internal torques cannot move the CoM)."""
    params = WalkParams()
    q0 = robot.standing(0.0, 0.1, params.y_c)
    plant = MultibodyPlant(params, robot, _rest(params), FLAT, q0=q0)
    z0 = robot.com(q0)[2]
    stretch = plant.advance(0.1, _rest(params), np.array([0.1]))
    assert stretch.end.q is not None
    drop = z0 - robot.com(stretch.end.q)[2]
    assert drop == pytest.approx(0.5 * GRAVITY * 0.1**2, abs=GRAVITY * 0.1 * DT)
    assert not stretch.trace.forces.any()  # no contact in the air


def test_robot_stands_still_for_10_s(robot: MeltranModel) -> None:
    """Under the servo the robot stands 10 s: drift < 1 mm after settling, no creeping, penetration < 1 mm."""
    params = WalkParams()
    plant = MultibodyPlant(params, robot, _rest(params), FLAT)
    stretch = plant.advance(10.0, _rest(params), np.array([1.0, 5.0, 10.0]))
    assert stretch.fall is None
    settled, mid, end = stretch.samples
    for a, b in ((settled, end), (mid, end)):
        assert abs(a.hip[0] - b.hip[0]) < (1e-3 if a is settled else 1e-4)
        assert abs(a.hip[1] - b.hip[1]) < (1e-3 if a is settled else 1e-4)
    soles = [plant.stepper.point_positions(q) for q in stretch.trace.q[::100]]
    assert np.abs(np.array(soles)[:, :, 0] - soles[0][:, 0]).max() < 1e-3  # no foot slides
    assert np.array(soles)[:, :, 1].min() > -1e-3  # penetration < 1 mm
    weight = stretch.trace.forces[-1, :, 1].sum()
    assert weight == pytest.approx(robot.mass * GRAVITY, rel=1e-3)


def test_eq2_moves_the_hip_to_its_reference(robot: MeltranModel) -> None:
    """The support ankle's eq (2) torque brings the hip (§4's CoM) to x_bar = 1 cm ahead of the sole (ANKLE_SIGN)."""
    params = WalkParams()
    plant = MultibodyPlant(params, robot, _rest(params), FLAT, q0=robot.standing(0.0, 0.0, params.y_c))
    stretch = plant.advance(2.0, _rest(params, x_bar=0.01), np.array([0.01, 2.0]))
    start, end = stretch.samples
    assert abs(start.x_rel) < 2e-3
    assert end.x_rel == pytest.approx(0.01, abs=2e-4)


def test_eq2_tracks_the_hip_not_the_swing_legs_com(robot: MeltranModel) -> None:
    """Standing on the left foot while the right sole swings 15 cm forward, eq (2) keeps the hip at x_bar.

    §4 takes the hip as the CoM and the planned motion puts the hip on the orbit; the robot's own CoM
    moves with the swing leg (several mm here), and a loop on it would pull the hip back by as much.
    """
    params = WalkParams()
    line = ConstraintLine((0.0, params.y_c), (1.0, params.y_c))
    x = Profile((Quintic.between(0.0, 0.6, (0.0, 0.0, 0.0), (0.15, 0.0, 0.0)),))
    z = Profile(
        (Quintic.between(0.0, 0.3, (0.0, 0.0, 0.0), (0.03, 0.0, 0.0)),
         Quintic.between(0.3, 0.6, (0.03, 0.0, 0.0), (0.0, 0.0, 0.0)))
    )  # fmt: skip
    swing = SwingPath((0.0, 0.0), (0.15, 0.0), 0.0, 0.6, 0.03, x, z)
    motion = Motion("left", (0.0, 0.0), Orbit(0.0, 0.0, 0.0, params.t_c), 0.0, line, None, 1e9, swing, (0.0, 0.0))
    plant = MultibodyPlant(params, robot, motion, FLAT, q0=robot.standing(0.0, 0.0, params.y_c))
    stretch = plant.advance(0.55, motion, np.array([0.55]))  # before the swing sole lands
    assert stretch.fall is None
    end = stretch.samples[0]
    assert abs(end.hip[0]) < 1e-3  # the hip held over the sole (at x = 0)
    assert end.q is not None
    com_shift = robot.com(end.q)[0] - end.hip[0]
    assert com_shift > 3e-3  # while the robot's own CoM moved ahead with the leg


def test_a_hard_push_tips_the_robot_over(robot: MeltranModel) -> None:
    """A 2 N s push is more than the ankle can hold: the plant reports a physical fall, and keeps simulating it."""
    params = WalkParams()
    plant = MultibodyPlant(params, robot, _rest(params), FLAT)
    plant.advance(0.2, _rest(params), np.zeros(0))
    plant.push(2.0)
    stretch = plant.advance(3.0, _rest(params), np.array([3.0]))
    assert stretch.fall is not None and stretch.fall.kind in ("tip_over", "slip", "pitch")
    assert stretch.samples == ()
    assert stretch.trace.t[-1] > stretch.fall.t + 0.4  # the log shows the fall


def test_low_friction_slips(robot: MeltranModel) -> None:
    """On ice (mu = 0.02) a push that the ankle could hold on rubber makes the sole slide: a slip."""
    params = WalkParams(mu=0.02)
    plant = MultibodyPlant(params, robot, _rest(params), FLAT)
    plant.push(0.3)
    stretch = plant.advance(2.0, _rest(params), np.zeros(0))
    assert stretch.fall is not None and stretch.fall.kind == "slip"
    held = MultibodyPlant(WalkParams(), robot, _rest(WalkParams()), FLAT)
    held.push(0.3)
    assert held.advance(2.0, _rest(params), np.zeros(0)).fall is None


def test_block_stops_against_a_riser_without_bouncing() -> None:
    """A block sliding into a 20 cm riser stops at the wall: < 1 mm inside it, and does not bounce back.

    Its contact points are its two bottom corners and the centre of its front face (at the height of
    its centre of mass, so the wall stops it without tipping it).
    """
    wall = Terrain(segments=(Segment(0.6, 0.0), Segment(0.5, 0.2)), goal=0.5, x0=-0.3)  # riser at x = 0.3 m
    model = _block_model()
    points = [(1, np.array([sx * HALF, 0.0, -HALF])) for sx in (-1, 1)] + [(1, np.array([HALF, 0.0, 0.0]))]
    stepper = ContactStepper(model, points, Ground(wall), 0.3, DT)
    qs, vs = _run(stepper, np.array([0.2, HALF, 0.0]), np.array([1.0, 0.0, 0.0]), 300)
    front = qs[:, 0] + HALF  # [m] the front corner (the block barely turns)
    hit = int(np.argmax(front > 0.3 - 1e-4))
    assert hit > 0
    assert front.max() < 0.3 + 1e-3
    assert front[hit:].max() - front[-1] < 1e-4  # no bounce back: it rests where it struck
    assert np.all(vs[hit + 10 :, 0] > -1e-3)
    assert abs(vs[-1, 0]) < 1e-6


def _swing_over_step(params: WalkParams, apex: float) -> tuple[Motion, Terrain]:
    """Standing on the left foot at x = 0, the right sole swings to a 3 cm step at x = 0.06 m."""
    step = Terrain(segments=(Segment(0.36, 0.0), Segment(0.5, 0.03)), goal=0.5, x0=-0.3)
    line = ConstraintLine((0.0, params.y_c), (1.0, params.y_c))
    x = Profile((Quintic.between(0.12, 0.6, (0.0, 0.0, 0.0), (0.15, 0.0, 0.0)),))  # moves after 20 %
    z = Profile(  # up to the apex over the first 40 %, then down onto the step
        (Quintic.between(0.0, 0.24, (0.0, 0.0, 0.0), (apex, 0.0, 0.0)),
         Quintic.between(0.24, 0.6, (apex, 0.0, 0.0), (0.03, 0.0, 0.0)))
    )  # fmt: skip
    swing = SwingPath((0.0, 0.0), (0.15, 0.03), 0.0, 0.6, apex, x, z)
    motion = Motion("left", (0.0, 0.0), Orbit(0.0, 0.0, 0.0, params.t_c), 0.0, line, None, 1e9, swing, (0.0, 0.0))
    return motion, step


def test_a_swing_foot_striking_a_riser_is_a_fall(robot: MeltranModel) -> None:
    """A swing apex 1 cm high drives the toe into a 3 cm riser: ``strike``; an apex of 7 cm clears it."""
    params = WalkParams()
    low, step = _swing_over_step(params, 0.01)
    stretch = MultibodyPlant(params, robot, low, step).advance(0.55, low, np.zeros(0))
    assert stretch.fall is not None and stretch.fall.kind == "strike"
    assert "right toe" in stretch.fall.reason
    high, _ = _swing_over_step(params, 0.07)
    assert MultibodyPlant(params, robot, high, step).advance(0.55, high, np.zeros(0)).fall is None


def test_set_terrain_moves_the_ground(robot: MeltranModel) -> None:
    """After ``set_terrain`` the contacts use the new ground: the robot standing on a tread removed under it falls."""
    params = WalkParams()
    plant = MultibodyPlant(params, robot, _rest(params), FLAT)
    plant.set_terrain(Terrain(segments=(Segment(0.2, 0.0),), goal=0.6, x0=0.5, start=0.6))  # no ground at x = 0
    stretch = plant.advance(0.2, _rest(params), np.zeros(0))
    assert not stretch.trace.forces.any()
    assert stretch.end.hip[1] < params.y_c - 0.1  # fell at least 10 cm


# -- walks: the event loop driving the multibody plant ------------------------------------------

WALKS = ["flat", "ditch_stop", "paper_stairs", "ditch_cross", "stepping"]  # every preset: about 2 s each


def _knee_margin() -> float:
    """URDF knee effort over the knee torque that holds the robot still on one leg at y_c = 0.25 m [-]."""
    model = MeltranModel()
    zero = np.zeros(model.nq)
    knee = model.joint_names.index("left_knee")
    static = abs(model.joint_torques(model.standing(0.0, 0.0, 0.25), zero, zero, "left")[knee])
    return float(model.model.effortLimit[3 + knee]) / static


@pytest.mark.skipif(not hasattr(plant_module, "make_plant"), reason="the event loop does not drive a Plant yet")
@pytest.mark.skipif(
    _knee_margin() < 1.25, reason="the URDF's knee effort barely holds the robot on one leg: it cannot walk on it"
)
@pytest.mark.parametrize("name", WALKS)
def test_multibody_walk_keeps_the_point_mass_footholds(name: str) -> None:
    """In multibody mode a preset ends as in point-mass mode, with the same footholds (count, each within 1 cm).

    The walk is really simulated as a multibody: the log's traces carry the simulated configurations, and
    the motor torques it logs stay within the URDF's effort limits, at a limit in under 2 % of the ticks.
    The logged eq (3) reference x_ref (world x) follows the hip and never jumps, at t = 0 or at an exchange
    that falls on a 10 ms sample (`ditch_stop` has one: the plant re-reads its reference at the exchange).
    """
    terrain = Terrain.load(preset_path(name))
    point = simulate(terrain, WalkParams(plant="point_mass"))
    multi = simulate(terrain, WalkParams(plant="multibody"))
    assert any(trace.q is not None for trace in multi.log.traces)
    assert multi.outcome == point.outcome, multi.reason
    a, b = point.to_json()["footholds"], multi.to_json()["footholds"]
    assert len(b) == len(a)
    assert max(abs(p["x"] - m["x"]) for p, m in zip(a, b, strict=True)) < 0.01
    x_ref, hip = multi.log.frames.column("x_ref"), multi.log.frames.column("com")[:, 0]
    assert float(np.max(np.abs(x_ref - hip))) < 0.01
    assert float(np.max(np.abs(np.diff(x_ref)))) < 0.01  # [m] per 10 ms: no jump by a step length
    if name == "ditch_stop":
        assert any(abs(round(e / 0.01) * 0.01 - e) < 1e-9 for e in multi.log.exchanges[1:])
    limit = MeltranModel().model.effortLimit[3:]
    logged = [trace.tau for trace in multi.log.traces if len(trace)]
    assert all(tau is not None for tau in logged)
    torques = np.abs(np.concatenate([tau for tau in logged if tau is not None]))
    assert np.all(torques <= limit * (1 + 1e-9))
    # a servo saturated at its limit (a swing ankle chattering at the 1 ms cycle, say) stays a rare event
    assert np.mean(torques >= limit * (1 - 1e-9), axis=0).max() < 0.02


def test_contact_points_are_heel_and_toe_of_each_sole(robot: MeltranModel) -> None:
    """The four contact points lie d behind and ahead of each sole centre, in CONTACT_POINTS order."""
    params = WalkParams()
    plant = MultibodyPlant(params, robot, _rest(params), FLAT, q0=robot.standing(0.1, 0.0, params.y_c))
    points = np.array(plant.stepper.positions)
    expected = [(0.1 - robot.d, 0.0), (0.1 + robot.d, 0.0)] * 2
    assert CONTACT_POINTS == ("left_heel", "left_toe", "right_heel", "right_toe")
    assert np.allclose(points, expected, atol=1e-9)


def test_a_sole_across_a_ditch_edge_rests_on_the_corner(robot: MeltranModel) -> None:
    """Standing with both toes 1 cm over a ditch edge, the soles rest on its corner: no tipping, no sinking.

    The heel and toe points alone would leave the toes unsupported and the robot would tip into the ditch;
    the corner carries each sole where it lies, and its force goes to the sole's ends by the lever rule.
    """
    params = WalkParams()
    edge = Terrain(segments=(Segment(0.33, 0.0), Segment(0.1, None), Segment(0.5, 0.0)), goal=0.6, x0=-0.3)
    motion = _rest(params)  # soles at x = 0: toes at 0.04 m, 1 cm past the edge at 0.03 m
    plant = MultibodyPlant(params, robot, motion, edge, q0=robot.standing(0.0, 0.0, params.y_c))
    stretch = plant.advance(2.0, motion, np.array([2.0]))
    assert stretch.fall is None
    assert abs(stretch.samples[0].pitch) < 0.05
    assert np.array(plant.stepper.positions)[:, 1].min() > -1e-3
    toes = stretch.trace.forces[-1, [1, 3], 1]  # [N] vertical force at the toes, over the ditch
    assert np.all(toes > 1.0)


def test_implicit_damping_enters_the_free_velocity(robot: MeltranModel) -> None:
    """In the air, one step gives v + dt (M + diag(armature + dt damping))^-1 (tau - h): the damping is implicit."""
    params = WalkParams()
    q = robot.standing(0.0, 0.1, params.y_c)  # 10 cm above the tread: no contact
    stepper = MultibodyPlant(params, robot, _rest(params), FLAT, q0=q).stepper
    rng = np.random.default_rng(3)
    v, tau = rng.normal(0.0, 0.5, robot.model.nv), rng.normal(0.0, 1.0, robot.model.nv)
    damping = np.r_[np.zeros(3), np.linspace(1.0, 3.0, 6)]  # [N m s / rad]
    step = stepper.step(q, v, tau, damping)
    model = pin.Model(robot.model)  # the model's own armature
    data = model.createData()
    mass = pin.crba(model, data, q)
    mass = np.triu(mass) + np.triu(mass, 1).T + np.diag(DT * damping)
    h = pin.nonLinearEffects(model, data, q, v)
    assert np.allclose(step.v, v + DT * np.linalg.solve(mass, tau - h), rtol=0.0, atol=1e-10)
    assert np.allclose(step.q, q + DT * step.v, rtol=0.0, atol=1e-12)
    assert not step.contacts
