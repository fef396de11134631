"""``simulate_batch``: many variants of one model advanced together on the compiled path.

Variants share the topology (bodies, element kinds and connections) and differ in numbers:
masses and inertias, element parameters (stiffness, damping, lengths, constant loads), initial
state. Build them with ``Assembly.with_parameters`` or by assembling several systems built by
the same code. All variants run the same fixed steps; each gets its own status, so one variant
that fails does not stop the others. The variants run in parallel threads (``numba.prange``,
``compiled.run_batch``); without numba (or with ``CRANKSIM_NUMBA=0``) they run one after the other
through ``simulate(..., path="numpy")``: same arguments, same results to the Newton tolerance.
"""

from __future__ import annotations

import math

import numpy as np

from .constants import NEWTON_RTOL
from .generalized_alpha import SingularSystemError, consistent_initial_state
from .integrator import compiled_module, numba_available, simulate
from .system import TOPOLOGY_TABLES, Assembly, MultibodySystem

SHARED_TABLES = TOPOLOGY_TABLES  # must agree between the variants


def simulate_batch(
    systems, t_end, step, *, rho_inf=0.9, t_start=0.0, newton_atol=1e-12, newton_rtol=NEWTON_RTOL, store_every=1,
    store_from=None,
):
    """Integrate V variants of one model with fixed steps; return a list of V ``SimulationResult``.

    Parameters
    ----------
    systems : sequence of MultibodySystem or Assembly
        Same topology (``SHARED_TABLES`` equal), no user-function forces.
    t_end, step, rho_inf, t_start, newton_atol, newton_rtol, store_every, store_from
        As in ``simulate``.
    """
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
    if not numba_available():
        return [simulate(asm, t_end, step, rho_inf=rho_inf, t_start=t_start, newton_atol=newton_atol,
                         newton_rtol=newton_rtol, store_every=store_every, path="numpy", store_from=store_from)
                for asm in assemblies]
    states, failed = [], {}
    for k, asm in enumerate(assemblies):
        try:
            states.append(consistent_initial_state(asm, t_start))
        except (SingularSystemError, ValueError) as exc:
            failed[k] = str(exc) or "initial index-1 system is singular"
            states.append((asm.q0, asm.v0, np.zeros(asm.n), np.zeros(asm.m)))
    return compiled_module().run_batch(assemblies, states, failed, t_start, t_end, step, rho_inf, newton_atol,
                                       newton_rtol, store_every, store_from=store_from)
