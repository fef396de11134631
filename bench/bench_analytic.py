"""Analytical dynamics and flywheel sizing speed on the thesis presets. Run: ``python -m bench.bench_analytic``.

Each run builds the fine grid (0.05 deg, 14400 angles), finds w0 by brentq on the spectral cycle time and
evaluates the dynamic forces on the 0.5 deg grid; the damping load (thesis-1cyl-gas) integrates RK4 in Python.
"""

import timeit

from engines.presets import preset
from engines.rigid_shaft.analytic import run_analytic
from engines.rigid_shaft.flywheel_sizing import run_flywheel_sizing


def main() -> None:
    for name in ("thesis-1cyl-nogas", "thesis-2cyl-gas", "thesis-4cyl-gas", "thesis-1cyl-gas"):
        spec = preset(name)
        runs = 5
        analytic = min(timeit.repeat(lambda s=spec: run_analytic(s), number=1, repeat=runs)) * 1e3
        sizing = min(timeit.repeat(lambda s=spec: run_flywheel_sizing(s), number=1, repeat=2)) * 1e3
        r = run_analytic(spec)
        print(f"{name:20s} analytic {analytic:8.1f} ms   sizing {sizing:8.1f} ms   "
              f"w0 = {r.scalars['initial_speed_rad_s']:.6f} rad/s  delta = {r.scalars['cyclic_irregularity']:.6g}")


if __name__ == "__main__":
    main()
