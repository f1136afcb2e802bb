"""The full-body verdict (dynamics.py): its equations against Pinocchio, the presets, and the violations it catches."""

from __future__ import annotations

import functools
import re
from pathlib import Path

import numpy as np
import pytest

from meltran_viz import Terrain, WalkParams, simulate
from meltran_viz import dynamics as dyn
from meltran_viz.params import GRAVITY
from meltran_viz.resources import preset_path, urdf_path
from meltran_viz.result import WalkResult
from meltran_viz.robot import MeltranModel
from meltran_viz.terrain import Segment
from meltran_viz.walk import Walker, default_model

PRESETS = ("flat", "paper_stairs", "ditch_cross", "ditch_stop", "stepping")


@functools.cache
def walk(name: str, **changes: object) -> WalkResult:
    return simulate(Terrain.load(preset_path(name)), WalkParams().replace(**changes))


def kinematics(result: WalkResult, model: MeltranModel | None = None) -> dyn.Kinematics:
    frames = result.log.frames
    pitch = (np.array([f.t for f in frames]), np.array([f.pitch for f in frames]))
    return dyn.kinematics_from_traces(result.log.traces, model or default_model(), result.params, pitch)


def block_terrain() -> Terrain:
    """Flat ground with a block 6 cm long and 4 cm high at x = 0.65-0.71 m (the issue's example)."""
    return Terrain(segments=(Segment(0.95, 0.0), Segment(0.06, 0.04), Segment(1.0, 0.0)), goal=1.6, name="block")


def test_planar_newton_euler_matches_pinocchio_rnea() -> None:
    """At random samples of a walk in single support, the vectorised joint torques, ground force and ZMP equal
    MeltranModel's RNEA ones for the same motion (q and its 3-point finite differences)."""
    model = default_model()
    kin = kinematics(walk("paper_stairs"), model)
    w = dyn.inverse_dynamics(kin, dyn.PlanarChain(model))
    q, h = kin.q, kin.dt
    rng = np.random.default_rng(8)
    ticks = [int(i) for i in rng.integers(50, len(kin.t) - 50, 40) if not kin.double[i]]
    assert len(ticks) > 10
    for i in ticks:
        v = (q[i + 1] - q[i - 1]) / (2 * h)
        a = (q[i + 1] - 2 * q[i] + q[i - 1]) / (h * h)
        support = "left" if kin.support[i] == 0 else "right"
        np.testing.assert_allclose(w.tau[:, i], model.joint_torques(q[i], v, a, support), atol=2e-3)
        fx, fz, _ = model.contact_wrench(q[i], v, a, support)
        np.testing.assert_allclose((w.fx[i], w.fz[i]), (fx, fz), atol=0.01)  # FD of link CoMs vs of q: O(dt^2)
        assert w.zmp[i] == pytest.approx(model.zmp(q[i], v, a, support), abs=1e-3)


def test_flat_feet_links_match_the_leg_ik_and_the_chain() -> None:
    """The unit-vector IK of planar.flat_feet_links gives MeltranModel.configurations' q and the same link
    poses as the generic chain recursion from that q."""
    model = default_model()
    r = walk("stepping")
    kin = kinematics(r, model)
    assert kin.links is not None
    body = kin.links.body
    hip = np.stack([body.origin_x, body.origin_z])  # hip frame = body origin in this URDF
    q, _ = model.configurations(hip.T, body.joint, kin.soles[0].T, kin.soles[1].T)
    np.testing.assert_allclose(kin.q, q, atol=1e-9)
    generic = dyn.PlanarChain(model).links(q)
    pairs = zip((kin.links.body, *kin.links.legs), (generic.body, *generic.legs), strict=True)
    for i, (fast, slow) in enumerate(pairs):
        for name in ("origin_x", "origin_z", "com_x", "com_z", "joint"):
            np.testing.assert_allclose(getattr(fast, name), getattr(slow, name), atol=1e-9, err_msg=f"{i} {name}")
    np.testing.assert_allclose(kin.links.foot_angle(), generic.foot_angle(), atol=1e-9)


def _still(model: MeltranModel, z: np.ndarray) -> dyn.Kinematics:
    """The robot standing on its right foot with the base at heights z (N,) [m], 1 ms apart."""
    n = len(z)
    q = np.tile(model.standing(0.0, 0.0), (n, 1))
    q[:, 1] += z - z[0]
    soles = np.zeros((2, 2, n))
    soles[:, 1] = z - z[0]
    ones = np.ones(n, dtype=bool)
    links = dyn.PlanarChain(model).links(q)
    return dyn.Kinematics(0.001, np.arange(n) * 0.001, links, soles, np.ones(n, dtype=np.int8), ~ones, ones)


