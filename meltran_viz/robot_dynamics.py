"""The dynamics quantities of Meltran II on one support sole (§3, §4): the contact wrench, the joint torques
and the zero-moment point for a motion (q, v, a), by Pinocchio's RNEA and the sole's frame Jacobian.

``RigidDynamics`` is a part of ``robot.MeltranModel`` (a mixin): it reads the model, its per-thread data and
the legs' sole frames. Forces in [N], moments and torques in [N m], positions in [m].
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
import pinocchio as pin

from .errors import MeltranError
from .leg_ik import Leg


class RigidDynamics:
    """Inverse dynamics of ``MeltranModel`` with the support sole as the only contact (module docstring)."""

    model: pin.Model

    if TYPE_CHECKING:  # what MeltranModel provides

        @property
        def data(self) -> pin.Data: ...

        def _support(self, support: str) -> Leg: ...

    def contact_wrench(self, q: np.ndarray, v: np.ndarray, a: np.ndarray, support: str) -> np.ndarray:
        """Ground reaction (F_x [N], F_z [N], M_y [N m]) at the support sole, world axes, for (q, v, a).

        The floating-base RNEA gives the generalized force the motion needs; the
        base has no actuator, so the contact wrench f alone supplies its three
        rows: J_base^T f = rnea[:3], with J the sole Jacobian (rows x, z, pitch).
        """
        return self._contact(q, v, a, support)[2]

    def joint_torques(self, q: np.ndarray, v: np.ndarray, a: np.ndarray, support: str) -> np.ndarray:
        """[N m] the six joint torques (``joint_names`` order) for the motion (q, v, a) on ``support``.

        M a + h = S^T tau + J^T f with the support sole as the only contact:
        f from the base rows (``contact_wrench``), then tau = rnea[3:] - J_joints^T f.
        The swing foot carries no load.
        """
        full, jac, f = self._contact(q, v, a, support)
        return np.asarray(full[3:] - jac[:, 3:].T @ f)

    def _contact(
        self, q: np.ndarray, v: np.ndarray, a: np.ndarray, support: str
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(rnea (nv,), sole Jacobian rows x, z, pitch (3, nv), contact wrench f (3,))."""
        sole = self._support(support).sole_frame
        full = pin.rnea(self.model, self.data, q, v, a)
        jac = pin.computeFrameJacobian(self.model, self.data, q, sole, pin.LOCAL_WORLD_ALIGNED)[[0, 2, 4], :]
        return full, jac, np.linalg.solve(jac[:, :3].T, full[:3])

    def zmp(self, q: np.ndarray, v: np.ndarray, a: np.ndarray, support: str) -> float:
        """[m] world x of the zero-moment point on the support sole's plane for the motion (q, v, a).

        The point where the ground reaction has no pitch moment: x_sole - M_y / F_z.
        """
        fx, fz, my = self.contact_wrench(q, v, a, support)
        if fz <= 0.0:
            raise MeltranError(f"zmp: vertical ground reaction {fz:.3f} N <= 0 on the {support} sole (foot lifts)")
        sole = pin.updateFramePlacement(self.model, self.data, self._support(support).sole_frame)
        sole_x = float(sole.translation[0])
        return sole_x - float(my) / float(fz)
