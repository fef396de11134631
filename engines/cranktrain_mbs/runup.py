"""The multibody run-up over speed (model ``mbs-runup``, thesis 5.4, 5.5): transient torsional response."""

import math
import time

import numpy as np

from engines.core.results import ModelResult, failed
from engines.core.units import rad_s_to_rpm, revolution_s, rpm_to_rad_s
from engines.cranktrain_mbs.assembly import (
    Histories,
    build_model,
    shaft_histories,
)
from engines.cranktrain_mbs.options import MbsOptions, RunupOptions
from engines.cranktrain_mbs.steady import initial_speed_rad_s, progress_adapter
from engines.description.cranktrain import Cranktrain
from engines.gas.pressure import mean_gas_moment_nm
from engines.mbs import (
    Moment,
    Ramp,
    simulate,
)


def _runup_load(spec: Cranktrain, options: RunupOptions, duration_s: float) -> Moment:
    """The load on crank 1 during the run-up: a constant reduced load, or the drive
    ``M = -mean + J slope + D (w_from + slope min(t, T) - omega)`` as the built-in ramp law."""
    mean = float(mean_gas_moment_nm(spec).sum())
    if options.mode == "reduced_load":
        return Moment("load", body="crank1", value=-options.load_fraction * mean)
    from engines.rigid_shaft.energy import shaft_inertia_kgm2

    inertia = shaft_inertia_kgm2(spec)
    damping = options.drive_damping_nms_per_rad or 20.0 * inertia
    w_from, w_to = rpm_to_rad_s(options.speed_from_rpm), rpm_to_rad_s(options.speed_to_rpm)
    slope = (w_to - w_from) / duration_s
    feed_forward = inertia * slope  # moment that accelerates the rigid shaft along the ramp
    return Moment("load", body="crank1", value=-mean + feed_forward + damping * w_from, damping=damping,
                  law=Ramp(slope=damping * slope, until=duration_s))


def _window_amplitudes(h: Histories, cycle: float, sections: int) -> dict[str, np.ndarray]:
    """Per working cycle of crank 1: the mean speed and each section's half peak-to-peak moment."""
    count = int(h.shaft_rad[-1] // cycle)
    which = np.minimum((h.shaft_rad // cycle).astype(int), count)
    speed, amplitude, twist = [], [[] for _ in range(sections)], [[] for _ in range(sections)]
    for w in range(1, count):  # the first cycle still carries the start transient
        rows = which == w
        if rows.sum() < 8:
            continue
        speed.append(float(rad_s_to_rpm(np.mean(h.signals["omega_rad_s"][rows]))))
        for k in range(sections):
            amplitude[k].append(0.5 * float(np.ptp(h.signals["section_moment_nm"][k][rows])))
            twist[k].append(0.5 * float(np.ptp(h.signals["twist_rad"][k][rows])))
    return {"speed_rpm": np.array(speed), "section_moment_amplitude_nm": [np.array(a) for a in amplitude],
            "twist_amplitude_rad": [np.array(a) for a in twist]}


def run_mbs_runup(spec: Cranktrain, options: RunupOptions | None = None, progress=None) -> ModelResult:
    """Multibody run-up: the section moment amplitude per working cycle against the current speed."""
    options = options or RunupOptions()
    start_spec = spec.with_changes(speed_rpm=options.speed_from_rpm)
    omega0, problem = initial_speed_rad_s(start_spec, MbsOptions())
    if problem:
        return failed("mbs-runup", spec, problem)
    duration = (options.speed_to_rpm - options.speed_from_rpm) / options.rate_rpm_per_s
    if options.mode == "reduced_load":
        duration = options.max_time_s
    shaft = MbsOptions(stiffness_factor=options.stiffness_factor)
    model = build_model(spec, omega0, shaft, load=_runup_load(spec, options, duration))
    step = revolution_s(options.speed_from_rpm) / options.steps_per_rev_at_start

    started = time.perf_counter()
    sim = simulate(model.system, duration, step, rho_inf=options.rho_inf, path=options.path,
                   progress=progress_adapter(progress, "run-up", duration))
    wall = time.perf_counter() - started
    stats = {"steps": sim.stats.steps, "newton_iterations": sim.stats.newton_iterations, "solve_wall_s": wall,
             "initial_speed_rad_s": omega0, "time_step_s": step}
    if sim.status == "cancelled":
        return ModelResult(model="mbs-runup", spec=spec, status="cancelled", message="cancelled", scalars=stats)
    if not sim.success:
        return failed("mbs-runup", spec, f"multibody integration failed: {sim.message}", scalars=stats)
    h = shaft_histories(model, sim)
    windows = _window_amplitudes(h, math.radians(spec.cycle_deg), spec.n_cylinders - 1)
    reached = float(rad_s_to_rpm(sim.velocity("crank1")[-1]))
    warnings = []
    if reached < 0.99 * options.speed_to_rpm:
        warnings.append(f"the run ended at {reached:.0f} rpm, below speed_to_rpm = {options.speed_to_rpm:g}")
    scalars = {**stats, "final_speed_rpm": reached,
               "section_moment_amplitude_max_nm": [float(a.max()) if a.size else 0.0
                                                   for a in windows["section_moment_amplitude_nm"]]}
    peaks = [float(windows["speed_rpm"][int(np.argmax(a))]) if a.size else math.nan
             for a in windows["section_moment_amplitude_nm"]]
    scalars["section_moment_peak_speed_rpm"] = peaks
    return ModelResult(model="mbs-runup", spec=spec, scalars=scalars, series=windows, warnings=warnings)
