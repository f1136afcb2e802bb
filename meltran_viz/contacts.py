"""Frictional unilateral point contacts against HC terrain, stepped with Pinocchio's ADMM solver.

The time-stepping (velocity-level) scheme of the Simple simulator (INRIA), with
Pinocchio's own constraint solver for the contact impulses:

    v_free = v + M_eff^-1 dt (tau - h)          free velocity (servo, gravity, Coriolis)
    G      = J M_eff^-1 J^T                      Delassus operator of the active contacts
    find lambda in K (Coulomb cones, mu) with sigma = G lambda + g in K*, lambda . sigma = 0
    v+     = v_free + M_eff^-1 J^T lambda,       q+ = q + dt v+

``g = J v_free`` plus, on the normal rows, phi / dt for a point a distance phi
above the surface (the contact acts only if the point would reach it within the
step) or a Baumgarte term ``baumgarte * phi / dt`` for a point phi < 0 inside it
(pushes it out over a few steps, at most ``MAX_PUSH``). ``M_eff = M + dt diag(damping)`` lets a caller
integrate joint-space damping implicitly (the servo of ``multibody.py``); it is
passed to Pinocchio as extra armature, so the CRBA's mass matrix is M_eff (its Cholesky gives M_eff^-1).

Surfaces (docs/formats.md §1): every tread is a horizontal plane (normal world +z)
over its x range; every step or ditch edge is a vertical riser wall (normal -x
facing a wall that rises ahead, +x for one that falls ahead) from the lower
side's tread (or -infinity over a ditch) up to the higher tread; the top corner
of every edge carries a sole that rests across it (a contact at the point of the
sole above the corner, its Jacobian and force shared by the sole's two end
points by the lever rule). The model is
planar: the cones are 3D, but the lateral (world y) rows of J are zero, so the
lateral impulse the solver returns is zero.

World (x, z) in [m], times in [s], impulses in [N s], forces in [N].
"""

from __future__ import annotations

import math
from bisect import bisect_right
from typing import NamedTuple

import numpy as np
import pinocchio as pin

from .errors import MeltranError
from .terrain import Terrain

ACTIVE_GAP = 0.005  # [m] a point this close to a surface is a candidate contact of the step
RISER_REACH = 0.01  # [m] a riser acts on points up to this far in front of it (or inside it)
MAX_PUSH = 0.05  # [m/s] the fastest the Baumgarte correction pushes a penetrating point out
CORNER = 0.002  # [m] a point less than this below a riser's top rests on the tread, not the riser

TREAD, RISER_BACK, RISER_FRONT = 0, 1, 2  # surface kinds: tread (+z), riser facing -x, riser facing +x
# the contact frame of each surface kind: rows (tangent 1, tangent 2, normal) in world (x, y, z)
_FRAMES = np.array(
    [
        [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],  # TREAD: normal +z
        [[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]],  # RISER_BACK: normal -x
        [[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]],  # RISER_FRONT: normal +x
    ]
)


class Contact(NamedTuple):
    """One candidate contact of a step: a point against one surface (a named tuple: a step makes several)."""

    point: int  # index of the contact point
    kind: int  # TREAD, RISER_BACK or RISER_FRONT
    phi: float  # [m] signed distance to the surface (negative: inside)
    other: int = -1  # a ground corner under a sole: the sole's other end point, and ...
    blend: float = 0.0  # ... where between them: the point (1 - blend) p[point] + blend p[other]


