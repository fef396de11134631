"""Kinetostatic model speed: 4 cylinders over 1440 shaft angles (target below 1 ms per run).

Baseline in the same run: the same formulas evaluated angle by angle in plain Python (what a
spreadsheet-style implementation does). Run: ``python -m bench.bench_kinetostatic``.
"""

import math
import timeit

from engines.gas.pressure import gas_force_n
from engines.kinetostatic.model import KinetostaticOptions, run_kinetostatic, shaft_grid_deg
from engines.presets import preset

TARGET_MS = 1.0  # Issue 2: kinetostatic model for 4 cylinders over 1440 angles.


def per_angle_baseline(spec, shaft_deg, gas):
    r, l = spec.geometry.crank_radius_m, spec.geometry.rod_length_m
    lam, w, m = r / l, spec.omega_rad_s, spec.oscillating_mass_kg
    torque = []
    for j, phi in enumerate(shaft_deg):
        total = 0.0
        for k, cyl in enumerate(spec.cylinders):
            t = math.radians(phi - cyl.tdc_deg)
            s, c = math.sin(t), math.cos(t)
            root = math.sqrt(1 - lam * lam * s * s)
            du = r * (s + lam * s * c / root)
            ddu = r * (c + lam * (1 - 2 * s * s + lam**2 * s**4) / root**3)
            total += (gas[k, j] - m * ddu * w * w) * du
        torque.append(total)
    return torque


def best_ms(fn, number):
    return min(timeit.repeat(fn, number=number, repeat=7)) / number * 1e3


def main():
    spec = preset("thesis-4cyl-gas")
    options = KinetostaticOptions(step_deg=0.5)
    grid = shaft_grid_deg(spec, 0.5)
    gas = gas_force_n(spec, grid)
    run_kinetostatic(spec, options)  # warm the gas-curve cache
    model_ms = best_ms(lambda: run_kinetostatic(spec, options), 200)
    baseline_ms = best_ms(lambda: per_angle_baseline(spec, grid, gas), 5)
    print(f"kinetostatic, 4 cylinders x {grid.size} angles: {model_ms:.3f} ms per run "
          f"(target < {TARGET_MS} ms: {'met' if model_ms < TARGET_MS else 'MISSED'})")
    print(f"baseline, per-angle Python loop (torque only): {baseline_ms:.3f} ms;"
          f" speed-up {baseline_ms / model_ms:.0f}x")


if __name__ == "__main__":
    main()
