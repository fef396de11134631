"""Counterweights and balance shafts: their inertia forces, and free forces and moments per order.

Frame and sign conventions are those of :mod:`engines.kinetostatic.forces` (x horizontal, y vertical,
angles from y in the direction of rotation, free force = sum of the inertia forces the moving parts
hand to the block). Conventions of the description: :mod:`engines.description.layout`.

A rotating unbalance ``m e`` whose direction is at angle ``a(t)`` from the vertical hands the block
``m e (a'^2 (sin a, cos a) + a'' (cos a, -sin a))``. For a counterweight ``a = phi - angle_deg_j +
angle_deg``; for a balance shaft ``a = bank_deg[0] + phase_deg + speed_ratio * phi``.

Orders: a planar force is written as the complex signal ``w = F_y + i F_x`` (its angle from the
vertical in the direction of rotation is ``arg w``). Order n of it is the sum of a part turning with
the crank, ``W_+n exp(i n phi)``, and one turning against it, ``W_-n exp(-i n phi)``; the order-n
force traces an ellipse of semi-axes ``|W_+n| + |W_-n|`` and ``||W_+n| - |W_-n||``. The first is the
order's *amplitude* reported here (for a force along one line it is the usual amplitude). Moments
alike with ``mu = M_pitch + i M_yaw``: pitch ``sum z F_y`` (``free_moment_transverse``), yaw
``sum z F_x`` (``free_moment_vertical``), z from the flywheel end.
"""

from dataclasses import dataclass

import numpy as np

from engines.core.signals import totals_spectra
from engines.description.cranktrain import Cranktrain

ORDERS = tuple(k / 2 for k in range(1, 25))  # Orders of the per-order tables: 0.5, 1, ..., 12.
INTEGER_ORDERS = tuple(range(1, 13))  # Orders with their own scalars.
NEGLIGIBLE = 1e-9  # Share of the largest amplitude below which an order counts as absent.


@dataclass(frozen=True)
class Unbalances:
    """Inertia forces of the counterweights and balance shafts, shape (n_items, n_angles) each.

    axial_m, lateral_m : (n_items,) positions along and beside the crank axis
    kind : "counterweight" or "balance_shaft" per item
    """

    force_horizontal_n: np.ndarray
    force_vertical_n: np.ndarray
    axial_m: np.ndarray
    lateral_m: np.ndarray
    kind: tuple[str, ...]


def _rotating(me: np.ndarray, angle: np.ndarray, rate: np.ndarray, accel: np.ndarray):
    """Inertia force of unbalances ``me`` (k, 1) at ``angle`` (k, n) turning at ``rate``, ``accel``."""
    sin_a, cos_a = np.sin(angle), np.cos(angle)
    radial, tangential = me * rate**2, me * accel
    return radial * sin_a + tangential * cos_a, radial * cos_a - tangential * sin_a


def unbalances(spec: Cranktrain, shaft_deg: np.ndarray, omega_rad_s, alpha_rad_s2=0.0) -> Unbalances:
    """Inertia forces of every counterweight and balance shaft over the shaft angles ``shaft_deg``."""
    phi = np.deg2rad(np.asarray(shaft_deg, dtype=float))[None, :]
    omega = np.asarray(omega_rad_s, dtype=float)
    alpha = np.asarray(alpha_rad_s2, dtype=float)
    cranks = spec.cranks
    cws, shafts = spec.balancing.counterweights, spec.balancing.balance_shafts
    fx, fy, axial, lateral, kind = [], [], [], [], []
    if cws:
        offset = np.deg2rad([cw.angle_deg - cranks[cw.throw].angle_deg for cw in cws])[:, None]
        me = np.array([cw.mass_radius_kgm for cw in cws])[:, None]
        x, y = _rotating(me, phi + offset, omega, alpha)
        fx.append(x)
        fy.append(y)
        axial += [cranks[cw.throw].axial_position_m for cw in cws]
        lateral += [0.0] * len(cws)
        kind += ["counterweight"] * len(cws)
    if shafts:
        ratio = np.array([float(s.speed_ratio) for s in shafts])[:, None]
        start = np.deg2rad([spec.cylinders[0].bank_deg + s.phase_deg for s in shafts])[:, None]
        me = np.array([s.unbalance_kgm for s in shafts])[:, None]
        x, y = _rotating(me, start + ratio * phi, ratio * omega, ratio * alpha)
        fx.append(x)
        fy.append(y)
        axial += [s.axial_position_m for s in shafts]
        lateral += [s.lateral_position_m for s in shafts]
        kind += ["balance_shaft"] * len(shafts)
    n = phi.shape[1]
    return Unbalances(
        force_horizontal_n=np.vstack(fx) if fx else np.zeros((0, n)),
        force_vertical_n=np.vstack(fy) if fy else np.zeros((0, n)),
        axial_m=np.array(axial, dtype=float),
        lateral_m=np.array(lateral, dtype=float),
        kind=tuple(kind),
    )


