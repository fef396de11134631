"""The cranktrain as a multibody model (thesis 4.1, 4.2, Figure 11), started in steady state.

Built from the description with the elements of :mod:`engines.mbs`:

- ``block``: the engine block, fixed to ground by the joint ``mount``; the force the block exerts
  on ground is the free force, its moment the torque the engine hands to its mounting;
- per cylinder k: ``crank{k}`` on the revolute joint ``bearing{k}`` to the block, the connecting
  rod (the distance constraint ``rod{k}`` when the rod is massless, as in the thesis, else the
  body ``rod{k}`` with revolute joints ``big_end{k}`` and ``small_end{k}``), ``piston{k}`` on the
  prismatic joint ``liner{k}`` along the cylinder axis (bank angle and pin offset respected), and
  the gas force ``gas{k}`` between piston and block (the built-in ``Fourier`` law of the angle of
  ``crank{k}``: the GasCurve's series times the piston area, so the run stays on the compiled path
  and the Newton matrix has the force's derivative by the crank angle);
- crankshaft sections: rotational spring-dampers ``section{k}`` between neighbouring cranks,
  absolute dampers ``damper{k}`` between crank and block; the flywheel inertia on crank 1 (or the
  body ``flywheel`` behind the section ``flywheel_shaft``); the load moment on crank 1 against
  ground, or (option ``constant_speed``) constant-angular-velocity drivers on every crank instead.

The run-up's dynamometer drive is the built-in ``Ramp`` law of a ``Moment``. The reported cycles get the
consistent index-1 velocities and multipliers (``engines.mbs.recover``), so the free forces and the torque
carry no index-3 multiplier error.

Frames: the multibody package counts angles counter-clockwise, the description measures bank and
crank angles in the direction of rotation from the vertical. The model is built in the mirror
image of the engine frame (X_mbs = -x_engine, Y_mbs = y), so the crank turns counter-clockwise
and a crank body's angle is the angle of its pin from the vertical, ``psi = shaft angle - tdc_deg +
bank_deg``. Results are mirrored back.
"""

import math
import time
from dataclasses import dataclass

import numpy as np
from scipy.interpolate import CubicSpline

from engines.core import options as opt
from engines.core.results import ModelResult, failed
from engines.core.signals import free_force_scalars, torque_scalars
from engines.description import fields as fd
from engines.description.cranktrain import Cranktrain
from engines.description.errors import SpecError
from engines.gas.pressure import gas_curve, mean_gas_moment_nm
from engines.kinetostatic.kinematics import slider_crank
from engines.mbs import (
    GROUND,
    AngularVelocityDriver,
    DistanceConstraint,
    FixedJoint,
    Fourier,
    Moment,
    MultibodySystem,
    PointForce,
    PrismaticJoint,
    Ramp,
    RevoluteJoint,
    RigidBody,
    RotationalSpringDamper,
    recover,
    simulate,
)
from engines.mbs.constants import PATHS

BLOCK_MASS_KG = 100.0  # Mass of the engine block body; it is fixed, so the value only scales nothing.
BLOCK_INERTIA_KGM2 = 10.0  # Inertia of the block body (fixed, without effect on results).
TINY_INERTIA_KGM2 = 1e-9  # Inertia given to a piston so that its angle equation stays regular.
SPLINE_MARGIN_ROWS = 8  # Rows kept before the reported cycles for the resampling spline.


def _path():
    return fd.choice("auto", choices=PATHS, label="Integrator path",
                     help="auto: the compiled loop when numba is available and the model allows it")


@dataclass(frozen=True)
class MbsOptions:
    """Options of the steady-state multibody run.

    steps_per_rev : time steps per crank revolution (thesis: 400)
    settle_cycles : working cycles run and dropped before the reported ones
    cycles : working cycles reported
    rho_inf : spectral radius at infinity of generalized-alpha (1 = no numerical damping)
    constant_speed : replace the load by constant-angular-velocity drivers on every crank, the
        kinetostatic assumption (thesis 5.3.3: the MBS then reproduces the kinetostatic model)
    stiffness_factor : multiplies every crankshaft stiffness (thesis 5.4.9: 100 for a stiff shaft)
    path : "auto", "numpy" or "compiled" implementation of the integrator
    """

    steps_per_rev: int = opt.steps_per_rev()
    settle_cycles: int = opt.settle_cycles()
    cycles: int = fd.integer(1, lo=1, hi=1000, label="Kept cycles", help="working cycles reported")
    rho_inf: float = opt.rho_inf()
    constant_speed: bool = fd.boolean(False, label="Constant speed",
                                      help="drive every crank at constant speed (the kinetostatic assumption)")
    stiffness_factor: float = opt.stiffness_factor()
    path: str = _path()

    def __post_init__(self):
        fd.validate(self)

    @property
    def total_cycles(self) -> int:
        return self.settle_cycles + self.cycles


