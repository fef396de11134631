"""Slider-crank kinematics (thesis 2.2.1, eqs. 1-9), with an optional pin offset (desaxe).

The crank angle ``theta`` is measured from the cylinder axis in the direction of rotation.
Piston travel ``u`` is measured from the outermost position, positive towards the crank;
without pin offset that position is TDC at ``theta = 0`` and the formulas are eqs. 1-9 of the
thesis. With an offset ``e`` the pin runs on a line parallel to the axis at lateral distance
``e`` and true TDC lies at ``theta = asin(e / (l + r))``: ``tdc_deg`` then still means the shaft
angle at which the crank points along the cylinder axis.
"""

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class SliderCrankState:
    """Kinematics against the crank angle; arrays have the shape of ``theta``.

    u, du, ddu : piston travel [m] and its first and second derivatives by theta [m/rad, m/rad^2]
    sin_beta, cos_beta : rod angle from the cylinder axis
    sin_theta, cos_theta : of the crank angle itself (reused by the force calculation)
    """

    u: np.ndarray
    du: np.ndarray
    ddu: np.ndarray
    sin_beta: np.ndarray
    cos_beta: np.ndarray
    sin_theta: np.ndarray
    cos_theta: np.ndarray


def slider_crank(theta, crank_radius_m: float, rod_length_m: float, pin_offset_m: float = 0.0) -> SliderCrankState:
    """Piston travel and its derivatives by crank angle for any array of angles [rad]."""
    r, l, e = crank_radius_m, rod_length_m, pin_offset_m
    theta = np.asarray(theta, dtype=float)
    sin_t, cos_t = np.sin(theta), np.cos(theta)
    lateral = r * sin_t - e
    axial = np.sqrt(l * l - lateral * lateral)
    inv_axial = 1.0 / axial
    d_lateral = r * cos_t
    slope = lateral * inv_axial
    # position s = r cos + axial; u = s_max - s, so du = -ds and ddu = -d2s.
    du = r * sin_t + slope * d_lateral
    ddu = r * cos_t + (d_lateral * d_lateral * (1.0 + slope * slope) - lateral * r * sin_t) * inv_axial
    outermost = np.sqrt((l + r) ** 2 - e * e)
    return SliderCrankState(
        u=outermost - r * cos_t - axial,
        du=du,
        ddu=ddu,
        sin_beta=lateral / l,
        cos_beta=axial / l,
        sin_theta=sin_t,
        cos_theta=cos_t,
    )
