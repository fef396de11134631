"""Summary numbers of periodic signals shared by the models' results."""

import numpy as np

FREE_FORCE_ORDERS = tuple(range(1, 13))  # Crankshaft orders reported for the free forces and moments: 1 ... 12.
TOTALS = (("free_force_vertical", "n"), ("free_force_horizontal", "n"), ("free_moment_transverse", "nm"),
          ("free_moment_vertical", "nm"))  # The engine totals with extremes and order amplitudes (name, unit).


def extreme_scalars(name: str, unit: str, signal: np.ndarray) -> dict[str, float]:
    """``{name}_max_{unit}``, ``{name}_min_{unit}`` and the half peak-to-peak ``{name}_amplitude_{unit}``."""
    top, bottom = float(np.max(signal)), float(np.min(signal))
    return {f"{name}_max_{unit}": top, f"{name}_min_{unit}": bottom, f"{name}_amplitude_{unit}": 0.5 * (top - bottom)}


def totals_spectra(series: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """``{key: X}``: one-sided DFT ``rfft(x) / n`` of every engine total of :data:`TOTALS` present in ``series``
    (uniform samples over one cycle), all in one transform."""
    keys = [f"{name}_{unit}" for name, unit in TOTALS if series.get(f"{name}_{unit}") is not None]
    if not keys:
        return {}
    stack = np.array([series[k] for k in keys], dtype=float)
    spectra = np.fft.rfft(stack, axis=-1) / stack.shape[-1]
    return dict(zip(keys, spectra, strict=True))


def free_force_scalars(series: dict[str, np.ndarray], cycle_deg: float,
                       spectra: dict[str, np.ndarray] | None = None) -> dict[str, float]:
    """Extremes and order amplitudes (``2 |X_order|``) of the free forces and moments present in ``series``
    (uniform grid over one cycle); ``spectra`` from :func:`totals_spectra`, computed when not given."""
    spectra = totals_spectra(series) if spectra is None else spectra
    revolutions = int(round(cycle_deg / 360.0))
    index = np.array(FREE_FORCE_ORDERS) * revolutions
    out = {}
    for name, unit in TOTALS:
        key = f"{name}_{unit}"
        if key not in spectra:
            continue
        out.update(extreme_scalars(name, unit, series[key]))
        x = spectra[key]
        amplitudes = np.where(index < x.size, 2.0 * np.abs(x[np.minimum(index, x.size - 1)]), 0.0).tolist()
        out.update(zip([f"{name}_order{order}_{unit}" for order in FREE_FORCE_ORDERS], amplitudes, strict=True))
    return out


def torque_scalars(torque: np.ndarray) -> dict[str, float]:
    return {"torque_mean_nm": float(np.mean(torque)), "torque_max_nm": float(np.max(torque)),
            "torque_min_nm": float(np.min(torque))}