@dataclass(frozen=True)
class CranktrainModel:
    """The multibody system of a cranktrain and what is needed to read its results."""

    system: MultibodySystem
    spec: Cranktrain
    pin_offsets_rad: np.ndarray  # psi_k - shaft angle, per crank
    flywheel_body: str | None
    section_stiffness: tuple[float, ...]
    section_damping: tuple[float, ...]


def pin_offsets_rad(spec: Cranktrain) -> np.ndarray:
    """Angle of each crank pin from the vertical at shaft angle 0: ``bank_deg - tdc_deg``."""
    return np.deg2rad([c.bank_deg - c.tdc_deg for c in spec.cylinders])


def load_moment_nm(spec: Cranktrain) -> float:
    """Constant load moment on crank 1 for the load kinds ``mean_gas`` and ``constant`` (0 otherwise)."""
    if spec.load.kind == "mean_gas":
        return float(mean_gas_moment_nm(spec).sum())
    if spec.load.kind == "constant":
        return float(spec.load.moment_nm)
    return 0.0


def _rot(angle: float, x: float, y: float) -> tuple[float, float]:
    c, s = math.cos(angle), math.sin(angle)
    return c * x - s * y, s * x + c * y


def gas_force_law(spec: Cranktrain, k: int, offset_rad: float) -> Fourier | None:
    """The gas force of cylinder k (0-based) as a Fourier law of the angle of its crank body.

    ``F_G = (p(a) - p_crankcase) A`` with the cylinder's cycle angle ``a = shaft angle + 360 - firing_deg``
    and the shaft angle ``theta_crank - offset_rad``: the GasCurve's series scaled by the piston area,
    ``scale = 360 / cycle_deg`` (0.5 for four-stroke), ``phase = offset_rad - radians(360 - firing_deg)``.
    None for ``gas.kind == 'none'``."""
    if spec.gas.kind == "none":
        return None
    curve = gas_curve(spec.gas, spec.cycle, spec.speed_rpm)
    area = spec.geometry.piston_area_m2
    shift_rad = math.radians(360.0 - spec.cylinders[k].firing_deg)
    return Fourier(body=f"crank{k + 1}", mean=(curve.mean_pa - spec.gas.crankcase_pressure_pa) * area,
                   cos=tuple(curve.cos_pa * area), sin=tuple(curve.sin_pa * area), scale=360.0 / spec.cycle_deg,
                   phase=offset_rad - shift_rad)