def test_closed_forms_standing_and_free_fall() -> None:
    """Standing still the ground carries m g at the CoM's x; in free fall (z'' = -g) it carries nothing."""
    model = default_model()
    chain = dyn.PlanarChain(model)
    t = np.arange(200) * 0.001
    still = dyn.inverse_dynamics(_still(model, np.zeros(200)), chain)
    np.testing.assert_allclose(still.force[50], (0.0, model.mass * GRAVITY), atol=1e-9)
    assert still.zmp[50] == pytest.approx(model.com(model.standing(0.0, 0.0))[0], abs=1e-9)
    fall = dyn.inverse_dynamics(_still(model, -0.5 * GRAVITY * t * t), chain)
    np.testing.assert_allclose(fall.force[10:-10], 0.0, atol=1e-6)


@pytest.mark.parametrize("name", PRESETS)
def test_every_preset_is_feasible_for_the_full_body(name: str) -> None:
    """Point-mass walks of every preset pass the verdict: ZMP inside, F_z > 0, friction, limits, clearance."""
    r = walk(name)
    doc = r.to_json()
    d = doc["dynamics"]
    assert d["feasible"], d["first_violation"]
    assert d["first_violation"] is None and d["plant"] == "point_mass" and doc["params"]["plant"] == "point_mass"
    assert d["zmp_margin_min"] > 0.005 and d["zmp_outside_time"] == 0.0
    assert d["normal_force_min"] > 0.0 and d["friction_ratio_max"] < r.params.mu
    assert 0.0 < d["swing_clearance_min"] < 0.05
    assert set(d["joints"]) == set(default_model().joint_names)
    for j in d["joints"].values():
        assert j["speed_max"] <= j["speed_limit"] and j["torque_max"] <= j["torque_limit"]
    assert len(doc["zmp"]["t"]) == len(doc["zmp"]["x"]) >= r.sim_time / 0.002 - 2
    assert all(np.isfinite(doc["zmp"]["x"]))


def test_issue_defects_are_gone_on_paper_stairs() -> None:
    """The issue's paper_stairs numbers: ZMP out of the sole 2.1 %, knee 24 rad/s, hip 7-8 N m; now none of them."""
    d = walk("paper_stairs").dynamics
    assert d is not None and d.zmp_outside_time == 0.0
    for name, j in d.joints.items():
        assert j.speed_max < 15.0, name
        assert j.torque_max < (6.0 if "ankle" not in name else 1.5), name


def test_swing_clears_a_block_it_sensed_by_the_margin() -> None:
    """A block 6 cm long, 4 cm high on flat ground: the swing sole passes over it at least swing_margin high.

    As measured in the issue, without the landing margin: with it (1 cm each side of each edge) the block
    and its margins span 16 cm = s_max, and the robot stops safely before it instead of striding over.
    """
    terrain = block_terrain()
    r = simulate(terrain, WalkParams(landing_margin=0.0))
    assert r.outcome == "goal", r.reason
    model = default_model()
    kin = kinematics(r, model)
    i = np.arange(len(kin.t))
    sole = kin.soles[1 - kin.support, :, i]
    over = ~kin.double & (sole[:, 0] + model.d > 0.65) & (sole[:, 0] - model.d < 0.71)
    assert over.sum() > 20
    assert (sole[over, 1] - 0.04).min() >= r.params.swing_margin - 0.001
    assert r.dynamics is not None and r.dynamics.first_violation is not None
    assert r.dynamics.first_violation.kind != "clearance"


def test_an_unseen_block_is_a_clearance_violation() -> None:
    """A block put on ground the robot has already sensed: its swing goes through it, and the verdict says so."""
    terrain = Terrain.load(preset_path("flat"))
    walker = Walker(terrain)
    walker.advance(2.0)
    x_s = walker.log.footholds[-1].x
    a = x_s + 0.165 - terrain.x0
    walker.set_terrain(terrain.with_segments([Segment(a, 0.0), Segment(0.03, 0.04), Segment(3.0 - a, 0.0)]))
    walker.run()
    r = walker.result()
    assert r.dynamics is not None and r.dynamics.first_violation is not None
    assert r.dynamics.first_violation.kind == "clearance"
    assert "inside the true ground" in r.dynamics.first_violation.detail


def test_a_big_push_the_point_mass_absorbs_is_caught() -> None:
    """A 0.6 N s push on flat: the point-mass walk reaches the goal, the full body's ZMP leaves the sole."""
    r = walk("flat", push_time=2.0, push_impulse=0.6)
    assert r.outcome == "goal"
    d = r.dynamics
    assert d is not None and not d.feasible and d.first_violation is not None
    assert d.first_violation.kind == "zmp" and d.first_violation.t > 2.0
    assert d.zmp_outside_time > 0.01
    assert walk("flat", push_time=2.0, push_impulse=0.3).dynamics.feasible  # type: ignore[union-attr]


