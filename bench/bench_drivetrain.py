"""Torsional response over speed of the Mendes et al. (2008) six-cylinder diesel: 1000 speeds x 24 orders
(half-orders 0.5-12), against openTorsion's ICE example for the same sweep in the same run.

Ours: the whole ``run_frequency_sweep`` of ``mendes-2008-i6-diesel`` (excitation over speed, one batched
solve of the 9-inertia chain with loss factors, synthesis, modes), warm. openTorsion (optional, the ``test``
extra): its example's workflow per speed, the excitation's DFT then ``Assembly.vibratory_torque`` with the
loss-factor damping matrix of every harmonic (the peer test's restatement of the example,
tests/engines/torsion/test_opentorsion_peer.py). Both give the same per-order section moments (that test).

Also the single-speed frequency model of the same engine at 1800 rpm, classic and ``parametric`` (the harmonic
balance of :mod:`engines.torsion.periodic`, 50 harmonics: 910 complex unknowns), in the same run.

Run: ``python -m bench.bench_drivetrain``.
"""

import time

import numpy as np

from engines.presets import preset
from engines.torsion.response import FrequencyOptions, run_frequency
from engines.torsion.sweep import FrequencySweepOptions, run_frequency_sweep

OPTIONS = FrequencySweepOptions(speed_from_rpm=1000.0, speed_to_rpm=2498.5, speed_step_rpm=1.5, harmonics=24)


def best_s(function, repeat: int) -> float:
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    return min(times)


def main():
    spec = preset("mendes-2008-i6-diesel")
    speeds = OPTIONS.speeds_rpm()
    run_frequency_sweep(spec, OPTIONS)  # warm: the gas curve fitted once, as in any session
    ours = best_s(lambda: run_frequency_sweep(spec, OPTIONS), repeat=20)
    print(f"frequency sweep, mendes-2008-i6-diesel, {speeds.size} speeds x {OPTIONS.harmonics} orders:"
          f" {ours * 1e3:.1f} ms warm")
    run_frequency(spec, FrequencyOptions(parametric=True))
    classic = best_s(lambda: run_frequency(spec, FrequencyOptions(inertia_model="exact_mean")), repeat=10)
    parametric = best_s(lambda: run_frequency(spec, FrequencyOptions(parametric=True)), repeat=5)
    print(f"frequency model at 1800 rpm, mendes-2008-i6-diesel, 50 harmonics: classic {classic * 1e3:.1f} ms,"
          f" parametric {parametric * 1e3:.0f} ms ({parametric / classic:.1f}x)")
    try:
        from tests.engines.torsion.test_opentorsion_peer import peer_assembly, peer_response
    except Exception as err:  # opentorsion is optional (the test extra)
        print(f"openTorsion comparison skipped: {err}")
        return
    assembly, _ = peer_assembly(spec)
    peer = best_s(lambda: [peer_response(assembly, rpm, reconciled=False) for rpm in speeds], repeat=1)
    print(f"openTorsion 0.3.2, the same sweep (its ICE example's per-speed workflow): {peer * 1e3:.0f} ms;"
          f" ratio {ours / peer:.4f} ({peer / ours:.0f}x)")
    assert np.isfinite(peer)


if __name__ == "__main__":
    main()
