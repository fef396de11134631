"""Single-zone cylinder model that generates the shipped default gas-pressure curves.

The thesis' measured tables are not public (4.3), so cranksim ships curves from this model.
It is deliberately simple: a plausible, smooth, periodic full-load pressure trace of a
spark-ignition four-stroke engine, not a combustion simulation.

Cycle coordinates: the cylinder's own 720-degree cycle, gas-exchange TDC at 0, firing TDC at 360.
The crank angle for the kinematics is the cycle angle itself (TDC at 0 and 360).

Model
-----
Volume ``V(a) = V_c + A u(a)`` with :func:`engines.kinetostatic.kinematics.slider_crank`, piston area ``A``,
clearance volume ``V_c = V_d / (eps - 1)`` from the compression ratio ``eps`` and the swept volume
``V_d = A * stroke``.

1. Intake stroke 0..180 deg: the cylinder is at the intake (charge) pressure ``p_in``.
2. Closed cycle 180 deg (BDC, where dV = 0, so the curve joins smoothly) to exhaust-valve
   opening and beyond: the single-zone energy balance, integrated by ``solve_ivp`` (DOP853,
   rtol 1e-10) from ``p(180) = p_in``::

       dp/da = ((kappa - 1) dQ/da - kappa p dV/da) / V

   ``kappa = kappa_unburned + (kappa_burned - kappa_unburned) x_b`` (polytropic exponents that
   lump the heat transfer during compression and expansion; the d(kappa)/da term is neglected).
3. Heat release: Wiebe ``x_b = 1 - exp(-a ((a - a_soc) / da_burn)^(m+1))`` after the start of
   combustion ``a_soc``, ``Q = Q_fuel * eta_v(N) * (1 - heat_loss(N)) * x_b``. The start of
   combustion follows the burn duration so that 50 % is burned ``ca50_atdc_deg`` after firing TDC
   (an engine map's knock-limited optimum, held fixed for simplicity).
4. Blowdown from exhaust-valve opening ``a_evo``: ``p = p_ex + (p_closed - p_ex) (1 - S(t))``,
   ``t = (a - a_evo) / da_blowdown`` with the C2 smoothstep ``S(t) = t^3 (10 - 15 t + 6 t^2)``.
5. Exhaust stroke to 720 deg at the exhaust back pressure ``p_ex``; around gas-exchange TDC
   (valve overlap, ``720 - da_overlap .. 720 + da_overlap``) a smoothstep blend to ``p_in``.

Speed dependence (N in rpm, reference speed ``N_ref``), all mild:

- burn duration in crank degrees ``da_burn = da_burn_ref (N / N_ref)^burn_exponent`` (turbulence
  speeds the flame nearly in proportion to N, so the duration in degrees grows slowly);
- volumetric efficiency ``eta_v = 1 - c_v ln(N / N_v)^2``, peak 1 at ``N_v``; the trapped charge
  and so the intake pressure and the fuel energy scale with it (fixed air-fuel ratio);
- wall heat loss as a fraction of the fuel energy ``heat_loss_ref (N_ref / N)^heat_loss_exponent``
  (more time per cycle at low speed);
- exhaust back pressure ``p_ex = p_ex0 + dp_ex (N / N_ref)^2`` (flow losses);
- blowdown duration in crank degrees ``da_blowdown_ref (N / N_ref)^blowdown_exponent``.

:func:`cycle_pressure` is pure and deterministic. The default fuel energy is the calibration of
``engines/gas/generate.py`` (4000 rpm, thesis geometry: mean gas moment 45.50 Nm per cylinder).
"""

import math
from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp

from engines.description.cranktrain import Geometry
from engines.kinetostatic.kinematics import slider_crank