def test_a_fast_gait_is_caught() -> None:
    """v_bar = 0.5 m/s (short swings): the point mass walks it, the full body cannot keep its ZMP in the sole."""
    r = walk("flat", v_bar=0.5)
    assert r.outcome == "goal"
    assert r.dynamics is not None and r.dynamics.first_violation is not None
    assert r.dynamics.first_violation.kind == "zmp"


def test_low_friction_is_caught() -> None:
    """With mu = 0.2 (ice-like) the soles would slip: a friction violation."""
    r = walk("flat", mu=0.2)
    assert r.dynamics is not None and r.dynamics.first_violation is not None
    assert r.dynamics.first_violation.kind == "friction"
    assert walk("flat").dynamics.friction_ratio_max > 0.2  # type: ignore[union-attr]


@pytest.mark.parametrize(("attribute", "kind"), [("velocity", "speed"), ("effort", "torque")])
def test_joint_limits_are_checked(tmp_path: Path, attribute: str, kind: str) -> None:
    """The same walk judged against a URDF with half the speed (or torque) limits: a speed (torque) violation."""
    text = urdf_path().read_text(encoding="utf-8")
    halved = re.sub(rf'{attribute}="([0-9.]+)"', lambda m: f'{attribute}="{float(m.group(1)) / 2:g}"', text)
    path = tmp_path / "meltran2.urdf"
    path.write_text(halved, encoding="utf-8")
    model = MeltranModel(path)
    r = walk("paper_stairs")
    assert r.truth is not None
    verdict = dyn.judge(r.log, r.params, model, r.truth)
    assert verdict.first_violation is not None and verdict.first_violation.kind == kind
    assert "limit" in verdict.first_violation.detail


def test_the_verdict_does_not_change_the_walk() -> None:
    """Reading the verdict leaves the outcome, footholds and log as they were."""
    r = simulate(Terrain.load(preset_path("stepping")))
    before = (r.outcome, [(f.x, f.t) for f in r.log.footholds], len(r.log.frames))
    assert r.dynamics is not None
    assert (r.outcome, [(f.x, f.t) for f in r.log.footholds], len(r.log.frames)) == before
    assert r.to_json()["footholds"] == simulate(Terrain.load(preset_path("stepping"))).to_json()["footholds"]


def test_parameters_beyond_the_motors_are_refused() -> None:
    """A gait whose nominal step needs more joint speed than the motors give is refused before it starts."""
    from meltran_viz.errors import ParameterError

    fast = WalkParams(v_bar=0.6, double_support=True, double_support_fraction=0.45)
    with pytest.raises(ParameterError, match=r"v_bar.*speed of 1\d\.\d rad/s, more than its motor's 15\.1 rad/s"):
        simulate(Terrain.load(preset_path("flat")), fast)
    nominal = dyn.nominal_step(WalkParams(), default_model())
    assert all(j.speed_max < j.speed_limit and j.torque_max < j.torque_limit for j in nominal.joints.values())


def test_a_multibody_walk_is_judged_from_its_simulated_contact_forces() -> None:
    """A multibody walk's verdict reads what the plant simulated: the ZMP is the centre of pressure of the
    contact forces at heel and toe, the normal force their sum, the torques the applied (saturated) motor
    torques and the speeds the simulated joint velocities, all at the 2 ms samples."""
    r = walk("flat", plant="multibody")
    d, model = r.dynamics, default_model()
    assert r.outcome == "goal" and d is not None and d.plant == "multibody"
    ticks = [(tr, i) for tr in r.log.traces for i in range(len(tr.t)) if round(tr.t[i] / 0.001) % 2 == 0]
    assert len(ticks) == len(d.t)
    forces = np.array([tr.forces[i] for tr, i in ticks])  # type: ignore[index]
    assert d.normal_force_min == pytest.approx(forces[..., 1].sum(1).min(), rel=1e-12)
    tau = np.abs(np.array([tr.tau[i] for tr, i in ticks]))  # type: ignore[index]
    speed = np.abs(np.array([tr.v[i][3:] for tr, i in ticks]))  # type: ignore[index]
    for j, name in enumerate(model.joint_names):
        assert d.joints[name].torque_max == pytest.approx(tau[:, j].max(), rel=1e-12)
        assert d.joints[name].speed_max == pytest.approx(speed[:, j].max(), rel=1e-12)
    rng = np.random.default_rng(3)
    for k in rng.integers(0, len(d.t), 25):
        contacts = dyn.contact_forces_at(r.log, float(d.t[k]), model)
        fz = sum(f[1] for _, f in contacts)
        assert fz > 0.0
        assert d.zmp[k] == pytest.approx(sum(p[0] * f[1] for p, f in contacts) / fz, abs=1e-9)
        lo, hi = d.polygon[k]
        assert lo - 1e-9 <= d.zmp[k] <= hi + 1e-9  # real contact forces keep their centre inside the soles
    doc = r.to_json()["dynamics"]
    assert doc["plant"] == "multibody" and set(doc["joints"]) == set(model.joint_names)