def build_model(spec: Cranktrain, omega0: float, options: MbsOptions | None = None,
                load: Moment | None = None) -> CranktrainModel:
    """The multibody system at shaft angle 0, every body moving as a rigid shaft at ``omega0``.

    ``options`` supplies ``stiffness_factor`` and ``constant_speed``; ``load`` replaces the
    description's load on crank 1 when given (the run-up's drive)."""
    options = options or MbsOptions()
    g, m = spec.geometry, spec.masses
    r, l, e = g.crank_radius_m, g.rod_length_m, g.pin_offset_m
    offsets = pin_offsets_rad(spec)
    s = MultibodySystem()
    s.add_body(RigidBody("block", mass=BLOCK_MASS_KG, inertia=BLOCK_INERTIA_KGM2))
    s.add_joint(FixedJoint("mount", body_i="block", body_j=GROUND))
    lumped_flywheel = spec.flywheel.stiffness_nm_per_rad is None
    n = spec.n_cylinders
    for k, cyl in enumerate(spec.cylinders, start=1):
        psi = float(offsets[k - 1])
        bank = math.radians(cyl.bank_deg)
        theta = psi - bank  # crank angle from the cylinder axis
        inertia = m.crank_inertia_kgm2 + (spec.flywheel.inertia_kgm2 if k == 1 and lumped_flywheel else 0.0)
        pin = _rot(psi, 0.0, r)
        pin_velocity = (-omega0 * pin[1], omega0 * pin[0])
        # Crank body: its centre of mass (the unbalanced rotating mass) sits at the pin.
        s.add_body(RigidBody(f"crank{k}", mass=m.crank_rotating_kg, inertia=inertia, x=pin[0], y=pin[1],
                             theta=psi, vx=pin_velocity[0], vy=pin_velocity[1], omega=omega0))
        s.add_joint(RevoluteJoint(f"bearing{k}", body_i="block", body_j=f"crank{k}", point_j=(0.0, -r)))

        axis = (-math.sin(bank), math.cos(bank))  # cylinder axis, away from the crank (mirrored frame)
        lateral = (-math.cos(bank), -math.sin(bank))  # direction the pin moves just after TDC
        kin = slider_crank(np.array([theta]), r, l, e)
        height = float(math.sqrt((l + r) ** 2 - e * e) - kin.u[0])  # pin position along the axis
        piston = (e * lateral[0] + height * axis[0], e * lateral[1] + height * axis[1])
        speed_along = -float(kin.du[0]) * omega0
        piston_velocity = (speed_along * axis[0], speed_along * axis[1])
        s.add_body(RigidBody(f"piston{k}", mass=m.piston_kg, inertia=TINY_INERTIA_KGM2, x=piston[0], y=piston[1],
                             theta=bank, vx=piston_velocity[0], vy=piston_velocity[1]))
        s.add_joint(PrismaticJoint(f"liner{k}", body_i="block", body_j=f"piston{k}", axis=axis,
                                   point_i=(e * lateral[0], e * lateral[1])))
        if m.rod_kg == 0.0:
            s.add_joint(DistanceConstraint(f"rod{k}", body_i=f"crank{k}", body_j=f"piston{k}", length=l))
        else:
            c = m.rod_cg_from_big_end_m
            dx, dy = piston[0] - pin[0], piston[1] - pin[1]
            rod_angle = math.atan2(dy, dx)
            dvx, dvy = piston_velocity[0] - pin_velocity[0], piston_velocity[1] - pin_velocity[1]
            s.add_body(RigidBody(
                f"rod{k}", mass=m.rod_kg, inertia=max(m.rod_inertia_kgm2, TINY_INERTIA_KGM2),
                x=pin[0] + c * dx / l, y=pin[1] + c * dy / l, theta=rod_angle,
                vx=pin_velocity[0] + c * dvx / l, vy=pin_velocity[1] + c * dvy / l,
                omega=(dx * dvy - dy * dvx) / (l * l)))
            s.add_joint(RevoluteJoint(f"big_end{k}", body_i=f"crank{k}", body_j=f"rod{k}", point_j=(-c, 0.0)))
            s.add_joint(RevoluteJoint(f"small_end{k}", body_i=f"piston{k}", body_j=f"rod{k}", point_j=(l - c, 0.0)))

    for k in range(1, n + 1):
        law = gas_force_law(spec, k - 1, float(offsets[k - 1]))
        if law is not None:
            bank = math.radians(spec.cylinders[k - 1].bank_deg)
            s.add_force(PointForce(f"gas{k}", body_i="block", body_j=f"piston{k}",
                                   direction=(math.sin(bank), -math.cos(bank)), law=law))

    shaft = spec.crankshaft
    stiffness = tuple(c * options.stiffness_factor for c in shaft.stiffness_nm_per_rad)
    for k in range(1, n):
        s.add_force(RotationalSpringDamper(f"section{k}", body_i=f"crank{k}", body_j=f"crank{k + 1}",
                                           stiffness=stiffness[k - 1],
                                           damping=shaft.relative_damping_nms_per_rad[k - 1]))
    for k, damping in enumerate(shaft.absolute_damping_nms_per_rad, start=1):
        if damping > 0.0:
            s.add_force(RotationalSpringDamper(f"damper{k}", body_i="block", body_j=f"crank{k}", damping=damping))

    flywheel_body = None
    if not lumped_flywheel:
        flywheel_body = "flywheel"
        s.add_body(RigidBody("flywheel", mass=0.0, inertia=max(spec.flywheel.inertia_kgm2, TINY_INERTIA_KGM2),
                             theta=float(offsets[0]), omega=omega0))
        s.add_joint(RevoluteJoint("flywheel_bearing", body_i="block", body_j="flywheel"))
        s.add_force(RotationalSpringDamper("flywheel_shaft", body_i="flywheel", body_j="crank1",
                                           stiffness=spec.flywheel.stiffness_nm_per_rad * options.stiffness_factor))

    if load is not None:
        s.add_force(load)
    elif options.constant_speed:
        for k in range(1, n + 1):
            s.add_joint(AngularVelocityDriver(f"driver{k}", body_i=f"crank{k}", body_j=GROUND, omega=omega0))
    elif spec.load.kind == "damping":
        s.add_force(Moment("load", body="crank1", damping=spec.load.coefficient_nms_per_rad))
    elif spec.load.kind in ("mean_gas", "constant"):
        s.add_force(Moment("load", body="crank1", value=-load_moment_nm(spec)))
    return CranktrainModel(s, spec, offsets, flywheel_body, stiffness, shaft.relative_damping_nms_per_rad)


