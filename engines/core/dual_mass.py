"""The dual-mass flywheel's arc spring: the one definition of its moment, used by every model.

Twist ``theta = phi_primary - phi_secondary`` [rad], positive when the engine drives the load. The spring is
symmetric in the twist (:class:`~engines.description.drivetrain.DualMass`): stage k's stiffness from the
previous stage's ``until_deg`` to its own, the last stage's stiffness beyond it, the end stop's stiffness
added past ``stop_deg``. Friction (Coulomb) and viscous damping act on the relative speed; only the
multibody model can carry the friction and the stops, the frequency model linearises the spring.
"""

import math

import numpy as np

from engines.description.drivetrain import DualMass


def _breaks(dual_mass: DualMass) -> tuple[np.ndarray, np.ndarray]:
    """Twists [rad] where the slope changes and the slopes [Nm/rad] on each interval (stop included)."""
    stages = dual_mass.spring_stages
    edges = [math.radians(s.until_deg) for s in stages[:-1]]
    slopes = [s.stiffness_nm_per_rad for s in stages]
    stop = math.radians(dual_mass.stop_deg)
    if edges and stop < edges[-1]:
        raise ValueError("stop_deg below a stage's until_deg")
    return np.array([*edges, stop]), np.array([*slopes, slopes[-1] + dual_mass.stop_stiffness_nm_per_rad])


def spring_moment_nm(dual_mass: DualMass, twist_rad):
    """The arc spring's moment [Nm] at a twist [rad] (stops included, odd in the twist); scalar or array."""
    edges, slopes = _breaks(dual_mass)
    theta = np.abs(np.asarray(twist_rad, dtype=float))
    lo = np.concatenate([[0.0], edges])
    hi = np.concatenate([edges, [np.inf]])
    moment = (slopes * np.clip(theta[..., None] - lo, 0.0, hi - lo)).sum(axis=-1)
    return np.sign(twist_rad) * moment


def tangent_stiffness_nm_per_rad(dual_mass: DualMass, twist_rad: float) -> float:
    """Slope of the spring curve at a twist [Nm/rad] (the right-hand slope at a break)."""
    edges, slopes = _breaks(dual_mass)
    return float(slopes[int(np.searchsorted(edges, abs(twist_rad), side="right"))])


def twist_at_moment_rad(dual_mass: DualMass, moment_nm: float) -> float:
    """The twist [rad] at which the spring carries ``moment_nm`` (the inverse of the monotonic curve)."""
    edges, slopes = _breaks(dual_mass)
    target = abs(moment_nm)
    start, carried = 0.0, 0.0
    for edge, slope in zip([*edges, np.inf], slopes, strict=True):
        step = slope * (edge - start)
        if carried + step >= target:
            return math.copysign(start + (target - carried) / slope, moment_nm)
        start, carried = edge, carried + step
    raise AssertionError("unreachable: the last interval is unbounded")


def stage_interval_rad(dual_mass: DualMass, twist_rad: float) -> tuple[float, float]:
    """The interval of |twist| [rad] on which the spring has the slope it has at ``twist_rad``."""
    edges, _ = _breaks(dual_mass)
    k = int(np.searchsorted(edges, abs(twist_rad), side="right"))
    bounds = np.concatenate([[0.0], edges, [np.inf]])
    return float(bounds[k]), float(bounds[k + 1])


def deadband_stages(dual_mass: DualMass) -> list[tuple[float, float]]:
    """The spring curve as a sum of dead-band springs ``k_i sign(t) max(|t| - gap_i, 0)``: ``[(gap_i [rad], k_i
    [Nm/rad])]``, gap 0 first, each k the change of slope at its break (the stop's stiffness at ``stop_deg``).
    :func:`spring_moment_nm` equals their sum at every twist (a test checks it)."""
    edges, slopes = _breaks(dual_mass)
    gaps = [0.0, *edges.tolist()]
    steps = np.diff(np.concatenate([[0.0], slopes]))
    return [(float(g), float(k)) for g, k in zip(gaps, steps, strict=True) if k != 0.0]