class Ground:
    """The terrain's treads and risers as contact surfaces (docs/formats.md §1)."""

    def __init__(self, terrain: Terrain) -> None:
        self.terrain = terrain
        self._walls = [(e.x, e.z_left, e.z_right) for e in terrain.edges()]  # [m]
        self._wall_x = [w[0] for w in self._walls]
        # the top corner of every edge: where a sole resting across the edge is carried
        self.corners = [(x, max(z for z in (zl, zr) if z is not None)) for x, zl, zr in self._walls]
        self._corner_x = [c[0] for c in self.corners]  # [m] sorted (edges run left to right)
        self._risers = [(x, *_riser(zl, zr)) for x, zl, zr in self._walls]  # (x, top [m] or None, facing)
        heights = [seg.height for seg in terrain.segments if seg.height is not None]
        self._top = max(heights, default=-np.inf)  # [m] the highest tread

    def under(self, heel: int, toe: int, a: tuple[float, float], b: tuple[float, float]) -> list[Contact]:
        """Candidate contacts of ground corners strictly between the sole end points ``a``, ``b`` (world x, z)."""
        out: list[Contact] = []
        (xa, za), (xb, zb) = a, b
        if xb - xa <= CORNER:  # a sole on end (or turned over): its end points do the work
            return out
        corners, k = self.corners, bisect_right(self._corner_x, xa)  # the first corner right of xa
        while k < len(corners) and corners[k][0] < xb:
            xc, zc = corners[k]
            k += 1
            s = (xc - xa) / (xb - xa)
            phi = za + s * (zb - za) - zc
            if phi < ACTIVE_GAP:
                out.append(Contact(heel, TREAD, phi, toe, s))
        return out

    def contacts(self, index: int, x: float, z: float) -> list[Contact]:
        """Candidate contacts of point ``index`` at world (x, z) [m]."""
        if z - self._top >= ACTIVE_GAP:  # above every tread and riser: nothing to touch
            return []
        out = []
        h = self.terrain.height_at(x)
        if h is not None and z - h < ACTIVE_GAP:
            out.append(Contact(index, TREAD, z - h))
        walls = self._wall_x
        i = bisect_right(walls, x + RISER_REACH)  # walls[:i] are left of x + RISER_REACH: the last two may act
        for j in range(max(0, i - 2), i):
            if walls[j] < x - RISER_REACH:
                continue
            x_e, high, kind = self._risers[j]
            if high is None or z > high - CORNER:
                continue
            out.append(Contact(index, kind, x_e - x if kind == RISER_BACK else x - x_e))
        if len(out) > 1:
            inside = [c for c in out if c.phi < 0.0]
            if len(inside) > 1:  # inside a corner of the ground: it leaves by the nearest face only
                nearest = max(inside, key=lambda c: c.phi)
                out = [c for c in out if c.phi >= 0.0 or c is nearest]
        return out


class StepResult(NamedTuple):
    """One time step of ``ContactStepper`` (a named tuple: one per servo tick)."""

    q: np.ndarray  # (nq,) configuration after the step
    v: np.ndarray  # (nv,) velocity after the step
    dv: np.ndarray  # (nv,) v+ - v
    forces: np.ndarray  # (n_points, 2) [N] mean world (x, z) contact force on each point over the step
    contacts: tuple[Contact, ...]  # the candidate contacts of the step
    normal_impulses: np.ndarray  # (n_contacts,) [N s] normal impulse of each candidate