def test_a_multibody_walk_faster_than_the_motors_is_a_speed_violation(tmp_path: Path) -> None:
    """The multibody walk judged against a URDF with a third of the speed limits: its simulated joint speeds
    exceed them, a speed violation at the first sample that does."""
    text = urdf_path().read_text(encoding="utf-8")
    slow = re.sub(r'velocity="([0-9.]+)"', lambda m: f'velocity="{float(m.group(1)) / 3:g}"', text)
    path = tmp_path / "meltran2.urdf"
    path.write_text(slow, encoding="utf-8")
    model = MeltranModel(path)
    r = walk("flat", plant="multibody")
    assert r.truth is not None
    verdict = dyn.judge(r.log, r.params, model, r.truth, plant="multibody")
    v = verdict.first_violation
    assert v is not None and v.kind == "speed" and "limit" in v.detail
    limits = np.asarray(model.model.velocityLimit[3:])
    ticks = [(tr, i) for tr in r.log.traces for i in range(len(tr.t)) if round(tr.t[i] / 0.001) % 2 == 0]
    first = next(float(tr.t[i]) for tr, i in ticks if (np.abs(tr.v[i][3:]) > limits).any())  # type: ignore[index]
    assert v.t == pytest.approx(first)


@pytest.mark.parametrize("name", ["paper_stairs", "ditch_stop"])
def test_sampled_motion_is_the_motion_of_each_stretch(name: str) -> None:
    """motion_samples evaluates all samples at once what each stretch's Motion gives one instant at a time:
    the hip (``Motion.hip``), the support sole where it stands and the swing sole on its path (``Motion.tip``)."""
    from meltran_viz.motion_samples import sample_motion

    r = walk(name)
    s = sample_motion(r.log.traces, r.params.dt_control, 2)
    rows = [(tr, i) for tr in r.log.traces for i in range(len(tr.t)) if round(tr.t[i] / 0.001) % 2 == 0]
    assert len(rows) == len(s.t) == int(s.counts.sum())
    rng = np.random.default_rng(5)
    for k in rng.integers(0, len(s.t), 200):
        tr, i = rows[k]
        m, t = tr.motion, float(tr.t[i])
        assert s.t[k] == t
        np.testing.assert_allclose(s.hip[:, k], m.hip(t, float(tr.x_rel[i])), atol=1e-12)
        side = 0 if m.support_foot == "left" else 1
        assert s.support[k] == side
        np.testing.assert_allclose(s.soles[side, :, k], m.support, atol=0.0)
        np.testing.assert_allclose(s.soles[1 - side, :, k], m.tip(t), atol=1e-12)
        assert s.double[k] or not m.both_feet(t)


@pytest.mark.parametrize("max_time", [0.001, 0.002, 0.004, 0.006])
def test_a_walk_of_a_few_ticks_gets_a_verdict(max_time: float) -> None:
    """A walk cut off after a few servo ticks is still judged (every tick; fewer than three held still):
    finite figures, one ZMP sample per judged tick, no error."""
    r = simulate(Terrain.load(preset_path("flat")), WalkParams(max_time=max_time))
    d = r.dynamics
    assert d is not None and len(d.t) >= 1
    doc = r.to_json()
    assert len(doc["zmp"]["x"]) == len(d.t) and all(np.isfinite(doc["zmp"]["x"]))
    assert np.isfinite(d.zmp_margin_min) and d.normal_force_min > 0.0
    assert all(np.isfinite(j.torque_max) and np.isfinite(j.speed_max) for j in d.joints.values())


def test_a_multibody_walk_off_the_ground_says_so_not_a_pull() -> None:
    """On paper_stairs the multibody leaves the ground for a moment (its joints saturate): the simulated contact
    forces are zero, which the verdict calls a robot off the ground (a pull is what inverse dynamics would ask)."""
    r = walk("paper_stairs", plant="multibody")
    v = r.dynamics.first_violation if r.dynamics is not None else None
    assert v is not None and v.kind == "normal_force", v
    assert v.detail.startswith("no foot presses on the ground (0.0 N)") and "pull" not in v.detail
