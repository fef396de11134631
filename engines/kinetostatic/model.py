"""The kinetostatic model (thesis 2.2): constant crank speed, vectorised over the shaft angle.

Every cylinder's piston kinematics, gas and mass forces and crank moments on a uniform grid
over one working cycle (720 deg four-stroke, 360 deg two-stroke); the totals: free forces,
engine torque, free moments and the free forces per crankshaft order, with the counterweights and
balance shafts (:mod:`engines.kinetostatic.balancing`); big-end, small-end and main-bearing loads
(:mod:`engines.kinetostatic.bearings`); with ``mounts`` given, the block's reactions at them
(:mod:`engines.kinetostatic.mounts`).
"""

from dataclasses import dataclass

import numpy as np

from engines.core import options as opt
from engines.core.cost import FLOAT_BYTES, Cost
from engines.core.results import ModelResult
from engines.core.signals import free_force_scalars, torque_scalars, totals_spectra
from engines.core.units import rpm_to_rad_s
from engines.description import fields as fd
from engines.description.cranktrain import Cranktrain
from engines.description.errors import SpecError
from engines.gas.pressure import gas_force_n
from engines.kinetostatic.balancing import order_scalars, with_balancing
from engines.kinetostatic.bearings import bearing_loads, bearing_scalars, bearing_series
from engines.kinetostatic.forces import cylinder_forces, total_series
from engines.kinetostatic.mounts import mount_results


@dataclass(frozen=True)
class KinetostaticOptions:
    """Options of the kinetostatic model.

    step_deg : shaft-angle step of the grid; must divide the cycle (default 0.5 deg)
    """

    step_deg: float = opt.step_deg()

    def __post_init__(self):
        fd.validate(self)


def shaft_grid_deg(spec: Cranktrain, step_deg: float) -> np.ndarray:
    """Uniform shaft angles over one cycle, ``[0, cycle)``; SpecError if the step does not divide it."""
    count = spec.cycle_deg / step_deg
    if abs(count - round(count)) > 1e-9 * count:
        raise SpecError("options.step_deg", f"must divide the {spec.cycle_deg:g} deg cycle, got {step_deg:g}")
    return np.arange(int(round(count))) * step_deg


def run_kinetostatic(spec: Cranktrain, options: KinetostaticOptions | None = None, progress=None) -> ModelResult:
    """Run the kinetostatic model; returns a :class:`~engines.core.results.ModelResult`."""
    options = options or KinetostaticOptions()
    shaft_deg = shaft_grid_deg(spec, options.step_deg)
    omega = spec.omega_rad_s
    forces = cylinder_forces(spec, shaft_deg, omega, 0.0, gas_force_n(spec, shaft_deg))
    series = {"shaft_deg": shaft_deg, **total_series(spec, forces)}
    unbalanced = None
    if not spec.balancing.empty:
        unbalanced = dict(series)
        series.update(with_balancing(spec, series, shaft_deg, omega))
    loads = bearing_loads(spec, forces, shaft_deg, omega)
    load_series, load_cylinders = bearing_series(loads)
    series.update(load_series)
    mount_series, mount_scalars = mount_results(spec, forces, series)  # empty without mounts
    series.update(mount_series)
    spectra = totals_spectra(series)  # one transform for the order amplitudes and the per-order tables
    scalars = {
        "speed_rpm": spec.speed_rpm,
        "omega_rad_s": omega,
        "rod_ratio": spec.geometry.rod_ratio,
        "displacement_m3": spec.displacement_m3,
        **torque_scalars(series["torque_nm"]),
        "gas_torque_mean_nm": float(series["gas_torque_nm"].mean()),
        "mass_torque_mean_nm": float(forces.mass_moment_nm.sum(axis=0).mean()),
        **free_force_scalars(series, spec.cycle_deg, spectra),
        **order_scalars(series, unbalanced, spec.cycle_deg, spectra),
        **bearing_scalars(loads),
        **mount_scalars,
    }
    return ModelResult(
        model="kinetostatic",
        spec=spec,
        scalars=scalars,
        series=series,
        cylinders=[forces.per_cylinder(k) | load_cylinders[k] for k in range(spec.n_cylinders)],
    )


def crank_moments_nm(spec: Cranktrain, shaft_deg: np.ndarray, speed_rpm: float | None = None) -> np.ndarray:
    """Kinetostatic moment on every crank at constant speed, shape (n_cylinders, n): the excitation of
    the torsional model."""
    speed = spec.speed_rpm if speed_rpm is None else speed_rpm
    omega = rpm_to_rad_s(speed)
    forces = cylinder_forces(spec, shaft_deg, omega, 0.0, gas_force_n(spec, shaft_deg, speed))
    return forces.crank_moment_nm



KINETOSTATIC_SERIES = (9, 20)  # Reported curves: this many, plus this many per cylinder (measured on the presets).


def estimate_cost(spec: Cranktrain, options: KinetostaticOptions) -> Cost:
    """No time steps; the reported curves over the grid, and about twice their bytes while they are built."""
    points = round(spec.cycle_deg / options.step_deg)
    values = points * (KINETOSTATIC_SERIES[0] + KINETOSTATIC_SERIES[1] * spec.n_cylinders + 2 * len(spec.mounts) + 1)
    return Cost(bytes=2.0 * FLOAT_BYTES * values, values=values, note=f"{points} angles x {spec.n_cylinders} cylinders",
                bytes_options=("options.step_deg",))
