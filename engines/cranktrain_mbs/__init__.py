"""Model 4 for the cranktrain: the description assembled from :mod:`engines.mbs` elements.

==============  ================================================================================
module          job
==============  ================================================================================
``options``     ``MbsOptions`` (model ``mbs``) and ``RunupOptions`` (model ``mbs-runup``)
``assembly``    the multibody system of a description; time histories read off a simulation
``steady``      ``run_mbs``: started in steady state, the reported cycles resampled on the angle grid
``runup``       ``run_mbs_runup``: transient response over a speed ramp
``warmup``      the numba kernels compiled or loaded ahead of a first run (``cranksim warm``, the forkserver)
==============  ================================================================================
"""

from engines.cranktrain_mbs.assembly import CranktrainModel, build_model
from engines.cranktrain_mbs.options import MbsOptions, RunupOptions

__all__ = ["CranktrainModel", "MbsOptions", "RunupOptions", "build_model"]
