"""The multibody run-up over speed (model ``mbs-runup``, thesis 5.4, 5.5): transient torsional response."""

import dataclasses
import math
import time

import numpy as np

from engines.core.results import ModelResult, failed
from engines.core.units import rad_s_to_rpm, revolution_s, rpm_to_rad_s
from engines.cranktrain_mbs.accuracy import PERIOD_ERROR_BOUND, choose_steps, period_error
from engines.cranktrain_mbs.assembly import (
    Histories,
    build_model,
    shaft_histories,
)
from engines.cranktrain_mbs.drivetrain import load_body
from engines.cranktrain_mbs.options import MbsOptions, RunupOptions
from engines.cranktrain_mbs.steady import initial_speed_rad_s, progress_adapter
from engines.description.cranktrain import Cranktrain
from engines.description.errors import SpecError
from engines.gas.pressure import mean_gas_moment_nm
from engines.mbs import (
    Moment,
    Ramp,
    simulate,
)
from engines.torsion.sweep import gas_knot_speeds

MIN_RUNUP_CYCLES = 2  # Working cycles a run-up must cover: the first settles, a window needs a full cycle.


def _runup_load(spec: Cranktrain, options: RunupOptions, duration_s: float) -> Moment:
    """The load on the load body (``drivetrain.load_body``) during the run-up: a constant reduced load, or the drive
    ``M = -mean + J slope + D (w_from + slope min(t, T) - omega)`` as the built-in ramp law."""
    mean = float(mean_gas_moment_nm(spec).sum())
    if options.mode == "reduced_load":
        return Moment("load", body=load_body(spec), value=-options.load_fraction * mean)
    from engines.rigid_shaft.energy import shaft_inertia_kgm2

    inertia = shaft_inertia_kgm2(spec)
    damping = options.drive_damping_nms_per_rad or 20.0 * inertia
    w_from, w_to = rpm_to_rad_s(options.speed_from_rpm), rpm_to_rad_s(options.speed_to_rpm)
    slope = (w_to - w_from) / duration_s
    feed_forward = inertia * slope  # moment that accelerates the rigid shaft along the ramp
    return Moment("load", body=load_body(spec), value=-mean + feed_forward + damping * w_from, damping=damping,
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


def _concatenate(parts):
    """One SimulationResult from consecutive segments (each segment's first row is the previous one's last)."""
    if len(parts) == 1:
        return parts[0]
    first = parts[0]
    rows = [first] + [p.select(slice(1, None)) for p in parts[1:]]
    return dataclasses.replace(
        parts[-1], t=np.concatenate([p.t for p in rows]), q=np.concatenate([p.q for p in rows]),
        v=np.concatenate([p.v for p in rows]), a=np.concatenate([p.a for p in rows]),
        lam=np.concatenate([p.lam for p in rows]), stats=first.stats, _reactions=None)


def runup_step(spec: Cranktrain, options: RunupOptions) -> tuple[float, list[str], dict]:
    """The constant time step of the run-up [s], warnings, and the scalars that describe it.

    "auto": the step :func:`engines.cranktrain_mbs.accuracy.choose_steps` gives at ``speed_to_rpm`` (the highest
    speed of the ramp needs the finest step per revolution; the step the highest mode needs does not depend on
    speed). A number: ``steps_per_rev_at_start`` over the first revolution, with a warning when too coarse."""
    top = max(options.speed_to_rpm, options.speed_from_rpm)
    choice = choose_steps(spec, "auto", top, options.rho_inf, options.stiffness_factor)
    auto_step = revolution_s(top) / choice.steps_per_rev
    if options.steps_per_rev_at_start == "auto":
        step = auto_step
    else:
        step = revolution_s(options.speed_from_rpm) / options.steps_per_rev_at_start
    warnings = []
    if choice.mode:
        error = period_error(2.0 * math.pi * choice.frequency_hz * step, options.rho_inf)
        if error > PERIOD_ERROR_BOUND * (1.0 + 1e-9):
            given = options.steps_per_rev_at_start
            warnings.append(f"steps_per_rev_at_start = {given} is too coarse for {choice.mode}:"
                            f" {1.0 / (choice.frequency_hz * step):.1f} steps per period, expected period error"
                            f" {100 * error:.2g} % (bound {100 * PERIOD_ERROR_BOUND:g} %; \"auto\" would use"
                            f" {math.ceil(revolution_s(options.speed_from_rpm) / auto_step)})")
    scalars = {"time_step_s": step, "steps_per_rev_at_start": revolution_s(options.speed_from_rpm) / step,
               "steps_per_rev_at_end": revolution_s(top) / step}
    return step, warnings, scalars


def run_mbs_runup(spec: Cranktrain, options: RunupOptions | None = None, progress=None) -> ModelResult:
    """Multibody run-up: the section moment amplitude per working cycle against the current speed.

    The gas force follows the speed: the run is integrated in segments of one revolution, each with the gas
    curve (:func:`engines.gas.pressure.gas_curve`, the interpolation over speed the frequency sweep uses) at
    the speed expected in the middle of the segment, continued from the state where the last one ended. A
    gas description without speed dependence runs in one piece."""
    options = options or RunupOptions()
    cycles = runup_cycles(spec, options)
    if cycles < MIN_RUNUP_CYCLES:
        name = "max_time_s" if options.mode == "reduced_load" else "rate_rpm_per_s"
        raise SpecError(f"options.{name}", f"the run-up would last {cycles:.2g} working cycles; it needs at least"
                                           f" {MIN_RUNUP_CYCLES} (the first settles): lower rate_rpm_per_s or widen"
                                           f" the speed range")
    start_spec = spec.with_changes(speed_rpm=options.speed_from_rpm)
    omega0, problem = initial_speed_rad_s(start_spec, MbsOptions())
    if problem:
        return failed("mbs-runup", spec, problem)
    duration = (options.speed_to_rpm - options.speed_from_rpm) / options.rate_rpm_per_s
    if options.mode == "reduced_load":
        duration = options.max_time_s
    shaft = MbsOptions(stiffness_factor=options.stiffness_factor)
    load = _runup_load(spec, options, duration)
    step, warnings, step_scalars = runup_step(spec, options)
    model = build_model(start_spec, omega0, shaft, load=load)
    speed_dependent = spec.gas.kind != "none" and len(gas_knot_speeds(spec)) > 1
    stop_rpm = max(options.speed_to_rpm, options.speed_from_rpm)

    started = time.perf_counter()
    if not speed_dependent:
        sim = simulate(model.system, duration, step, rho_inf=options.rho_inf, path=options.path,
                       progress=progress_adapter(progress, "run-up", duration))
        parts = [sim]
    else:
        assembly = model.system.assemble()
        parts, t, omega, previous = [], 0.0, omega0, omega0
        while t < duration * (1.0 - 1e-12):
            expected = omega + 0.5 * (omega - previous)  # the speed in the middle of the coming revolution
            span = min(2.0 * math.pi / max(omega, 1e-9), duration - t)
            nsteps = max(1, round(span / step))
            end = duration if duration - t - nsteps * step < 0.5 * step else t + nsteps * step
            gas = build_model(spec.with_changes(speed_rpm=float(rad_s_to_rpm(max(expected, 1e-3)))), omega0, shaft,
                              load=load).system.assemble()
            segment = assembly.with_parameters(f_par=gas.f_par, f_ldata=gas.f_ldata)
            if parts:
                segment = segment.with_parameters(q0=parts[-1].q[-1], v0=parts[-1].v[-1])
            report = progress_adapter(progress, "run-up", duration, (t / duration, (end - t) / duration))
            sim = simulate(segment, end, step, t_start=t, rho_inf=options.rho_inf, path=options.path, progress=report)
            parts.append(sim)
            if not sim.success:
                break
            previous, omega, t = omega, float(sim.velocity("crank1")[-1]), end
            if options.mode == "reduced_load" and rad_s_to_rpm(omega) >= stop_rpm:
                break
        sim = _concatenate(parts) if parts[-1].success else parts[-1]
    wall = time.perf_counter() - started
    stats = {"steps": sum(p.stats.steps for p in parts),
             "newton_iterations": sum(p.stats.newton_iterations for p in parts), "solve_wall_s": wall,
             "initial_speed_rad_s": omega0, **step_scalars, "segments": len(parts)}
    if sim.status == "cancelled":
        return ModelResult(model="mbs-runup", spec=spec, status="cancelled", message="cancelled", scalars=stats)
    if not sim.success:
        return failed("mbs-runup", spec, f"multibody integration failed: {sim.message}", scalars=stats)
    h = shaft_histories(model, sim)
    windows = _window_amplitudes(h, math.radians(spec.cycle_deg), len(h.signals["section_moment_nm"]))
    if windows["speed_rpm"].size == 0:
        return failed("mbs-runup", spec, "the run-up covered fewer than two working cycles (the first settles):"
                                         " lower rate_rpm_per_s or widen the speed range", scalars=stats)
    reached = float(rad_s_to_rpm(sim.velocity("crank1")[-1]))
    if reached < 0.99 * options.speed_to_rpm:
        warnings.append(f"the run ended at {reached:.0f} rpm, below speed_to_rpm = {options.speed_to_rpm:g}")
    scalars = {**stats, "final_speed_rpm": reached,
               "section_moment_amplitude_max_nm": [float(a.max()) if a.size else 0.0
                                                   for a in windows["section_moment_amplitude_nm"]]}
    peaks = [float(windows["speed_rpm"][int(np.argmax(a))]) if a.size else math.nan
             for a in windows["section_moment_amplitude_nm"]]
    scalars["section_moment_peak_speed_rpm"] = peaks
    return ModelResult(model="mbs-runup", spec=spec, scalars=scalars, series=windows, warnings=warnings)


def runup_cycles(spec: Cranktrain, options: RunupOptions) -> float:
    """Working cycles the run-up covers (at most; reduced_load: at the starting speed for max_time_s)."""
    if options.mode == "reduced_load":
        revolutions = options.max_time_s * options.speed_from_rpm / 60.0
    else:
        duration = (options.speed_to_rpm - options.speed_from_rpm) / options.rate_rpm_per_s
        revolutions = duration * 0.5 * (options.speed_from_rpm + options.speed_to_rpm) / 60.0
    return revolutions / (spec.cycle_deg / 360.0)
