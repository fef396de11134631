"""Joints: holonomic constraints ``g(q, t) = 0`` between two bodies (or a body and ground).

Every joint names two bodies ``body_i`` and ``body_j`` (either may be ``GROUND``) and turns
into one constraint kernel of ``kernels.py`` with a row of float parameters. Defaults that
depend on the geometry (locked relative angle, prismatic offset, rod length) are taken from
the initial poses when the system is assembled, so a model built in its initial position is
consistent.

Reactions (``results.py``): the multipliers ``lambda`` give the generalized force
``-G_i^T lambda`` that the joint exerts on body i; it is reported at the joint point on
body i (``point_i``), in global axes and in the joint axes listed in each class.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .bodies import check_body_name, check_point
from .constants import (
    C_ANGULAR_VELOCITY,
    C_DISTANCE,
    C_FIXED,
    C_GEAR,
    C_PRISMATIC,
    C_REVOLUTE,
    CONSTRAINT_PARAMETERS,
)


def _global_point(pose, point):
    x, y, th = pose
    c, s = math.cos(th), math.sin(th)
    return x + c * point[0] - s * point[1], y + s * point[0] + c * point[1]


def _params(*values) -> list[float]:
    row = [0.0] * CONSTRAINT_PARAMETERS
    row[: len(values)] = [float(v) for v in values]
    return row


@dataclass(frozen=True)
class _Joint:
    name: str
    body_i: str
    body_j: str

    def __post_init__(self):
        if not isinstance(self.name, str) or not self.name:
            raise ValueError(f"name must be a non-empty string, got {self.name!r}")
        object.__setattr__(self, "body_i", check_body_name("body_i", self.body_i))
        object.__setattr__(self, "body_j", check_body_name("body_j", self.body_j))
        if self.body_i == self.body_j:
            raise ValueError(f"joint {self.name!r}: body_i and body_j must differ, both are {self.body_i!r}")

    def frame_angle(self) -> float:
        """Angle of the joint axes in the frame of body i [rad]."""
        return 0.0


@dataclass(frozen=True)
class RevoluteJoint(_Joint):
    """Pin joint: point_i on body i coincides with point_j on body j (2 equations).

    Joint axes: the axes of body i. The reaction moment at the pin is zero.
    """

    point_i: tuple[float, float] = (0.0, 0.0)
    point_j: tuple[float, float] = (0.0, 0.0)

    def __post_init__(self):
        super().__post_init__()
        object.__setattr__(self, "point_i", check_point("point_i", self.point_i))
        object.__setattr__(self, "point_j", check_point("point_j", self.point_j))

    def kernel(self, pose_i, pose_j):
        return C_REVOLUTE, _params(*self.point_i, *self.point_j)


@dataclass(frozen=True)
class FixedJoint(RevoluteJoint):
    """Rigid connection: coincident points and locked relative angle (3 equations).

    ``theta_j - theta_i - angle = 0``; ``angle=None`` takes the initial relative angle.
    Joint axes: the axes of body i. For a body fixed to ground (``body_j=GROUND``) the
    reaction is the force ground exerts on the body; the force on the ground (the free
    force of an engine block) is its negative.
    """

    angle: float | None = None

    def kernel(self, pose_i, pose_j):
        angle = pose_j[2] - pose_i[2] if self.angle is None else float(self.angle)
        return C_FIXED, _params(*self.point_i, *self.point_j, angle)


@dataclass(frozen=True)
class PrismaticJoint(_Joint):
    """Translational joint: point_j slides on the line through point_i along ``axis``.

    Equations: ``theta_j - theta_i - angle = 0`` and ``n . (P_j - P_i) - offset = 0`` where
    ``n`` is the unit normal (axis rotated by +90 degrees) in body-i axes. ``angle=None`` and
    ``offset=None`` take the initial values. Joint axes: (axis, normal) of body i, so the joint
    frame reaction is (axial force, side force, moment).
    """

    axis: tuple[float, float] = (1.0, 0.0)
    point_i: tuple[float, float] = (0.0, 0.0)
    point_j: tuple[float, float] = (0.0, 0.0)
    angle: float | None = None
    offset: float | None = None

    def __post_init__(self):
        super().__post_init__()
        ax, ay = check_point("axis", self.axis)
        norm = math.hypot(ax, ay)
        if norm == 0.0:
            raise ValueError("axis must be a nonzero vector")
        object.__setattr__(self, "axis", (ax / norm, ay / norm))
        object.__setattr__(self, "point_i", check_point("point_i", self.point_i))
        object.__setattr__(self, "point_j", check_point("point_j", self.point_j))

    def frame_angle(self) -> float:
        return math.atan2(self.axis[1], self.axis[0])

    def kernel(self, pose_i, pose_j):
        nx, ny = -self.axis[1], self.axis[0]
        angle = pose_j[2] - pose_i[2] if self.angle is None else float(self.angle)
        if self.offset is None:
            pix, piy = _global_point(pose_i, self.point_i)
            pjx, pjy = _global_point(pose_j, self.point_j)
            c, s = math.cos(pose_i[2]), math.sin(pose_i[2])
            offset = (c * nx - s * ny) * (pjx - pix) + (s * nx + c * ny) * (pjy - piy)
        else:
            offset = float(self.offset)
        return C_PRISMATIC, _params(*self.point_i, *self.point_j, nx, ny, offset, angle)


@dataclass(frozen=True)
class AngularVelocityDriver(_Joint):
    """Rheonomic driver ``theta_i - theta_j - omega t - theta0 = 0`` (thesis 4.2), 1 equation.

    ``theta0=None`` takes the initial relative angle. The reaction is the moment [Nm] the
    driver exerts on body i (reported as M, with Fx = Fy = 0).
    """

    omega: float = 0.0
    theta0: float | None = None

    def __post_init__(self):
        super().__post_init__()
        if not math.isfinite(float(self.omega)):
            raise ValueError(f"omega must be finite, got {self.omega!r}")

    def kernel(self, pose_i, pose_j):
        theta0 = pose_i[2] - pose_j[2] if self.theta0 is None else float(self.theta0)
        return C_ANGULAR_VELOCITY, _params(self.omega, theta0)


@dataclass(frozen=True)
class DistanceConstraint(_Joint):
    """Massless rod between point_i and point_j: ``(|P_j - P_i|^2 - L^2) / (2 L) = 0``.

    ``length=None`` takes the initial distance. Joint axes: x along the rod from P_i to P_j,
    so the joint-frame Fx on body i is the rod tension (positive pulls P_i towards P_j).
    """

    point_i: tuple[float, float] = (0.0, 0.0)
    point_j: tuple[float, float] = (0.0, 0.0)
    length: float | None = None

    def __post_init__(self):
        super().__post_init__()
        object.__setattr__(self, "point_i", check_point("point_i", self.point_i))
        object.__setattr__(self, "point_j", check_point("point_j", self.point_j))
        if self.length is not None and not float(self.length) > 0.0:
            raise ValueError(f"length must be > 0, got {self.length!r}")

    def kernel(self, pose_i, pose_j):
        if self.length is None:
            pix, piy = _global_point(pose_i, self.point_i)
            pjx, pjy = _global_point(pose_j, self.point_j)
            length = math.hypot(pjx - pix, pjy - piy)
            if length == 0.0:
                raise ValueError(f"joint {self.name!r}: initial distance is zero, give length")
        else:
            length = float(self.length)
        return C_DISTANCE, _params(*self.point_i, *self.point_j, length)


@dataclass(frozen=True)
class GearJoint(_Joint):
    """Gear pair (or chain, belt) between two bodies' angles: ``theta_i - ratio * theta_j - theta0 = 0``, 1 equation.

    ``ratio`` is signed: body i turns ``ratio`` times as fast as body j (negative: in the opposite sense, an
    external gear pair). ``theta0=None`` takes the initial value of ``theta_i - ratio * theta_j``. The joint
    carries no force and no moment about a fixed point of its own: only the moments on the two angles (the
    bodies need their own bearings). The reaction is the moment [Nm] the gear exerts on body i (reported as M,
    with Fx = Fy = 0); on body j it exerts ``-ratio`` times that, so the two powers cancel.
    """

    ratio: float = 1.0
    theta0: float | None = None

    def __post_init__(self):
        super().__post_init__()
        ratio = float(self.ratio)
        if not (math.isfinite(ratio) and ratio != 0.0):
            raise ValueError(f"ratio must be finite and nonzero, got {self.ratio!r}")
        object.__setattr__(self, "ratio", ratio)

    def kernel(self, pose_i, pose_j):
        theta0 = pose_i[2] - self.ratio * pose_j[2] if self.theta0 is None else float(self.theta0)
        return C_GEAR, _params(self.ratio, theta0)


JOINT_TYPES = (RevoluteJoint, FixedJoint, PrismaticJoint, AngularVelocityDriver, DistanceConstraint, GearJoint)