GRID_STEP_DEG = 2.0  # Angle step of the generated tables.
CYCLE_DEG = 720.0  # Four-stroke cycle.
FIRING_TDC_DEG = 360.0  # Firing TDC in cycle coordinates.
BDC_INTAKE_DEG = 180.0  # End of the intake stroke, start of the closed cycle.
ODE_RTOL = 1e-10  # Relative tolerance of the closed-cycle integration.
ODE_ATOL_PA = 1e-4  # Absolute tolerance [Pa].
ODE_MAX_STEP_DEG = 1.0  # Largest integration step [deg] (resolves the Wiebe onset).


@dataclass(frozen=True)
class CombustionParams:
    """Parameters of the single-zone model; defaults give the shipped curves (see the module docstring)."""

    compression_ratio: float = 10.5  # eps = (V_c + V_d) / V_c, typical spark-ignition full load.
    kappa_unburned: float = 1.34  # Polytropic exponent of the fresh charge (compression).
    kappa_burned: float = 1.27  # Polytropic exponent of the burned gas (expansion).
    fuel_energy_j: float = 1273.59  # Fuel energy per cycle at eta_v = 1 [J]; engines/gas/generate.py calibrates it.
    intake_pressure_pa: float = 1.0e5  # Charge pressure at eta_v = 1 (naturally aspirated, ram tuned).
    reference_speed_rpm: float = 4000.0  # N_ref of the speed laws.
    burn_duration_deg: float = 60.0  # Wiebe duration da_burn at N_ref [deg].
    burn_exponent: float = 0.2  # Growth of the burn duration with speed.
    wiebe_a: float = 6.908  # Wiebe efficiency parameter: x_b = 0.999 at the end of the duration.
    wiebe_m: float = 2.0  # Wiebe shape parameter.
    ca50_atdc_deg: float = 7.0  # 50 % burned this many degrees after firing TDC.
    vol_eff_peak_rpm: float = 4500.0  # N_v: speed of the best volumetric efficiency.
    vol_eff_curvature: float = 0.05  # c_v of eta_v = 1 - c_v ln(N / N_v)^2.
    heat_loss_ref: float = 0.12  # Wall heat loss, fraction of the fuel energy, at N_ref.
    heat_loss_exponent: float = 0.25  # Growth of the heat loss fraction towards low speed.
    exhaust_pressure_pa: float = 1.03e5  # p_ex0: back pressure at zero flow [Pa].
    exhaust_pressure_rise_pa: float = 0.12e5  # dp_ex: rise of the back pressure at N_ref [Pa].
    evo_atdc_deg: float = 130.0  # Exhaust valve opening after firing TDC [deg].
    blowdown_deg: float = 70.0  # Blowdown duration da_blowdown at N_ref [deg].
    blowdown_exponent: float = 0.25  # Growth of the blowdown duration with speed.
    overlap_deg: float = 20.0  # Half width of the exhaust-to-intake blend around gas-exchange TDC [deg].


@dataclass(frozen=True)
class OperatingPoint:
    """The speed-dependent quantities of :class:`CombustionParams` at one speed."""

    speed_rpm: float
    vol_eff: float
    intake_pressure_pa: float
    exhaust_pressure_pa: float
    heat_release_j: float
    burn_duration_deg: float
    soc_deg: float
    blowdown_deg: float


def operating_point(speed_rpm: float, params: CombustionParams = CombustionParams()) -> OperatingPoint:
    """Evaluate the speed laws of the module docstring at ``speed_rpm``."""
    n = speed_rpm / params.reference_speed_rpm
    vol_eff = 1.0 - params.vol_eff_curvature * math.log(speed_rpm / params.vol_eff_peak_rpm) ** 2
    heat_loss = params.heat_loss_ref * n ** (-params.heat_loss_exponent)
    burn = params.burn_duration_deg * n**params.burn_exponent
    to_half = burn * (math.log(2.0) / params.wiebe_a) ** (1.0 / (params.wiebe_m + 1.0))
    return OperatingPoint(
        speed_rpm=speed_rpm,
        vol_eff=vol_eff,
        intake_pressure_pa=params.intake_pressure_pa * vol_eff,
        exhaust_pressure_pa=params.exhaust_pressure_pa + params.exhaust_pressure_rise_pa * n**2,
        heat_release_j=params.fuel_energy_j * vol_eff * (1.0 - heat_loss),
        burn_duration_deg=burn,
        soc_deg=FIRING_TDC_DEG + params.ca50_atdc_deg - to_half,
        blowdown_deg=params.blowdown_deg * n**params.blowdown_exponent,
    )


