"""The steady-state multibody run (model ``mbs``): started from the rigid-shaft steady state (thesis 4.1)."""

import math
import time

import numpy as np
from scipy.interpolate import CubicSpline

from engines.core.results import ModelResult, failed
from engines.core.signals import free_force_scalars, torque_scalars
from engines.core.units import rad_s_to_rpm, revolution_s
from engines.cranktrain_mbs.assembly import (
    SPLINE_MARGIN_ROWS,
    build_model,
    histories,
    load_moment_nm,
    resample,
)
from engines.cranktrain_mbs.options import MbsOptions
from engines.description.cranktrain import Cranktrain
from engines.mbs import (
    recover,
    simulate,
)


def initial_speed_rad_s(spec: Cranktrain, options: MbsOptions) -> tuple[float, str]:
    """Initial crank speed for a start in steady state (thesis 4.1), and an error message or ''."""
    if options.constant_speed:
        return spec.omega_rad_s, ""
    from engines.rigid_shaft.analytic import AnalyticOptions, run_analytic

    rigid = run_analytic(spec, AnalyticOptions())
    if not rigid.ok:
        return math.nan, f"no steady-state start: {rigid.message}"
    return float(rigid.scalars["initial_speed_rad_s"]), ""


def progress_adapter(progress, label: str, t_end: float):
    """The integrator's ``progress(t, fraction)`` as the models' ``progress(fraction, message)``."""
    if progress is None:
        return None

    def report(t, fraction):
        return progress(float(fraction), f"{label}: simulated {t:.4g} of {t_end:.4g} s")

    return report


def run_mbs(spec: Cranktrain, options: MbsOptions | None = None, progress=None) -> ModelResult:
    """Steady-state multibody run: start in motion, settle, report ``cycles`` on the shaft-angle grid."""
    options = options or MbsOptions()
    omega0, problem = initial_speed_rad_s(spec, options)
    if problem:
        return failed("mbs", spec, problem)
    model = build_model(spec, omega0, options)
    rev_s = revolution_s(spec.speed_rpm)
    cycle_rev = spec.cycle_deg / 360.0
    step = rev_s / options.steps_per_rev
    t_end = options.total_cycles * cycle_rev * rev_s + 4 * step  # a little past the last cycle
    started = time.perf_counter()
    sim = simulate(model.system, t_end, step, rho_inf=options.rho_inf, path=options.path,
                   progress=progress_adapter(progress, "mbs", t_end))
    wall = time.perf_counter() - started
    stats = {"steps": sim.stats.steps, "newton_iterations": sim.stats.newton_iterations,
             "factorizations": sim.stats.factorizations, "solve_wall_s": wall, "initial_speed_rad_s": omega0}
    if not sim.success:
        return ModelResult(model="mbs", spec=spec, status="failed" if sim.status == "failed" else "cancelled",
                           message=f"multibody integration {sim.status}: {sim.message}", scalars=stats)
    cycle = math.radians(spec.cycle_deg)
    shaft_rad = sim.coordinate("crank1") - model.pin_offsets_rad[0]
    reached = shaft_rad[-1] / cycle
    if reached < options.total_cycles:
        return failed("mbs", spec, f"the shaft turned only {reached:.3f} of {options.total_cycles} cycles in the"
                                   f" simulated time (mean speed far below nominal: stalled?)", scalars=stats)
    start = options.settle_cycles * cycle
    bounds = CubicSpline(shaft_rad, sim.t)(np.arange(options.total_cycles + 1) * cycle)
    # The reported cycles (and a margin for the spline) get the consistent index-1 velocities and
    # multipliers: the index-3 ones carry an O(h) error of 0.4 % of the free-force amplitude at 400 steps/rev.
    first = max(0, int(np.searchsorted(shaft_rad, start)) - SPLINE_MARGIN_ROWS)
    recovered = recover(sim.select(slice(first, None)))
    stats["solve_wall_s"] = time.perf_counter() - started
    h = histories(model, recovered)
    per_cycle = options.steps_per_rev * int(round(cycle_rev))
    grid = start + np.arange(per_cycle * options.cycles) * cycle / per_cycle  # every reported cycle
    series = resample(h, grid)
    cycle_speeds_rpm = rad_s_to_rpm(cycle / np.diff(bounds))
    kept = bounds[-1] - bounds[options.settle_cycles]
    mean_omega = options.cycles * cycle / kept
    omega = series["omega_rad_s"]
    per_crank = {name: series.pop(name) for name in ("piston_travel_m", "cylinder_free_force_vertical_n",
                                                     "cylinder_free_force_horizontal_n", "bearing_force_vertical_n",
                                                     "bearing_force_horizontal_n")}
    z = np.array([c.axial_position_m for c in spec.cylinders])[:, None]
    series["free_moment_transverse_nm"] = (z * per_crank["cylinder_free_force_vertical_n"]).sum(axis=0)
    series["free_moment_vertical_nm"] = (z * per_crank["cylinder_free_force_horizontal_n"]).sum(axis=0)
    series["section_moment_nm"] = list(series["section_moment_nm"])
    series["twist_rad"] = list(series["twist_rad"])
    series["crank_speed_rad_s"] = list(series["crank_speed_rad_s"])
    series["crank_acceleration_rad_s2"] = list(series["crank_acceleration_rad_s2"])
    series["time_s"] = series["time_s"] - series["time_s"][0]
    series = {"shaft_deg": np.rad2deg(grid - start), **series}
    cylinders = [{"piston_travel_m": per_crank["piston_travel_m"][k],
                  "free_force_vertical_n": per_crank["cylinder_free_force_vertical_n"][k],
                  "free_force_horizontal_n": per_crank["cylinder_free_force_horizontal_n"][k],
                  "bearing_force_vertical_n": per_crank["bearing_force_vertical_n"][k],
                  "bearing_force_horizontal_n": per_crank["bearing_force_horizontal_n"][k]}
                 for k in range(spec.n_cylinders)]
    sections = series["section_moment_nm"]
    scalars = {
        **stats,
        "mean_speed_rpm": rad_s_to_rpm(mean_omega),
        "mean_speed_drift_rpm_per_cycle": float(np.diff(cycle_speeds_rpm)[-1]) if options.total_cycles > 1 else 0.0,
        "cycle_mean_speeds_rpm": cycle_speeds_rpm.tolist(),
        "cyclic_irregularity": float((omega.max() - omega.min()) / mean_omega),
        "omega_min_rad_s": float(omega.min()),
        "omega_max_rad_s": float(omega.max()),
        "load_moment_nm": load_moment_nm(spec) if not options.constant_speed else float("nan"),
        "section_moment_mean_nm": [float(np.mean(m)) for m in sections],
        "section_moment_amplitude_nm": [float(0.5 * np.ptp(m)) for m in sections],
        **torque_scalars(series["torque_nm"]),
        **free_force_scalars(series, spec.cycle_deg * options.cycles),
    }
    if options.constant_speed:
        del scalars["load_moment_nm"]
    return ModelResult(model="mbs", spec=spec, scalars=scalars, series=series, cylinders=cylinders,
                       message=f"integrator: {sim.path} ({sim.path_note})" if sim.path_note else "")
