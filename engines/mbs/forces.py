"""Force elements: applied forces and moments that enter ``f(q, q', t)``.

Each element turns into one force kernel of ``kernels.py`` with a row of float parameters and
a magnitude law (``constants.LAW_*``). A user function ``f(t, q, v) -> float`` gets the time
[s] and the global coordinate and velocity vectors (shape ``(n,)``); read a body's angle as
``q[system.coordinate_index(body, "theta")]``. Its derivatives are not known, so the Newton
iteration matrix leaves them out (the iteration still converges, only more slowly when the
function depends strongly on the state).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

from .bodies import check_body_name, check_point
from .constants import (
    F_DIRECTION_FORCE,
    F_LINE_FORCE,
    F_MOMENT,
    F_ROTATIONAL_SPRING_DAMPER,
    F_TRANSLATIONAL_SPRING_DAMPER,
    FORCE_PARAMETERS,
    GROUND,
    LAW_CONSTANT,
    LAW_SPEED,
    LAW_USER,
)
from .joints import _global_point

UserFunction = Callable  # f(t: float, q: ndarray (n,), v: ndarray (n,)) -> float


def _params(*values) -> list[float]:
    row = [0.0] * FORCE_PARAMETERS
    row[: len(values)] = [float(v) for v in values]
    return row


def _finite(name, value):
    value = float(value)
    if not math.isfinite(value):
        raise ValueError(f"{name} must be finite, got {value!r}")
    return value


@dataclass(frozen=True)
class _Force:
    name: str

    def __post_init__(self):
        if not isinstance(self.name, str) or not self.name:
            raise ValueError(f"name must be a non-empty string, got {self.name!r}")

    function = None

    def check_function(self):
        if self.function is not None and not callable(self.function):
            raise ValueError(f"function must be callable f(t, q, v) -> float, got {self.function!r}")


@dataclass(frozen=True)
class Moment(_Force):
    """Moment [Nm] on ``body`` (counter-clockwise positive), reacted by ground.

    ``M = value - damping * omega_body`` (constant or speed-proportional), or
    ``M = function(t, q, v)`` when a user function is given.
    """

    body: str = ""
    value: float = 0.0
    damping: float = 0.0
    function: UserFunction | None = None

    def __post_init__(self):
        super().__post_init__()
        object.__setattr__(self, "body", check_body_name("body", self.body))
        if self.body == GROUND:
            raise ValueError("body must not be GROUND")
        object.__setattr__(self, "value", _finite("value", self.value))
        object.__setattr__(self, "damping", _finite("damping", self.damping))
        self.check_function()

    @property
    def bodies(self):
        return self.body, GROUND

    def law(self) -> int:
        if self.function is not None:
            return LAW_USER
        return LAW_SPEED if self.damping != 0.0 else LAW_CONSTANT

    def kernel(self, pose_i, pose_j):
        return F_MOMENT, _params(self.value, self.damping)


@dataclass(frozen=True)
class RotationalSpringDamper(_Force):
    """Torsional spring-damper between two bodies (a crankshaft section, an absolute damper).

    ``M = stiffness (theta_j - theta_i - free_angle) + damping (omega_j - omega_i)`` acts on
    body i and ``-M`` on body j. ``free_angle=None`` takes the initial relative angle.
    Units: Nm/rad, Nm s/rad, rad.
    """

    body_i: str = ""
    body_j: str = ""
    stiffness: float = 0.0
    damping: float = 0.0
    free_angle: float | None = None

    def __post_init__(self):
        super().__post_init__()
        object.__setattr__(self, "body_i", check_body_name("body_i", self.body_i))
        object.__setattr__(self, "body_j", check_body_name("body_j", self.body_j))
        object.__setattr__(self, "stiffness", _finite("stiffness", self.stiffness))
        object.__setattr__(self, "damping", _finite("damping", self.damping))

    @property
    def bodies(self):
        return self.body_i, self.body_j

    def law(self) -> int:
        return LAW_CONSTANT

    def kernel(self, pose_i, pose_j):
        free = pose_j[2] - pose_i[2] if self.free_angle is None else float(self.free_angle)
        return F_ROTATIONAL_SPRING_DAMPER, _params(self.stiffness, self.damping, free)


@dataclass(frozen=True)
class PointForce(_Force):
    """Force of magnitude F [N] between point_i on body i and point_j on body j.

    ``direction=None``: along the line from P_i to P_j; F > 0 pushes the points apart
    (+F e on P_j, -F e on P_i, e the unit vector from P_i to P_j).
    ``direction=(ux, uy)``: along that direction fixed in body-i axes, +F e on P_j and
    -F e on P_i (the gas force between piston j and engine block i along the cylinder axis).
    ``F = value`` or ``F = function(t, q, v)``.
    """

    body_i: str = ""
    body_j: str = ""
    point_i: tuple[float, float] = (0.0, 0.0)
    point_j: tuple[float, float] = (0.0, 0.0)
    value: float = 0.0
    function: UserFunction | None = None
    direction: tuple[float, float] | None = None

    def __post_init__(self):
        super().__post_init__()
        object.__setattr__(self, "body_i", check_body_name("body_i", self.body_i))
        object.__setattr__(self, "body_j", check_body_name("body_j", self.body_j))
        object.__setattr__(self, "point_i", check_point("point_i", self.point_i))
        object.__setattr__(self, "point_j", check_point("point_j", self.point_j))
        object.__setattr__(self, "value", _finite("value", self.value))
        if self.direction is not None:
            ux, uy = check_point("direction", self.direction)
            norm = math.hypot(ux, uy)
            if norm == 0.0:
                raise ValueError("direction must be a nonzero vector")
            object.__setattr__(self, "direction", (ux / norm, uy / norm))
        self.check_function()

    @property
    def bodies(self):
        return self.body_i, self.body_j

    def law(self) -> int:
        return LAW_USER if self.function is not None else LAW_CONSTANT

    def kernel(self, pose_i, pose_j):
        if self.direction is None:
            return F_LINE_FORCE, _params(*self.point_i, *self.point_j, self.value)
        return F_DIRECTION_FORCE, _params(*self.point_i, *self.point_j, *self.direction, self.value)


@dataclass(frozen=True)
class TranslationalSpringDamper(_Force):
    """Linear spring-damper between point_i and point_j along their connecting line.

    Tension ``T = stiffness (|d| - free_length) + damping d|d|/dt`` pulls the points together
    (d = P_j - P_i). ``free_length=None`` takes the initial distance. Units: N/m, N s/m, m.
    """

    body_i: str = ""
    body_j: str = ""
    point_i: tuple[float, float] = (0.0, 0.0)
    point_j: tuple[float, float] = (0.0, 0.0)
    stiffness: float = 0.0
    damping: float = 0.0
    free_length: float | None = None

    def __post_init__(self):
        super().__post_init__()
        object.__setattr__(self, "body_i", check_body_name("body_i", self.body_i))
        object.__setattr__(self, "body_j", check_body_name("body_j", self.body_j))
        object.__setattr__(self, "point_i", check_point("point_i", self.point_i))
        object.__setattr__(self, "point_j", check_point("point_j", self.point_j))
        object.__setattr__(self, "stiffness", _finite("stiffness", self.stiffness))
        object.__setattr__(self, "damping", _finite("damping", self.damping))

    @property
    def bodies(self):
        return self.body_i, self.body_j

    def law(self) -> int:
        return LAW_CONSTANT

    def kernel(self, pose_i, pose_j):
        if self.free_length is None:
            pix, piy = _global_point(pose_i, self.point_i)
            pjx, pjy = _global_point(pose_j, self.point_j)
            free = math.hypot(pjx - pix, pjy - piy)
        else:
            free = float(self.free_length)
        return F_TRANSLATIONAL_SPRING_DAMPER, _params(
            *self.point_i, *self.point_j, self.stiffness, self.damping, free
        )


FORCE_TYPES = (Moment, RotationalSpringDamper, PointForce, TranslationalSpringDamper)
