"""Cost per step of the cranktrain MBS over the engine size: dense against bordered band LU (issue 19).

Run: ``.venv/bin/python -m bench.bench_mbs_scaling``. Inline engines of 1, 2, 4, 6, 8, 12 and 16
cylinders with the thesis geometry and masses of thesis-4cyl-gas (one throw per cylinder, even firing
intervals, 400 kNm/rad sections, gas force, mean-gas load), 400 steps/rev, 2 revolutions from the
rigid-shaft start, compiled path, default Newton tolerance. Both layouts of the same model run in the
same process, interleaved, best of REPEATS; ``auto`` is the layout ``structure.choose_layout`` picks.
The growth exponent is the least-squares slope of log(cost) over log(cylinders) from 4 to 16.
"""

from __future__ import annotations

import math
import time

import numpy as np

from engines.description.cranktrain import Crankshaft, Cylinder
from engines.mbs import simulate
from engines.mbs.integrator import numba_available
from engines.presets import preset

try:  # the cranktrain package is being restructured; either layout of it will do
    from engines.cranktrain_mbs import MbsOptions, build_model
except ImportError:
    from engines.cranktrain_mbs.assembly import build_model
    from engines.cranktrain_mbs.options import MbsOptions

CYLINDERS = (1, 2, 4, 6, 8, 12, 16)
STEPS_PER_REV = 400
REVOLUTIONS = 2
REPEATS = 3  # best of
LAYOUTS = ("dense", "banded")


def inline_engine(n):
    """thesis-4cyl-gas with n cylinders in line, firing evenly over the 720-degree cycle."""
    base = preset("thesis-4cyl-gas")
    cylinders = []
    for k in range(n):
        firing = (360.0 + 720.0 * k / n) % 720.0
        cylinders.append(Cylinder(tdc_deg=firing % 360.0, firing_deg=firing, bank_deg=0.0, axial_position_m=0.09 * k))
    return base.with_changes(name=f"inline {n}", cylinders=tuple(cylinders), crankshaft=Crankshaft())


def timed(assembly, t_end, step):
    t0 = time.perf_counter()
    res = simulate(assembly, t_end, step, path="compiled")
    elapsed = time.perf_counter() - t0
    assert res.status == "success", res.message
    return elapsed, res


def exponent(counts, costs):
    return float(np.polyfit(np.log(counts), np.log(costs), 1)[0])


def main():
    if not numba_available():
        print("numba not available (or CRANKSIM_NUMBA=0): the compiled path is what this bench measures; skipped")
        return
    us = {layout: {} for layout in LAYOUTS}
    print(f"{'cyl':>4} {'N':>4} {'dense us/step':>14} {'banded us/step':>15} {'speed-up':>9}  auto  layout")
    for n in CYLINDERS:
        spec = inline_engine(n)
        system = build_model(spec, spec.omega_rad_s, MbsOptions()).system
        step = 60.0 / spec.speed_rpm / STEPS_PER_REV
        steps = REVOLUTIONS * STEPS_PER_REV
        assemblies = {layout: system.assemble(structure=layout) for layout in LAYOUTS}
        for asm in assemblies.values():
            simulate(asm, 5 * step, step, path="compiled")  # compile / load the numba cache
        best = {layout: math.inf for layout in LAYOUTS}
        runs = {}
        for _ in range(REPEATS):
            for layout, asm in assemblies.items():
                elapsed, runs[layout] = timed(asm, steps * step, step)
                best[layout] = min(best[layout], elapsed)
        assert runs["dense"].stats == runs["banded"].stats
        for layout in LAYOUTS:
            us[layout][n] = best[layout] / steps * 1e6
        auto = system.assemble().layout.kind
        band = assemblies["banded"].layout
        print(f"{n:4d} {band.size:4d} {us['dense'][n]:14.1f} {us['banded'][n]:15.1f}"
              f" {us['dense'][n] / us['banded'][n]:8.2f}x  {auto:6s} band {band.nb} (kl {band.kl}, ku {band.ku})"
              f" + border {band.k}, {runs['banded'].stats.newton_iterations / steps:.2f} Newton it/step")
    large = [n for n in CYLINDERS if n >= 4]
    for layout in LAYOUTS:
        cost = us[layout]
        print(f"{layout:6s}: growth exponent 4-16 cylinders {exponent(large, [cost[n] for n in large]):.2f}"
              f" (target <= 1.1), 12 / 4 cylinders {cost[12] / cost[4]:.2f}x (target <= 3.5),"
              f" 16 / 4 {cost[16] / cost[4]:.2f}x")
    print(f"4 cylinders: banded {us['dense'][4] / us['banded'][4]:.2f}x faster than dense (target >= 1.3)")


if __name__ == "__main__":
    main()
