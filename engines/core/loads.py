"""The load moment on crank 1, against the direction of rotation: the one definition every model uses.

Load kinds (``Load.kind``):

==============  ============================================================================
``mean_gas``    the constant moment that holds the nominal mean speed (steady state): the mean gas moment
                of all cylinders less the mean moment the shaft's dampers dissipate
                (:func:`holding_moment_nm`; the rigid models have no dampers, the MBS measures it)
``constant``    the constant ``moment_nm``
``damping``     ``coefficient_nms_per_rad * omega``: a speed-proportional load (e.g. a propeller
                linearised, a dynamometer); its mean at a speed is ``b w``, its fluctuating part a
                damper to ground on crank 1
``none``        no load
==============  ============================================================================

The models treat the speed-proportional part alike: the rigid shaft integrates it exactly, the
MBS applies it as a rotational damper to ground, the frequency model linearises it about the
speed (mean ``b w``, fluctuation an absolute damper on crank 1).
"""

import numpy as np

from engines.core.units import rpm_to_rad_s
from engines.description.cranktrain import Load


def constant_moment_nm(load: Load, mean_gas_total_nm):
    """The speed-independent part of the load moment [Nm]: mean gas, the constant moment, or 0."""
    if load.kind == "mean_gas":
        return mean_gas_total_nm
    if load.kind == "constant":
        return np.zeros_like(mean_gas_total_nm) + load.moment_nm if np.ndim(mean_gas_total_nm) else load.moment_nm
    return np.zeros_like(mean_gas_total_nm) if np.ndim(mean_gas_total_nm) else 0.0


def damping_nms_per_rad(load: Load) -> float:
    """The speed-proportional coefficient of the load [Nm s/rad] (0 unless kind ``damping``)."""
    return float(load.coefficient_nms_per_rad) if load.kind == "damping" else 0.0


def mean_moment_nm(load: Load, mean_gas_total_nm, speed_rpm):
    """The mean load moment [Nm] at a (mean) speed: constant part plus ``b w``; arrays broadcast."""
    return constant_moment_nm(load, mean_gas_total_nm) + damping_nms_per_rad(load) * rpm_to_rad_s(
        np.asarray(speed_rpm, dtype=float) if np.ndim(speed_rpm) else float(speed_rpm))


def holding_moment_nm(load: Load, mean_gas_total_nm, dissipated_nm=0.0):
    """The constant load moment [Nm] of a steady state at the nominal mean speed.

    Over one working cycle the gas does ``cycle * M_gas`` of work, the load takes ``cycle * M_L`` and the
    dampers the energy ``E``: ``M_L = M_gas - E / cycle`` for kind ``mean_gas`` (``dissipated_nm = E / cycle``,
    the mean moment of the dampers); other kinds: :func:`constant_moment_nm` (their own physics)."""
    if load.kind == "mean_gas":
        return mean_gas_total_nm - dissipated_nm
    return constant_moment_nm(load, mean_gas_total_nm)
