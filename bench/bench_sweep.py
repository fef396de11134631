"""Sweep throughput: MBS steady-state points of thesis-2cyl-gas per minute. Run: ``python -m bench.bench_sweep``.

Each point is the default steady-state MBS run (400 steps/rev, 2 settling cycles + 1 reported cycle) of
thesis-2cyl-gas with its own flywheel inertia (0.5 .. 2 kg m^2). Baseline in the same run: the same points one
after another in this process; then the sweep on a local process pool of ``--workers`` processes (spawn; the
time includes starting the pool and importing the engines in every worker). ``--points`` defaults to 200; with
a smaller count the 200-point time is extrapolated from the measured rate (and the output says so).
"""

import argparse
import os
import time

import numpy as np

from engines.models import run_model
from engines.presets import preset
from engines.studies.executors import PoolExecutor
from engines.studies.sweep import SweepOptions, run_sweep

TARGET_POINTS = 200  # The sweep size.


def inertias(count: int) -> list[float]:
    return [float(f"{j:.6g}") for j in np.linspace(0.5, 2.0, count)]


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--points", type=int, default=int(os.environ.get("BENCH_SWEEP_POINTS", TARGET_POINTS)))
    parser.add_argument("--sequential-points", type=int, default=None,
                        help="points of the sequential baseline (default: the same as --points)")
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args(argv)
    spec = preset("thesis-2cyl-gas")
    run_model("mbs", spec, {"steps_per_rev": 100, "settle_cycles": 0})  # warm-up (compilation, gas cache)

    n_seq = args.sequential_points or args.points
    started = time.perf_counter()
    messages = set()
    for j in inertias(n_seq):
        result = run_model("mbs", spec.with_changes(flywheel=spec.flywheel.__class__(inertia_kgm2=j)))
        assert result.ok, result.message
        messages.add(result.message)
    sequential = time.perf_counter() - started
    seq_rate = 60.0 * n_seq / sequential

    options = SweepOptions(model="mbs", metrics=["cyclic_irregularity", "section_moment_amplitudes"],
                           parameters={"flywheel.inertia_kgm2": inertias(args.points)}, executor="process",
                           workers=args.workers)
    started = time.perf_counter()
    swept = run_sweep(spec, options)
    pooled = time.perf_counter() - started
    assert swept.scalars["succeeded"] == args.points, swept.scalars["rows"][0]["message"]
    pool_rate = 60.0 * args.points / pooled
    pool = PoolExecutor(args.workers)  # warm workers: the pool started and every worker past its first point
    try:
        run_sweep(spec, SweepOptions(**{**options.__dict__, "parameters": {"flywheel.inertia_kgm2": inertias(4)}}),
                  executor=pool)
        started = time.perf_counter()
        warm = run_sweep(spec, options, executor=pool)
        warm_s = time.perf_counter() - started
    finally:
        pool.close()
    assert warm.scalars["succeeded"] == args.points
    warm_rate = 60.0 * args.points / warm_s

    print(f"MBS path: {'; '.join(sorted(m for m in messages if m)) or 'default'}")
    print(f"sequential, 1 process : {n_seq:4d} points in {sequential:7.1f} s = {seq_rate:7.1f} points/min")
    print(f"sweep, {args.workers} processes  : {args.points:4d} points in {pooled:7.1f} s = {pool_rate:7.1f} points/min"
          f" (speed-up {pool_rate / seq_rate:.2f}; pool start and worker warm-up included)")
    print(f"sweep, {args.workers} warm workers: {args.points:4d} points in {warm_s:7.1f} s = {warm_rate:7.1f} pts/min"
          f" (speed-up {warm_rate / seq_rate:.2f})")
    if args.points != TARGET_POINTS:
        print(f"extrapolated to {TARGET_POINTS} points: sequential {TARGET_POINTS * 60.0 / seq_rate:.0f} s,"
              f" sweep {TARGET_POINTS * 60.0 / pool_rate:.0f} s (measured {args.points} points, not {TARGET_POINTS})")


if __name__ == "__main__":
    main()
