"""``simulate_batch``: many variants of one model advanced together on the compiled path.

Variants share the topology (bodies, element kinds and connections) and differ in numbers:
masses and inertias, element parameters (stiffness, damping, lengths, constant loads), initial
state. Build them with ``Assembly.with_parameters`` or by assembling several systems built by
the same code. All variants run the same fixed steps; each gets its own status, so one variant
that fails does not stop the others. The variants run in parallel threads (``numba.prange``).
"""

from __future__ import annotations

import math

import numpy as np

from .constants import NEWTON_RTOL
from .generalized_alpha import (
    SingularSystemError,
    chung_hulbert,
    consistent_initial_state,
    starting_acceleration,
)
from .integrator import TIME_EPS, _compiled_result, _failed_at_start, numba_available
from .results import SolverStatistics
from .system import Assembly, MultibodySystem

SHARED_TABLES = ("c_type", "c_idx", "c_row", "c_neq", "f_type", "f_law", "f_idx", "f_lidx")  # must agree


def simulate_batch(
    systems, t_end, step, *, rho_inf=0.9, t_start=0.0, newton_atol=1e-12, newton_rtol=NEWTON_RTOL, store_every=1
):
    """Integrate V variants of one model with fixed steps; return a list of V ``SimulationResult``.

    Parameters
    ----------
    systems : sequence of MultibodySystem or Assembly
        Same topology (``SHARED_TABLES`` equal), no user-function forces.
    t_end, step, rho_inf, t_start, newton_atol, newton_rtol, store_every
        As in ``simulate``.
    """
    if not numba_available():
        raise ValueError("simulate_batch needs numba; loop over simulate(..., path='numpy') instead")
    from .compiled import advance_batch, new_workspace

    assemblies = [s.assemble() if isinstance(s, MultibodySystem) else s for s in systems]
    if not assemblies or not all(isinstance(a, Assembly) for a in assemblies):
        raise ValueError("systems must be a non-empty sequence of MultibodySystem or Assembly")
    ref = assemblies[0]
    for k, asm in enumerate(assemblies):
        for name in SHARED_TABLES:
            if not np.array_equal(getattr(asm, name), getattr(ref, name)):
                raise ValueError(f"systems[{k}] differs in topology from systems[0] ({name})")
        if asm.has_user_functions:
            raise ValueError(f"systems[{k}] has user-function forces; the batch path cannot call Python")
    t_end, t_start, step = float(t_end), float(t_start), float(step)
    if not (math.isfinite(t_end) and t_end > t_start):
        raise ValueError(f"t_end must be finite and > t_start, got {t_end!r}")
    if not (math.isfinite(step) and step > 0):
        raise ValueError(f"step must be a positive finite number, got {step!r}")
    if not (isinstance(store_every, int) and store_every >= 1):
        raise ValueError(f"store_every must be an integer >= 1, got {store_every!r}")
    span = t_end - t_start
    nsteps = max(1, math.ceil(span / step * (1.0 - TIME_EPS)))
    h = span / nsteps
    am, af, beta, gamma = chung_hulbert(rho_inf)
    V, n, m = len(assemblies), ref.n, ref.m
    states, failed = [], {}
    for k, asm in enumerate(assemblies):
        try:
            st = consistent_initial_state(asm, t_start)
            a0 = starting_acceleration(asm, t_start, st[0], st[1], st[2], (am - af) * h)
        except (SingularSystemError, ValueError) as exc:
            failed[k] = str(exc) or "initial index-1 system is singular"
            st = (asm.q0, asm.v0, np.zeros(n), np.zeros(m))
            a0 = np.zeros(n)
        states.append((st, new_workspace(asm, st, a0)))
    stack = [np.stack([ws[i] for _, ws in states]) for i in range(10)]
    mass = np.stack([a.mass for a in assemblies])
    grav = np.stack([a.gravity_force for a in assemblies])
    c_par = np.stack([a.c_par for a in assemblies])
    f_par = np.stack([a.f_par for a in assemblies])
    f_ldata = np.stack([a.f_ldata for a in assemblies])
    rows_max = nsteps // store_every + 2
    out_q, out_v, out_a = (np.zeros((V, rows_max, n)) for _ in range(3))
    out_lam = np.zeros((V, rows_max, m))
    stats = np.zeros((V, 3), dtype=np.int64)
    codes = np.zeros(V, dtype=np.int64)
    done = np.zeros(V, dtype=np.int64)
    written = np.zeros(V, dtype=np.int64)
    coef = np.array([am, af, beta, gamma, h, newton_atol, newton_rtol])
    advance_batch(mass, grav, ref.c_type, ref.c_idx, ref.c_row, ref.c_neq, c_par, ref.f_type, ref.f_law,
                  ref.f_idx, f_par, ref.f_lidx, f_ldata, coef, t_start, nsteps, store_every, *stack, out_q,
                  out_v, out_a, out_lam, stats, codes, done, written)
    results = []
    for k, asm in enumerate(assemblies):
        if k in failed:
            results.append(_failed_at_start(asm, t_start, failed[k], "compiled", "batch"))
            continue
        st = states[k][0]
        d, w = int(done[k]), int(written[k])
        steps = np.arange(store_every - 1, nsteps, store_every)
        if steps.size == 0 or steps[-1] != nsteps - 1:
            steps = np.append(steps, nsteps - 1)
        arrays = (
            np.concatenate([[t_start], t_start + (steps[:w] + 1) * h]),
            np.vstack([st[0], out_q[k, :w]]),
            np.vstack([st[1], out_v[k, :w]]),
            np.vstack([st[2], out_a[k, :w]]),
            np.vstack([np.reshape(st[3], (1, m)), out_lam[k, :w]]),
        )
        s = SolverStatistics(int(stats[k, 2]), int(stats[k, 0]), int(stats[k, 1]), 0)
        code = int(codes[k])
        results.append(_compiled_result(asm, arrays, code, d, t_start + (d + 1) * h, s, "batch"))
    return results
