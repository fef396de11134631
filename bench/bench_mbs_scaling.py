"""Cost per step of the cranktrain MBS over the engine size (issue 19): today's evaluation against the lean one.

Run: ``.venv/bin/python -m bench.bench_mbs_scaling``. Inline engines of 1, 2, 4, 6, 8, 12 and 16
cylinders with the thesis geometry and masses of thesis-4cyl-gas (one throw per cylinder, even firing
intervals, 400 kNm/rad sections, gas force, mean-gas load), 400 steps/rev, 2 revolutions from the
rigid-shaft start, compiled path, default Newton tolerance. Configurations, all in the same process,
interleaved, best of REPEATS:

- ``full dense``: today's algorithm, every Newton iteration evaluating the elements' derivative blocks
  (``simulate(lean_residual=False)``), dense LU;
- ``dense``, ``banded``: residual-only iterations without the derivative blocks (the default), each layout;
- ``auto``: the layout ``structure.choose_layout`` picks (one of the two columns before it).

Every configuration takes the same Newton iterations and factorizations (asserted). The growth exponent is
the least-squares slope of log(cost) over log(cylinders) from 4 to 16.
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
CONFIGS = {"full dense": ("dense", False), "dense": ("dense", True), "banded": ("banded", True)}


def inline_engine(n):
    """thesis-4cyl-gas with n cylinders in line, firing evenly over the 720-degree cycle."""
    base = preset("thesis-4cyl-gas")
    cylinders = []
    for k in range(n):
        firing = (360.0 + 720.0 * k / n) % 720.0
        cylinders.append(Cylinder(tdc_deg=firing % 360.0, firing_deg=firing, bank_deg=0.0, axial_position_m=0.09 * k))
    return base.with_changes(name=f"inline {n}", cylinders=tuple(cylinders), crankshaft=Crankshaft())


def timed(assembly, t_end, step, lean):
    t0 = time.perf_counter()
    res = simulate(assembly, t_end, step, path="compiled", lean_residual=lean)
    elapsed = time.perf_counter() - t0
    assert res.status == "success", res.message
    return elapsed, res


def exponent(counts, costs):
    return float(np.polyfit(np.log(counts), np.log(costs), 1)[0])


def main():
    if not numba_available():
        print("numba not available (or CRANKSIM_NUMBA=0): the compiled path is what this bench measures; skipped")
        return
    us = {name: {} for name in (*CONFIGS, "auto")}
    print(f"{'cyl':>4} {'N':>4} {'full dense':>11} {'dense':>7} {'banded':>7} {'auto':>7}  us/step;"
          f" full dense / auto, auto layout")
    for n in CYLINDERS:
        spec = inline_engine(n)
        system = build_model(spec, spec.omega_rad_s, MbsOptions()).system
        step = 60.0 / spec.speed_rpm / STEPS_PER_REV
        steps = REVOLUTIONS * STEPS_PER_REV
        assemblies = {name: system.assemble(structure=layout) for name, (layout, _) in CONFIGS.items()}
        for name, asm in assemblies.items():
            simulate(asm, 5 * step, step, path="compiled", lean_residual=CONFIGS[name][1])  # compile / load
        best = {name: math.inf for name in CONFIGS}
        runs = {}
        for _ in range(REPEATS):
            for name, asm in assemblies.items():
                elapsed, runs[name] = timed(asm, steps * step, step, CONFIGS[name][1])
                best[name] = min(best[name], elapsed)
        assert runs["full dense"].stats == runs["dense"].stats == runs["banded"].stats
        for name in CONFIGS:
            us[name][n] = best[name] / steps * 1e6
        auto = system.assemble().layout.kind
        us["auto"][n] = us[auto][n]
        band = assemblies["banded"].layout
        print(f"{n:4d} {band.size:4d} {us['full dense'][n]:11.1f} {us['dense'][n]:7.1f} {us['banded'][n]:7.1f}"
              f" {us['auto'][n]:7.1f}  {us['full dense'][n] / us['auto'][n]:5.2f}x {auto:6s}"
              f" band {band.nb} (kl {band.kl}, ku {band.ku}) + border {band.k},"
              f" {runs['banded'].stats.newton_iterations / steps:.2f} Newton it/step")
    large = [n for n in CYLINDERS if n >= 4]
    for name in us:
        cost = us[name]
        print(f"{name:10s}: growth exponent 4-16 cylinders {exponent(large, [cost[n] for n in large]):.2f}"
              f" (target <= 1.1), 12 / 4 cylinders {cost[12] / cost[4]:.2f}x (target <= 3.5),"
              f" 16 / 4 {cost[16] / cost[4]:.2f}x")
    print(f"4 cylinders: auto {us['full dense'][4] / us['auto'][4]:.2f}x faster than today's full dense"
          f" evaluation (target >= 1.3)")


if __name__ == "__main__":
    main()