def initial_speed_rad_s(spec: Cranktrain, options: MbsOptions) -> tuple[float, str]:
    """Initial crank speed for a start in steady state (thesis 4.1), and an error message or ''."""
    if options.constant_speed:
        return spec.omega_rad_s, ""
    from engines.rigid_shaft.analytic import AnalyticOptions, run_analytic

    rigid = run_analytic(spec, AnalyticOptions())
    if not rigid.ok:
        return math.nan, f"no steady-state start: {rigid.message}"
    return float(rigid.scalars["initial_speed_rad_s"]), ""


def _progress_adapter(progress, label: str, t_end: float):
    """The integrator's ``progress(t, fraction)`` as the models' ``progress(fraction, message)``."""
    if progress is None:
        return None

    def report(t, fraction):
        return progress(float(fraction), f"{label}: simulated {t:.4g} of {t_end:.4g} s")

    return report


@dataclass(frozen=True)
class _Histories:
    """Time histories read off a simulation, one row per stored step."""

    shaft_rad: np.ndarray  # (N,) shaft angle seen at crank 1
    signals: dict[str, np.ndarray]  # name -> (N,) or (k, N)


def _shaft_histories(model: CranktrainModel, sim) -> _Histories:
    """Crank speeds, section twists and moments against the shaft angle."""
    n = model.spec.n_cylinders
    crank_theta = np.array([sim.coordinate(f"crank{k}") for k in range(1, n + 1)])
    crank_omega = np.array([sim.velocity(f"crank{k}") for k in range(1, n + 1)])
    crank_alpha = np.array([sim.a[:, sim.assembly.coordinate_index[(f"crank{k}", "theta")]] for k in range(1, n + 1)])
    offsets = model.pin_offsets_rad[:, None]
    twist = np.diff(crank_theta - offsets, axis=0)
    section = (np.asarray(model.section_stiffness)[:, None] * twist
               + np.asarray(model.section_damping)[:, None] * np.diff(crank_omega, axis=0))
    signals = {
        "omega_rad_s": crank_omega[0],
        "alpha_rad_s2": crank_alpha[0],
        "crank_speed_rad_s": crank_omega,
        "crank_acceleration_rad_s2": crank_alpha,
        "section_moment_nm": section,
        "twist_rad": twist,
        "time_s": sim.t,
    }
    return _Histories(crank_theta[0] - offsets[0, 0], signals)


def _histories(model: CranktrainModel, sim) -> _Histories:
    """Everything the steady-state result reports, against the shaft angle."""
    spec, system = model.spec, model.system
    shaft = _shaft_histories(model, sim)
    mount = sim.reaction("mount")
    g = spec.geometry
    top = math.sqrt((g.crank_radius_m + g.rod_length_m) ** 2 - g.pin_offset_m**2)
    travel, block_vertical, block_horizontal, bearing_vertical, bearing_horizontal = [], [], [], [], []
    for k, cyl in enumerate(spec.cylinders, start=1):
        bank = math.radians(cyl.bank_deg)
        axis = (-math.sin(bank), math.cos(bank))
        travel.append(top - (sim.coordinate(f"piston{k}", "x") * axis[0] + sim.coordinate(f"piston{k}", "y") * axis[1]))
        bearing, liner = sim.reaction(f"bearing{k}"), sim.reaction(f"liner{k}")
        bearing_vertical.append(bearing.fy)
        bearing_horizontal.append(-bearing.fx)
        fx, fy = bearing.fx + liner.fx, bearing.fy + liner.fy
        if f"gas{k}" in system.forces:
            force = system.forces[f"gas{k}"]
            gas = force.value + force.law.value(sim.coordinate(force.law.body))
            fx, fy = fx - gas * math.sin(bank), fy + gas * math.cos(bank)
        block_vertical.append(fy)
        block_horizontal.append(-fx)
    signals = {
        **shaft.signals,
        "free_force_vertical_n": -mount.fy,
        "free_force_horizontal_n": mount.fx,
        "torque_nm": mount.moment,
        "piston_travel_m": np.array(travel),
        "cylinder_free_force_vertical_n": np.array(block_vertical),
        "cylinder_free_force_horizontal_n": np.array(block_horizontal),
        "bearing_force_vertical_n": np.array(bearing_vertical),
        "bearing_force_horizontal_n": np.array(bearing_horizontal),
    }
    return _Histories(shaft.shaft_rad, signals)


