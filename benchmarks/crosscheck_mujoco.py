"""Independent cross-check of the contact simulation (contacts.py) against MuJoCo (optional extra ``mujoco``).

Run from the checkout: ``pip install -e '.[mujoco]' && python benchmarks/crosscheck_mujoco.py``.
The same 1 kg cube of side 0.1 m, on the same planar base (slide x, slide z, hinge y), at the same
1 ms step, with the same friction, is simulated by contacts.py (Pinocchio's ADMM solver, contacts at
its four corners) and by MuJoCo (its own box-plane collision and soft contacts, elliptic cones).
Printed side by side with the closed forms:

- sliding at 1 m/s with mu = 0.5: deceleration (mu g) and stopping distance (v0^2 / (2 mu g));
- dropped flat from 2 cm: the largest rebound after touchdown and the deepest penetration;
- dropped turning (0.3 rad, 4 rad/s) and sliding (0.8 m/s) with mu = 0.6: energy after 0.8 s.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from meltran_viz.contacts import ContactStepper, Ground
from meltran_viz.params import GRAVITY
from meltran_viz.robot import _root_joint
from meltran_viz.terrain import Segment, Terrain

try:
    import mujoco
except ImportError as exc:  # the optional extra
    raise SystemExit(f"crosscheck_mujoco: {exc}; install the extra: pip install -e '.[mujoco]'") from None

DT = 1e-3  # [s]
HALF = 0.05  # [m]
MASS = 1.0  # [kg]

MJCF = """
<mujoco>
  <option timestep="{dt}" gravity="0 0 -{g}" cone="elliptic" integrator="implicitfast"/>
  <worldbody>
    <geom type="plane" size="5 5 0.1" friction="{mu} 0 0"/>
    <body pos="0 0 {z0}">
      <joint name="x" type="slide" axis="1 0 0"/>
      <joint name="z" type="slide" axis="0 0 1"/>
      <joint name="pitch" type="hinge" axis="0 1 0"/>
      <geom type="box" size="{h} {h} {h}" mass="{m}" friction="{mu} 0 0"/>
    </body>
  </worldbody>
</mujoco>
"""


def _pinocchio(mu: float, q0: np.ndarray, v0: np.ndarray, n: int) -> tuple[np.ndarray, np.ndarray, ContactStepper]:
    model = pin.Model()
    jid = model.addJoint(0, _root_joint(), pin.SE3.Identity(), "block")
    model.appendBodyToJoint(jid, pin.Inertia.FromBox(MASS, 2 * HALF, 2 * HALF, 2 * HALF), pin.SE3.Identity())
    flat = Terrain(segments=(Segment(10.0, 0.0),), goal=1.0, x0=-5.0)
    corners = [(jid, np.array([sx * HALF, 0.0, sz * HALF])) for sx in (-1, 1) for sz in (-1, 1)]
    stepper = ContactStepper(model, corners, Ground(flat), mu, DT)
    qs, vs = [q0], [v0]
    for _ in range(n):
        step = stepper.step(qs[-1], vs[-1], np.zeros(3))
        qs.append(step.q)
        vs.append(step.v)
    return np.array(qs), np.array(vs), stepper


def _mujoco(mu: float, q0: np.ndarray, v0: np.ndarray, n: int) -> tuple[np.ndarray, np.ndarray]:
    """(n+1, 3) q and v in the same coordinates (x, z, pitch); MuJoCo's body starts at z0 = q0[1]."""
    xml = MJCF.format(dt=DT, g=GRAVITY, mu=mu, z0=0.0, h=HALF, m=MASS)
    model = mujoco.MjModel.from_xml_string(xml)
    data = mujoco.MjData(model)
    data.qpos[:] = q0
    data.qvel[:] = v0
    qs, vs = [data.qpos.copy()], [data.qvel.copy()]
    for _ in range(n):
        mujoco.mj_step(model, data)
        qs.append(data.qpos.copy())
        vs.append(data.qvel.copy())
    return np.array(qs), np.array(vs)


def _energy(q: np.ndarray, v: np.ndarray) -> float:
    inertia = MASS * (2 * HALF) ** 2 / 6.0  # [kg m^2] cube about an axis through its centre
    return float(0.5 * MASS * (v[0] ** 2 + v[1] ** 2) + 0.5 * inertia * v[2] ** 2 + MASS * GRAVITY * q[1])


def main() -> None:
    mu, v0 = 0.5, 1.0
    start, speed = np.array([0.0, HALF, 0.0]), np.array([v0, 0.0, 0.0])
    print(f"sliding at {v0} m/s, mu = {mu}: deceleration [m/s^2], stopping distance [m]")
    print(f"  closed form  {mu * GRAVITY:8.4f}  {v0**2 / (2 * mu * GRAVITY):8.4f}")
    for name, (qs, vs) in (
        ("contacts.py", _pinocchio(mu, start, speed, 400)[:2]),
        ("MuJoCo", _mujoco(mu, start, speed, 400)),
    ):
        print(f"  {name:11s}  {-(vs[101, 0] - vs[1, 0]) / (100 * DT):8.4f}  {qs[-1, 0] - qs[0, 0]:8.4f}")

    print("dropped flat from 2 cm: largest rebound after touchdown [mm], deepest penetration [mm]")
    drop = np.array([0.0, HALF + 0.02, 0.0])
    for name, (qs, _) in (
        ("contacts.py", _pinocchio(0.8, drop, np.zeros(3), 300)[:2]),
        ("MuJoCo", _mujoco(0.8, drop, np.zeros(3), 300)),
    ):
        landed = int(np.argmax(qs[:, 1] < HALF + 1e-4))
        rebound = 1e3 * (qs[landed:, 1].max() - HALF)
        print(f"  {name:11s}  {rebound:8.3f}  {1e3 * (HALF - qs[:, 1].min()):8.3f}")

    print("dropped turning and sliding, mu = 0.6: energy at 0 s and after 0.8 s [J] (no gain allowed)")
    q0, v_turn = np.array([0.0, 0.15, 0.3]), np.array([0.8, 0.0, 4.0])
    for name, (qs, vs) in (
        ("contacts.py", _pinocchio(0.6, q0, v_turn, 800)[:2]),
        ("MuJoCo", _mujoco(0.6, q0, v_turn, 800)),
    ):
        energies = [_energy(q, v) for q, v in zip(qs, vs, strict=True)]
        print(f"  {name:11s}  {energies[0]:8.4f}  {energies[-1]:8.4f}  (max {max(energies):.4f})")


if __name__ == "__main__":
    main()
