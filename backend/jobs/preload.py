"""Imported first by the forkserver, and only there (``runner.PRELOAD``): the forkserver dies with the server,
then holds everything a job needs before it forks the first worker.

1. Its guard, before any heavy import, so that a server killed during them leaves nothing.
2. The engines and every model (:mod:`backend.jobs.worker`), and a first run of the cheap models, so a worker
   forked from here starts a job without importing or loading anything.
3. The numba kernels of the MBS when numba's cache holds them (about 0.3 s, once per server): every worker
   then runs the compiled path at once. When the cache is cold they compile in the background instead of
   here, where they would hold up every job for 20-30 s (:mod:`backend.jobs.kernels`).
4. With ``CRANKSIM_DASK_SCHEDULER`` set, ``dask.distributed`` (0.4-0.6 s to import, more than a sweep's
   connection to the scheduler, which takes ~15 ms): a sweep's job would otherwise import it every time.

Nothing here may raise: the forkserver survives only an ImportError of its preload modules.
"""

import sys
import traceback

from backend.jobs.lifeline import guard_forkserver

guard_forkserver()


def _warm() -> None:
    import os

    from backend.jobs.kernels import start_compiling
    from backend.jobs.worker import warm_models
    from engines.cranktrain_mbs.warmup import kernels_cached, warm
    from engines.mbs.integrator import numba_available

    warm_models()
    from engines.studies.executors import DASK_ENV

    if os.environ.get(DASK_ENV, "").strip():
        try:
            import dask.distributed  # noqa: F401 - imported for the workers forked from here
        except ImportError:
            pass  # the sweep refuses with its own message
    if kernels_cached():
        warm()
    elif numba_available():
        start_compiling()


try:
    _warm()
except Exception:  # noqa: BLE001 - a failed warm-up costs speed, never the forkserver
    print("cranksim forkserver: warm-up failed (jobs load what they need):", file=sys.stderr)
    traceback.print_exc(file=sys.stderr)