def _resample(h: _Histories, grid_rad: np.ndarray) -> dict[str, np.ndarray]:
    """Every signal at the shaft angles ``grid_rad`` (cubic spline against the shaft angle, which
    grows monotonically)."""
    names = list(h.signals)
    rows = [np.atleast_2d(h.signals[name]) for name in names]
    stacked = np.vstack(rows)
    values = CubicSpline(h.shaft_rad, stacked, axis=1)(grid_rad)
    out, start = {}, 0
    for name, row in zip(names, rows, strict=True):
        block = values[start:start + row.shape[0]]
        out[name] = block[0] if np.ndim(h.signals[name]) == 1 else block
        start += row.shape[0]
    return out


def run_mbs(spec: Cranktrain, options: MbsOptions | None = None, progress=None) -> ModelResult:
    """Steady-state multibody run: start in motion, settle, report ``cycles`` on the shaft-angle grid."""
    options = options or MbsOptions()
    omega0, problem = initial_speed_rad_s(spec, options)
    if problem:
        return failed("mbs", spec, problem)
    model = build_model(spec, omega0, options)
    revolution_s = 60.0 / spec.speed_rpm
    cycle_rev = spec.cycle_deg / 360.0
    step = revolution_s / options.steps_per_rev
    t_end = options.total_cycles * cycle_rev * revolution_s + 4 * step  # a little past the last cycle
    started = time.perf_counter()
    sim = simulate(model.system, t_end, step, rho_inf=options.rho_inf, path=options.path,
                   progress=_progress_adapter(progress, "mbs", t_end))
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
    h = _histories(model, recovered)
    per_cycle = options.steps_per_rev * int(round(cycle_rev))
    grid = start + np.arange(per_cycle * options.cycles) * cycle / per_cycle  # every reported cycle
    series = _resample(h, grid)
    cycle_speeds_rpm = cycle / np.diff(bounds) * 30.0 / math.pi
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
        "mean_speed_rpm": mean_omega * 30.0 / math.pi,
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


RUNUP_MODES = ("drive", "reduced_load")  # How the run-up accelerates the engine.