def _smoothstep(t):
    """C2 step from 0 (t <= 0) to 1 (t >= 1)."""
    t = np.clip(t, 0.0, 1.0)
    return t**3 * (10.0 - 15.0 * t + 6.0 * t * t)


def cycle_pressure(
    geometry: Geometry, speed_rpm: float, params: CombustionParams = CombustionParams()
) -> tuple[np.ndarray, np.ndarray]:
    """Absolute cylinder pressure over the 720-degree cycle at one speed.

    Returns
    -------
    crank_deg : array (360,)
        0, 2, ..., 718 deg, gas-exchange TDC at 0, firing TDC at 360.
    pressure_pa : array (360,)
        Absolute pressure [Pa].
    """
    op = operating_point(speed_rpm, params)
    r, l, e = geometry.crank_radius_m, geometry.rod_length_m, geometry.pin_offset_m
    area = geometry.piston_area_m2
    v_clear = area * geometry.stroke_m / (params.compression_ratio - 1.0)
    deg = math.pi / 180.0
    a_soc, burn = op.soc_deg, op.burn_duration_deg
    wa, m1 = params.wiebe_a, params.wiebe_m + 1.0
    q_total = op.heat_release_j
    k_u, k_b = params.kappa_unburned, params.kappa_burned

    def rhs(a, y):
        kin = slider_crank(a * deg, r, l, e)
        v = v_clear + area * float(kin.u)
        dv = area * float(kin.du) * deg
        if a > a_soc:
            s = (a - a_soc) / burn
            xb_exp = math.exp(-wa * s**m1)
            x_b = 1.0 - xb_exp
            dq = q_total * wa * m1 * s ** (m1 - 1.0) * xb_exp / burn
        else:
            x_b, dq = 0.0, 0.0
        kappa = k_u + (k_b - k_u) * x_b
        return [((kappa - 1.0) * dq - kappa * y[0] * dv) / v]

    grid = np.arange(0.0, CYCLE_DEG, GRID_STEP_DEG)
    a_evo = FIRING_TDC_DEG + params.evo_atdc_deg
    a_end = a_evo + op.blowdown_deg
    closed = (grid >= BDC_INTAKE_DEG) & (grid <= a_end)
    sol = solve_ivp(rhs, (BDC_INTAKE_DEG, a_end), [op.intake_pressure_pa], method="DOP853", t_eval=grid[closed],
                    rtol=ODE_RTOL, atol=ODE_ATOL_PA, max_step=ODE_MAX_STEP_DEG)
    if not sol.success:
        raise RuntimeError(f"closed-cycle integration failed at {speed_rpm:g} rpm: {sol.message}")
    p_in, p_ex = op.intake_pressure_pa, op.exhaust_pressure_pa
    # Gas exchange: exhaust level with the overlap blend to intake around 0 = 720 deg.
    overlap = params.overlap_deg
    wrapped = np.where(grid >= CYCLE_DEG / 2, grid - CYCLE_DEG, grid)
    p = p_ex + (p_in - p_ex) * _smoothstep((wrapped + overlap) / (2.0 * overlap))
    p = np.where((grid >= overlap) & (grid <= BDC_INTAKE_DEG), p_in, p)
    blow = 1.0 - _smoothstep((grid[closed] - a_evo) / op.blowdown_deg)
    p[closed] = p_ex + (sol.y[0] - p_ex) * blow
    return grid, p
