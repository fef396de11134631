"""Torsional response over speed: thesis-4cyl-gas, 1000 speeds, 50 harmonics (issue 6 target: below 50 ms).

Measured: the whole ``run_frequency_sweep`` (excitation, solve, synthesis, modes, critical speeds), warm
(the gas tables fitted once, as in any session) and cold (first call, the fits included). Baselines in the
same run, with the same results:

- per speed: a direct kinetostatic call and DFT, then the harmonics solved together by a dense batched LU;
- per speed and harmonic: a dense ``np.linalg.solve`` for every (speed, harmonic), the textbook loop.

Run: ``python -m bench.bench_torsion``.
"""

import timeit

import numpy as np

from engines.gas import pressure as gas
from engines.kinetostatic.model import crank_moments_nm, shaft_grid_deg
from engines.presets import preset
from engines.torsion.chain import cycle_spectrum, equivalent_model, synthesise
from engines.torsion.sweep import FrequencySweepOptions, half_peak_to_peak, run_frequency_sweep, synthesis_samples

TARGET_MS = 50.0  # Issue 6: 1000 speeds of thesis-4cyl-gas with 50 harmonics.
OPTIONS = FrequencySweepOptions(speed_from_rpm=1000.0, speed_to_rpm=6994.0, speed_step_rpm=6.0, harmonics=50)


def per_speed_baseline(spec, speeds, harmonics, per_harmonic: bool):
    """Section-moment half peak-to-peak per speed, one speed at a time (no static moments: they do not change it)."""
    model = equivalent_model(spec, "frahme")
    k, c, m = model.K(), model.C(), model.M()
    grid = shaft_grid_deg(spec, 0.5)
    samples = synthesis_samples(harmonics)
    n_h = np.arange(1, harmonics + 1)
    out = np.empty((len(speeds), model.n_sections))
    for i, speed in enumerate(speeds):
        eps = cycle_spectrum(crank_moments_nm(spec, grid, speed), harmonics)
        w = speed * np.pi / 30.0 * 0.5 * n_h
        if per_harmonic:
            x = np.array([np.linalg.solve(k + 1j * wn * c - wn**2 * m, eps[:, h + 1]) for h, wn in enumerate(w)])
        else:
            a = k + 1j * w[:, None, None] * c - w[:, None, None] ** 2 * m
            x = np.linalg.solve(a, eps[:, 1:].T[..., None])[..., 0]
        t = np.zeros((model.n_sections, harmonics + 1), dtype=complex)
        t[:, 1:] = ((model.stiffness_nm_per_rad[:, None] + 1j * model.relative_damping_nms_per_rad[:, None] * w)
                    * np.diff(x.T, axis=0))
        out[i] = half_peak_to_peak(synthesise(t, samples))
    return out


def best_ms(fn, number, repeat=7):
    return min(timeit.repeat(fn, number=number, repeat=repeat)) / number * 1e3


def main():
    spec = preset("thesis-4cyl-gas")
    speeds = OPTIONS.speeds_rpm()
    gas.gas_curve.cache_clear()
    gas._fitted.cache_clear()
    gas.default_tables.cache_clear()
    cold_ms = best_ms(lambda: run_frequency_sweep(spec, OPTIONS), 1, repeat=1)
    result = run_frequency_sweep(spec, OPTIONS)
    warm_ms = best_ms(lambda: run_frequency_sweep(spec, OPTIONS), 1, repeat=50)  # best single run: robust to load
    reference = np.array(result.series["section_moment_amplitude_nm"]).T
    batched = per_speed_baseline(spec, speeds, OPTIONS.harmonics, per_harmonic=False)
    assert np.allclose(batched, reference, rtol=1e-9), "baseline disagrees with the sweep"
    per_speed_ms = best_ms(lambda: per_speed_baseline(spec, speeds, OPTIONS.harmonics, False), 1, repeat=3)
    loop_ms = best_ms(lambda: per_speed_baseline(spec, speeds, OPTIONS.harmonics, True), 1, repeat=1)
    print(f"frequency sweep, thesis-4cyl-gas, {speeds.size} speeds x {OPTIONS.harmonics} harmonics:"
          f" {warm_ms:.1f} ms warm, {cold_ms:.1f} ms cold (gas fits included)"
          f" (target < {TARGET_MS:.0f} ms: {'met' if warm_ms < TARGET_MS else 'MISSED'})")
    print(f"baseline, per speed (kinetostatic call + batched dense solve): {per_speed_ms:.1f} ms;"
          f" speed-up {per_speed_ms / warm_ms:.0f}x")
    print(f"baseline, per speed and harmonic (np.linalg.solve loop): {loop_ms:.1f} ms;"
          f" speed-up {loop_ms / warm_ms:.0f}x")


if __name__ == "__main__":
    main()