@dataclass(frozen=True)
class RunupOptions:
    """Options of the multibody run-up (thesis 5.4, 5.5: transient torsional response over speed).

    speed_from_rpm, speed_to_rpm : speed range
    mode : "drive" — crank 1 is held on a linear speed ramp by a dynamometer: the mean-gas load,
        the moment that accelerates the rigid shaft along the ramp, and a damper
        (``drive_damping_nms_per_rad``) between the ramp and crank 1; "reduced_load" — the
        thesis' way: a constant load of ``load_fraction`` times the mean gas moment lets the engine
        accelerate by itself (the run ends at speed_to_rpm or after ``max_time_s``)
    rate_rpm_per_s : ramp rate of the drive
    steps_per_rev_at_start : time step, constant over the run, as a fraction of the first revolution
        (thesis: 800); the steps per revolution fall as the speed grows
    drive_damping_nms_per_rad : damper between the speed ramp and crank 1 (default: 20 x shaft inertia
        per second, which follows the ramp within a fraction of a percent)
    The gas pressure is the description's curve at its nominal speed throughout, as in the thesis.
    """

    speed_from_rpm: float = fd.number(1000.0, lo=10.0, hi=30000.0, unit="rpm", display="rpm", label="Run-up from")
    speed_to_rpm: float = fd.number(7000.0, lo=10.0, hi=30000.0, unit="rpm", display="rpm", label="Run-up to")
    mode: str = fd.choice("drive", choices=RUNUP_MODES, label="Run-up mode",
                          help="drive: a dynamometer holds a speed ramp; reduced_load: the thesis' way")
    rate_rpm_per_s: float = fd.number(2000.0, lo=1.0, hi=1e6, unit="rpm/s", display="rpm_s", label="Run-up rate")
    load_fraction: float = fd.number(0.6, lo=0.0, hi=1.0, hi_open=True, label="Load fraction",
                                     help="reduced_load: constant load as a fraction of the mean gas moment")
    max_time_s: float = fd.number(30.0, lo=0.01, hi=3600.0, unit="s", label="Longest run-up",
                                  help="reduced_load: the run ends after this time at the latest")
    steps_per_rev_at_start: int = opt.steps_per_rev(800, "Steps per revolution at start")
    rho_inf: float = opt.rho_inf()
    stiffness_factor: float = opt.stiffness_factor()
    drive_damping_nms_per_rad: float | None = fd.number(
        None, lo=0.0, hi=1e9, lo_open=True, unit="Nm s/rad", display="nms_rad", nullable=True,
        label="Drive damping", help="between the speed ramp and crank 1 (blank: 20 x shaft inertia per second)")
    path: str = _path()

    def __post_init__(self):
        fd.validate(self)
        if self.speed_to_rpm <= self.speed_from_rpm:
            raise SpecError("speed_to_rpm", f"must exceed speed_from_rpm = {self.speed_from_rpm:g} rpm")


def _runup_load(spec: Cranktrain, options: RunupOptions, duration_s: float) -> Moment:
    """The load on crank 1 during the run-up: a constant reduced load, or the drive
    ``M = -mean + J slope + D (w_from + slope min(t, T) - omega)`` as the built-in ramp law."""
    mean = float(mean_gas_moment_nm(spec).sum())
    if options.mode == "reduced_load":
        return Moment("load", body="crank1", value=-options.load_fraction * mean)
    from engines.rigid_shaft.energy import shaft_inertia_kgm2

    inertia = shaft_inertia_kgm2(spec)
    damping = options.drive_damping_nms_per_rad or 20.0 * inertia
    w_from, w_to = options.speed_from_rpm * math.pi / 30.0, options.speed_to_rpm * math.pi / 30.0
    slope = (w_to - w_from) / duration_s
    feed_forward = inertia * slope  # moment that accelerates the rigid shaft along the ramp
    return Moment("load", body="crank1", value=-mean + feed_forward + damping * w_from, damping=damping,
                  law=Ramp(slope=damping * slope, until=duration_s))


def _window_amplitudes(h: _Histories, cycle: float, sections: int) -> dict[str, np.ndarray]:
    """Per working cycle of crank 1: the mean speed and each section's half peak-to-peak moment."""
    count = int(h.shaft_rad[-1] // cycle)
    which = np.minimum((h.shaft_rad // cycle).astype(int), count)
    speed, amplitude, twist = [], [[] for _ in range(sections)], [[] for _ in range(sections)]
    for w in range(1, count):  # the first cycle still carries the start transient
        rows = which == w
        if rows.sum() < 8:
            continue
        speed.append(float(np.mean(h.signals["omega_rad_s"][rows])) * 30.0 / math.pi)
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
    step = 60.0 / options.speed_from_rpm / options.steps_per_rev_at_start

    started = time.perf_counter()
    sim = simulate(model.system, duration, step, rho_inf=options.rho_inf, path=options.path,
                   progress=_progress_adapter(progress, "run-up", duration))
    wall = time.perf_counter() - started
    stats = {"steps": sim.stats.steps, "newton_iterations": sim.stats.newton_iterations, "solve_wall_s": wall,
             "initial_speed_rad_s": omega0, "time_step_s": step}
    if sim.status == "cancelled":
        return ModelResult(model="mbs-runup", spec=spec, status="cancelled", message="cancelled", scalars=stats)
    if not sim.success:
        return failed("mbs-runup", spec, f"multibody integration failed: {sim.message}", scalars=stats)
    h = _shaft_histories(model, sim)
    windows = _window_amplitudes(h, math.radians(spec.cycle_deg), spec.n_cylinders - 1)
    reached = float(sim.velocity("crank1")[-1]) * 30.0 / math.pi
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
