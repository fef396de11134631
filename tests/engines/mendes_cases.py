"""Variants of the Mendes six-cylinder preset that the frequency-model and MBS tests share."""

import dataclasses
import math

from engines.presets import preset
from engines.torsion.assembly import equivalent_model
from engines.torsion.chain import modes


def viscous_mendes(speed_rpm: float = 1800.0):
    """The Mendes engine with every loss factor replaced by the section damper eta k / w_1 (time-integrable, the
    same in every model); the flywheel shaft, which has no damper field, undamped."""
    spec = preset("mendes-2008-i6-diesel").with_changes(speed_rpm=speed_rpm)
    w1 = 2.0 * math.pi * modes(equivalent_model(spec)).natural_frequencies_hz[0]
    shaft = spec.crankshaft
    relative = tuple(eta * k / w1 for eta, k in zip(shaft.loss_factor, shaft.stiffness_nm_per_rad, strict=True))
    free_end = tuple(dataclasses.replace(d, relative_damping_nms_per_rad=d.loss_factor * d.stiffness_nm_per_rad / w1,
                                         loss_factor=0.0) for d in spec.free_end)
    shaft = dataclasses.replace(shaft, relative_damping_nms_per_rad=relative, loss_factor=(0.0,) * len(relative))
    return spec.with_changes(crankshaft=shaft, flywheel=dataclasses.replace(spec.flywheel, loss_factor=0.0),
                             free_end=free_end)


def light_scaled(spec, g: float):
    """``spec`` with 1 g pistons, no crankcase pressure and the gas pressure scaled by g."""
    gas = dataclasses.replace(spec.gas, crankcase_pressure_pa=0.0, peaks=tuple(
        dataclasses.replace(p, peak_pressure_pa=g * p.peak_pressure_pa) for p in spec.gas.peaks))
    return spec.with_changes(masses=dataclasses.replace(spec.masses, piston_kg=1e-3), gas=gas)
