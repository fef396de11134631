"""Summary numbers of periodic signals shared by the models' results."""

import numpy as np

from engines.kinetostatic.forces import order_amplitudes

FREE_FORCE_ORDERS = tuple(range(1, 13))  # Crankshaft orders reported for the free forces and moments: 1 ... 12.


def extreme_scalars(name: str, unit: str, signal: np.ndarray) -> dict[str, float]:
    """``{name}_max_{unit}``, ``{name}_min_{unit}`` and the half peak-to-peak ``{name}_amplitude_{unit}``."""
    top, bottom = float(np.max(signal)), float(np.min(signal))
    return {f"{name}_max_{unit}": top, f"{name}_min_{unit}": bottom, f"{name}_amplitude_{unit}": 0.5 * (top - bottom)}


def free_force_scalars(series: dict[str, np.ndarray], cycle_deg: float) -> dict[str, float]:
    """Extremes and order amplitudes of the free forces and moments present in ``series`` (uniform
    grid over one cycle)."""
    out = {}
    for name in ("free_force_vertical", "free_force_horizontal", "free_moment_transverse", "free_moment_vertical"):
        unit = "n" if name.startswith("free_force") else "nm"
        signal = series.get(f"{name}_{unit}")
        if signal is None:
            continue
        out.update(extreme_scalars(name, unit, signal))
        for order, amplitude in order_amplitudes(np.asarray(signal), cycle_deg, FREE_FORCE_ORDERS).items():
            out[f"{name}_order{order}_{unit}"] = amplitude
    return out


def torque_scalars(torque: np.ndarray) -> dict[str, float]:
    return {"torque_mean_nm": float(np.mean(torque)), "torque_max_nm": float(np.max(torque)),
            "torque_min_nm": float(np.min(torque))}
