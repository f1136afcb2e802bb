"""Meltran II drawn from its Pinocchio visual model with viser primitives.

Each visual geometry of the URDF (boxes, cylinders, spheres) becomes a viser
node under a frame per joint; a configuration ``q`` (the ``Frame.q`` of the log)
is shown by placing the joint frames from Pinocchio's forward kinematics.
This is drawing only: the walker computed ``q``.
"""

from __future__ import annotations

import coal
import numpy as np
import pinocchio as pin
import viser

from ..errors import ModelError
from ..robot import MeltranModel

ROOT = "/world/robot"  # under the world frame of scene.py
# The URDF's blue/red soles would clash with pattern I / map M (blue) and steps / inhibited areas (red).
SOLE_RGB = {"left_foot_0": (240, 240, 240), "right_foot_0": (95, 95, 95)}  # light grey left, dark grey right


def _wxyz(rotation: np.ndarray) -> np.ndarray:
    """Pinocchio rotation matrix (3, 3) -> viser quaternion (w, x, y, z)."""
    return pin.Quaternion(rotation).coeffs()[[3, 0, 1, 2]]


def _rgb(color: np.ndarray) -> tuple[int, int, int]:
    r, g, b = (int(round(255 * float(c))) for c in color[:3])
    return r, g, b


class RobotView:
    """The robot in one scene; ``show(q)`` poses it."""

    def __init__(self, scene: viser.SceneApi, model: MeltranModel) -> None:
        self._model = model.model
        self._data = model.model.createData()  # own data: sessions draw in parallel threads
        self._joints: dict[int, viser.FrameHandle] = {}
        for k, geometry in enumerate(model.visual_model.geometryObjects):
            joint = int(geometry.parentJoint)
            if joint not in self._joints:
                self._joints[joint] = scene.add_frame(f"{ROOT}/joint{joint}", show_axes=False)
            self._add_geometry(scene, f"{ROOT}/joint{joint}/g{k}", geometry)

    @staticmethod
    def _add_geometry(scene: viser.SceneApi, name: str, geometry: pin.GeometryObject) -> None:
        shape, color = geometry.geometry, SOLE_RGB.get(geometry.name, _rgb(geometry.meshColor))
        placement = geometry.placement
        pose = {"position": placement.translation, "wxyz": _wxyz(placement.rotation)}
        if isinstance(shape, coal.Box):
            scene.add_box(name, color=color, dimensions=tuple(2.0 * shape.halfSide), **pose)
        elif isinstance(shape, coal.Cylinder):
            scene.add_cylinder(name, radius=shape.radius, height=2.0 * shape.halfLength, color=color, **pose)
        elif isinstance(shape, coal.Sphere):
            scene.add_icosphere(name, radius=shape.radius, color=color, **pose)
        else:
            raise ModelError(f"visual '{geometry.name}': cannot draw a {type(shape).__name__}")

    def show(self, q: tuple[float, ...]) -> None:
        """Place every joint frame for configuration ``q`` (nq,)."""
        pin.forwardKinematics(self._model, self._data, np.asarray(q, dtype=float))
        for joint, handle in self._joints.items():
            T_world_joint = self._data.oMi[joint]
            handle.position = T_world_joint.translation
            handle.wxyz = _wxyz(T_world_joint.rotation)


FALL_TILT = 1.1  # [rad] how far the drawn robot has tipped over at the end of a walk that fell


def fallen_pose(q: tuple[float, ...], pivot: tuple[float, float], tilt: float = FALL_TILT) -> tuple[float, ...]:
    """``q`` (nq,) turned about the sole at ``pivot`` (x, z) [m] by ``tilt`` [rad] forward, to draw a fall.

    The base is PX-PZ-RY (robot.py): q[0] = x, q[1] = z, q[2] = pitch, positive forward. A rigid
    rotation of the whole robot about the pivot: the hip swings forward and down around it, the
    joint angles stay as they were. Drawing only; the walk log ends where the robot fell.
    """
    c, s = np.cos(tilt), np.sin(tilt)
    dx, dz = q[0] - pivot[0], q[1] - pivot[1]
    x, z = pivot[0] + c * dx + s * dz, pivot[1] - s * dx + c * dz
    return (float(x), float(z), float(q[2] + tilt), *q[3:])