class ContactStepper:
    """Time stepping of a Pinocchio model with point contacts (module docstring).

    ``points`` are (joint id, position in the joint frame [m]) pairs; Pinocchio
    frames are added to a private copy of ``model`` for them.
    """

    def __init__(
        self,
        model: pin.Model,
        points: list[tuple[int, np.ndarray]],
        ground: Ground,
        mu: float,
        dt: float,
        baumgarte: float = 0.2,
        soles: tuple[tuple[int, int], ...] = (),
    ) -> None:
        if not mu >= 0:
            raise MeltranError(f"contact: friction coefficient mu must be >= 0, got {mu}")
        self.model = pin.Model(model)
        if any(self.model.existFrame(f"contact_{k}") for k in range(len(points))):
            raise MeltranError("contact: the model already has frames named contact_<k>")
        self.frames = [
            self.model.addFrame(
                pin.Frame(f"contact_{k}", jid, pin.SE3(np.eye(3), np.asarray(p, float)), pin.FrameType.OP_FRAME)
            )
            for k, (jid, p) in enumerate(points)
        ]
        self.data = self.model.createData()
        self.ground, self.dt, self.baumgarte = ground, dt, baumgarte
        self.soles = soles  # (heel, toe) point pairs on one rigid sole each: ground corners under them carry it
        self._cones: list[pin.StdVec_ConstraintModel] = []
        self._cone_datas: list[pin.StdVec_ConstraintData] = []
        for n in range(4 * len(points) + 1):
            models, datas = pin.StdVec_ConstraintModel(), pin.StdVec_ConstraintData()
            for _ in range(n):
                cm = pin.PointContactConstraintModel(self.model, 1)
                cm.setFriction(mu)
                models.append(cm)
                datas.append(cm.createData())
            self._cones.append(models)
            self._cone_datas.append(datas)
        self.solver = pin.ADMMConstraintSolver(3 * len(points))
        self.settings = pin.ADMMSolverSettings()
        self.settings.max_iterations = 200
        self.settings.absolute_feasibility_tol = 1e-9
        self.settings.absolute_complementarity_tol = 1e-9
        self.settings.relative_feasibility_tol = 1e-8
        self.settings.relative_complementarity_tol = 1e-8
        self.settings.anderson_capacity = 5  # Anderson acceleration: about half the iterations on these problems
        self.result = pin.ADMMSolverResult()
        self._last_key: tuple[tuple[int, int, int], ...] = ()
        self._last_lam = np.zeros(0)
        self._damping_key: bytes | None = None  # the damping the model's armature holds
        self.positions: list[tuple[float, float]] = []  # [m] world (x, z) of the points at the prepared q
        self._armature = np.array(self.model.armature, float)  # [kg m^2] the model's own rotor inertias

    def point_positions(self, q: np.ndarray) -> np.ndarray:
        """(n_points, 2) [m] world (x, z) of the contact points at q."""
        pin.framesForwardKinematics(self.model, self.data, q)
        return np.array([self.data.oMf[f].translation[[0, 2]] for f in self.frames])

    def prepare(self, q: np.ndarray, v: np.ndarray) -> None:
        """Compute at (q, v) what a step and its caller read: J and the points' positions (``v``: unused)."""
        model, data = self.model, self.data
        pin.computeJointJacobians(model, data, q)  # forward kinematics and the joint Jacobians
        update = pin.updateFramePlacement
        self.positions = [(x, z) for x, _, z in (update(model, data, f).translation.tolist() for f in self.frames)]

    def step(
        self,
        q: np.ndarray,
        v: np.ndarray,
        tau: np.ndarray,
        damping: np.ndarray | None = None,
        prepared: bool = False,
    ) -> StepResult:
        """Advance (q, v) by dt under generalized force ``tau`` (nv,) [N, N m]; ``damping`` (nv,) implicit.

        ``prepared``: ``prepare(q, v)`` was the last computation on this stepper's data.
        """
        model, data, dt = self.model, self.data, self.dt
        if not prepared:
            self.prepare(q, v)
        key = None if damping is None else damping.tobytes()
        if key != self._damping_key:  # M_eff changes with the damping only: set the armature when it does
            model.armature = self._armature if damping is None else self._armature + dt * damping
            self._damping_key = key
        pin.crba(model, data, q)  # M_eff: the damping enters as armature
        pin.cholesky.decompose(model, data)
        m_inv = pin.cholesky.computeMinv(model, data)  # M_eff^-1, both triangles
        v_free = v + dt * pin.aba(model, data, q, v, tau)  # ABA: M_eff^-1 (tau - h) in one pass
        contacts = self._candidates()
        if not contacts:
            forces = np.zeros((len(self.frames), 2))
            return StepResult(q + dt * v_free, v_free, v_free - v, forces, (), np.zeros(0))
        jac = self._jacobian(contacts)  # (3n, nv) rows (tangent 1, tangent 2, normal) of each contact
        m_jt = m_inv @ jac.T  # (nv, 3n)
        g = jac @ v_free
        g[2::3] += [(c.phi / dt if c.phi > 0 else max(self.baumgarte * c.phi / dt, -MAX_PUSH)) for c in contacts]
        key_c = tuple((c.point, c.kind, c.other) for c in contacts)
        if key_c == self._last_key:  # the same contacts as the last step: warm start from its impulses
            self.result.setConstraintImpulseGuess(self._last_lam)
        lam = self._solve(jac @ m_jt, g, len(contacts))
        values = lam.tolist()
        if not math.isfinite(sum(values)):  # a NaN or an infinity anywhere makes the sum one
            raise MeltranError("contact: the ADMM solver returned a non-finite impulse")
        self._last_key, self._last_lam = key_c, lam
        v_next = v_free + m_jt @ lam
        forces = self._point_forces(contacts, values)
        return StepResult(q + dt * v_next, v_next, v_next - v, forces, tuple(contacts), lam[2::3])

    def _candidates(self) -> list[Contact]:
        """The candidate contacts at the prepared q: each point against the surfaces, then corners under soles."""
        contacts: list[Contact] = []
        ground, positions = self.ground, self.positions
        for k, (x, z) in enumerate(positions):
            contacts.extend(ground.contacts(k, x, z))
        for heel, toe in self.soles:
            contacts.extend(ground.under(heel, toe, positions[heel], positions[toe]))
        return contacts

    def _jacobian(self, contacts: list[Contact]) -> np.ndarray:
        """(3n, nv) contact-frame Jacobian: each contact's (tangent 1, tangent 2, normal) rows."""
        rows = self._linear_jacobians(contacts)  # n (3, nv) world-aligned blocks
        if all(c.kind == TREAD for c in contacts):  # a tread's frame is the world's
            return np.concatenate(rows)
        return np.matmul(_FRAMES[[c.kind for c in contacts]], np.array(rows)).reshape(-1, self.model.nv)

    def _point_forces(self, contacts: list[Contact], lam: list[float]) -> np.ndarray:
        """(n_points, 2) [N] mean world (x, z) force on each point; a corner's goes to its sole by the lever rule."""
        out = [[0.0, 0.0] for _ in self.frames]
        values = [x / self.dt for x in lam]
        for i, c in enumerate(contacts):
            t1, n = values[3 * i], values[3 * i + 2]
            fx, fz = (t1, n) if c.kind == TREAD else ((-n if c.kind == RISER_BACK else n), t1)
            w = 1.0 - c.blend
            out[c.point][0] += w * fx
            out[c.point][1] += w * fz
            if c.other >= 0:
                out[c.other][0] += c.blend * fx
                out[c.other][1] += c.blend * fz
        return np.array(out)

    def _linear_jacobians(self, contacts: list[Contact]) -> list[np.ndarray]:
        """(3, nv) world-aligned linear Jacobian of each contact's point (a corner's: blended on its sole)."""
        model, data, frames = self.model, self.data, self.frames
        jacobian, world = pin.getFrameJacobian, pin.LOCAL_WORLD_ALIGNED
        cache: dict[int, np.ndarray] = {}
        rows = []
        for c in contacts:
            for k in (c.point, c.other) if c.other >= 0 else (c.point,):
                if k not in cache:
                    cache[k] = jacobian(model, data, frames[k], world)[:3]
            if c.other < 0:
                rows.append(cache[c.point])
            else:
                rows.append((1.0 - c.blend) * cache[c.point] + c.blend * cache[c.other])
        return rows

    def _solve(self, delassus: np.ndarray, g: np.ndarray, n: int) -> np.ndarray:
        """The contact impulses [N s] from Pinocchio's ADMM solver (NCP with De Saxce correction)."""
        self.solver.solve(
            pin.DelassusOperatorDense(delassus), g, self._cones[n], self._cone_datas[n], self.settings, self.result
        )
        return np.asarray(self.result.retrieveConstraintImpulses(), dtype=float)


def _riser(z_left: float | None, z_right: float | None) -> tuple[float | None, int]:
    """(top [m], facing) of the riser of an edge between treads at z_left, z_right (None: a ditch)."""
    left = z_left if z_left is not None else -np.inf
    right = z_right if z_right is not None else -np.inf
    high = z_right if left < right else z_left
    return high, (RISER_BACK if high == z_right else RISER_FRONT)