def unbalance_totals(spec: Cranktrain, shaft_deg: np.ndarray, omega_rad_s, alpha_rad_s2=0.0) -> dict[str, np.ndarray]:
    """What the balancing adds to the engine totals: free forces, free moments and the roll moment
    of the balance shafts about the crank axis (``sum x F_y``), each shape (n,)."""
    u = unbalances(spec, shaft_deg, omega_rad_s, alpha_rad_s2)
    z, x = u.axial_m[:, None], u.lateral_m[:, None]
    return {
        "free_force_vertical_n": u.force_vertical_n.sum(axis=0),
        "free_force_horizontal_n": u.force_horizontal_n.sum(axis=0),
        "free_moment_transverse_nm": (z * u.force_vertical_n).sum(axis=0),
        "free_moment_vertical_nm": (z * u.force_horizontal_n).sum(axis=0),
        "balance_shaft_roll_moment_nm": (x * u.force_vertical_n).sum(axis=0),
    }


BALANCED_TOTALS = ("free_force_vertical_n", "free_force_horizontal_n", "free_moment_transverse_nm",
                   "free_moment_vertical_nm")  # Engine totals the balancing adds to.


def with_balancing(spec: Cranktrain, series: dict, shaft_deg: np.ndarray, omega_rad_s,
                   alpha_rad_s2=0.0) -> dict[str, np.ndarray]:
    """The engine totals of ``series`` with the counterweights and balance shafts added, and
    ``balance_shaft_roll_moment_nm``."""
    add = unbalance_totals(spec, shaft_deg, omega_rad_s, alpha_rad_s2)
    out = {name: series[name] + add[name] for name in BALANCED_TOTALS}
    out["balance_shaft_roll_moment_nm"] = add["balance_shaft_roll_moment_nm"]
    return out


def rotating_from_spectra(vertical: np.ndarray, horizontal: np.ndarray, cycle_deg: float,
                          orders=ORDERS) -> tuple[np.ndarray, np.ndarray]:
    """``(W_+, W_-)`` from the one-sided spectra ``rfft(x) / n`` of the two real components (n samples over one
    cycle): ``W_+ = V_j + i H_j``, ``W_- = conj(V_j) + i conj(H_j)`` at ``j = order * revolutions``."""
    samples = 2 * (vertical.size - 1)  # an even grid; an odd one has 2 (size - 1) + 1 samples
    index = np.asarray(orders, dtype=float) * (cycle_deg / 360.0)
    whole = np.rint(index)
    valid = (np.abs(index - whole) <= 1e-9) & (2 * whole < samples)  # e.g. no half orders in a two-stroke cycle
    j = np.where(valid, whole, 0).astype(int)
    v, h = vertical[j], horizontal[j]
    return np.where(valid, v + 1j * h, 0.0), np.where(valid, v.conj() + 1j * h.conj(), 0.0)


def rotating_components(vertical: np.ndarray, horizontal: np.ndarray, cycle_deg: float,
                        orders=ORDERS) -> tuple[np.ndarray, np.ndarray]:
    """``(W_+, W_-)``: complex coefficients of ``w = vertical + i horizontal`` turning with and
    against the crank at each order (per revolution), from samples uniform over one cycle."""
    both = np.array([vertical, horizontal], dtype=float)
    v, h = np.fft.rfft(both, axis=-1) / both.shape[-1]
    return rotating_from_spectra(v, h, cycle_deg, orders)


def _magnitudes(spectra: dict, vertical: str, horizontal: str, cycle_deg: float) -> np.ndarray:
    """Major semi-axis ``|W_+| + |W_-|`` of each order's ellipse, from :func:`engines.core.signals.totals_spectra`."""
    forward, backward = rotating_from_spectra(spectra[vertical], spectra[horizontal], cycle_deg)
    return np.abs(forward) + np.abs(backward)


def removed_share(before: np.ndarray, after: np.ndarray) -> np.ndarray:
    """``1 - after / before`` per order; 0 where ``before`` is negligible (nothing to remove)."""
    before, after = np.asarray(before, float), np.asarray(after, float)
    present = before > NEGLIGIBLE * max(float(before.max(initial=0.0)), 1e-300)
    return np.where(present, 1.0 - after / np.where(present, before, 1.0), 0.0)


def order_scalars(series: dict, unbalanced: dict | None, cycle_deg: float, spectra: dict | None = None) -> dict:
    """Per-order tables (orders 0.5 ... 12) of the free-force and free-moment amplitudes, before
    and after balancing, and the share of each order the balancing removes.

    ``series`` holds the engine totals; ``unbalanced`` the same totals without the balancing (None:
    the engine has none, so before = after); ``spectra`` those of ``series`` if already computed
    (:func:`engines.core.signals.totals_spectra`)."""
    forces, moments = ("free_force_vertical_n", "free_force_horizontal_n"), ("free_moment_transverse_nm",
                                                                             "free_moment_vertical_nm")
    after = totals_spectra(series) if spectra is None else spectra
    after_f, after_m = _magnitudes(after, *forces, cycle_deg), _magnitudes(after, *moments, cycle_deg)
    if unbalanced is None:
        before_f, before_m = after_f, after_m
    else:
        before = totals_spectra(unbalanced)
        before_f, before_m = _magnitudes(before, *forces, cycle_deg), _magnitudes(before, *moments, cycle_deg)
    return {
        "orders": list(ORDERS),
        "free_force_by_order_n": after_f.tolist(),
        "free_force_by_order_unbalanced_n": before_f.tolist(),
        "free_force_removed_share": removed_share(before_f, after_f).tolist(),
        "free_moment_by_order_nm": after_m.tolist(),
        "free_moment_by_order_unbalanced_nm": before_m.tolist(),
        "free_moment_removed_share": removed_share(before_m, after_m).tolist(),
    }
