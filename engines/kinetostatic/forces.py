"""Forces in each slider-crank for a given crank speed history (thesis 2.2.2, eqs. 10-14, 64-66).

Shared by the kinetostatic model (constant speed, no angular acceleration) and the analytical
dynamics (speed and acceleration from the energy method). Arrays have shape
``(n_cylinders, n_angles)``.

Frame: y vertical (the axis of a cylinder with ``bank_deg = 0``, pointing away from the crank),
x horizontal, positive towards where a crank pin moves just after its vertical position. A
cylinder's bank angle and a crank pin's angle are measured from y in the direction of rotation,
so the pin of cylinder k points at ``psi = theta_k + bank_k`` with crank angle
``theta_k = shaft angle - tdc_deg_k``.
"""

from dataclasses import dataclass

import numpy as np

from engines.description.cranktrain import Cranktrain
from engines.kinetostatic.kinematics import SliderCrankState, slider_crank

INTERNAL = ("crank_angle_rad", "pin_x", "pin_y")  # CylinderForces fields not reported per cylinder.


@dataclass(frozen=True)
class CylinderForces:
    """Per-cylinder kinematics and forces; every field has shape (n_cylinders, n_angles).

    Forces along the cylinder axis are positive towards the crank (the gas pushes the piston
    down); moments on the crank are positive in the direction of rotation. The free force of a
    cylinder is the sum of its inertia forces, in the engine frame.
    """

    crank_angle_rad: np.ndarray
    piston_travel_m: np.ndarray
    piston_velocity_m_s: np.ndarray
    piston_acceleration_m_s2: np.ndarray
    gas_force_n: np.ndarray
    piston_force_n: np.ndarray
    rod_force_n: np.ndarray
    side_force_n: np.ndarray
    tangential_force_n: np.ndarray
    radial_force_n: np.ndarray
    gas_moment_nm: np.ndarray
    mass_moment_nm: np.ndarray
    crank_moment_nm: np.ndarray
    free_force_vertical_n: np.ndarray
    free_force_horizontal_n: np.ndarray
    pin_x: np.ndarray | None = None  # sin(psi): direction of the crank pin, engine frame (not reported)
    pin_y: np.ndarray | None = None  # cos(psi)

    def per_cylinder(self, k: int) -> dict[str, np.ndarray]:
        """The arrays of cylinder ``k`` by name (the result contract's ``series.cylinders[k]``)."""
        return {name: getattr(self, name)[k] for name in self.__dataclass_fields__ if name not in INTERNAL}


def cylinder_rotating_mass_kg(spec: Cranktrain) -> float | np.ndarray:
    """Rotating mass at the pin radius counted with each cylinder: the big-end share of its rod plus
    its share of the crank's unbalanced mass (``crank_rotating_kg`` split evenly among the cylinders
    of a shared throw). A number when every cylinder has its own throw, else shape (n_cylinders, 1)."""
    if not spec.shares_throws:
        return spec.rotating_mass_kg
    m = spec.masses
    rod_share = spec.rotating_mass_kg - m.crank_rotating_kg
    per_cylinder = np.empty(spec.n_cylinders)
    for crank in spec.cranks:
        per_cylinder[list(crank.cylinders)] = rod_share + m.crank_rotating_kg / len(crank.cylinders)
    return per_cylinder[:, None]


def crank_angles_rad(spec: Cranktrain, shaft_deg: np.ndarray) -> np.ndarray:
    """Crank angle of every cylinder from its own axis, shape (n_cylinders, n_angles)."""
    tdc = np.array([c.tdc_deg for c in spec.cylinders])[:, None]
    return np.deg2rad(np.asarray(shaft_deg, dtype=float)[None, :] - tdc)


def _kinematics_by_tdc(spec: Cranktrain, theta: np.ndarray, g) -> SliderCrankState:
    """Slider-crank kinematics of every cylinder, evaluated once per distinct TDC angle (cylinders
    sharing a crank throw angle share their kinematics, e.g. pairs in an inline four)."""
    tdc = [c.tdc_deg for c in spec.cylinders]
    distinct = sorted(set(tdc))
    if len(distinct) == len(tdc):
        return slider_crank(theta, g.crank_radius_m, g.rod_length_m, g.pin_offset_m)
    rows = [tdc.index(t) for t in distinct]
    which = np.array([distinct.index(t) for t in tdc])
    kin = slider_crank(theta[rows], g.crank_radius_m, g.rod_length_m, g.pin_offset_m)
    return SliderCrankState(**{name: getattr(kin, name)[which] for name in SliderCrankState.__dataclass_fields__})


def cylinder_forces(
    spec: Cranktrain,
    shaft_deg: np.ndarray,
    omega_rad_s: np.ndarray | float,
    alpha_rad_s2: np.ndarray | float,
    gas_force_n: np.ndarray,
) -> CylinderForces:
    """Kinematics and forces of every cylinder.

    Parameters
    ----------
    spec : the cranktrain
    shaft_deg : shaft angles, shape (n,)
    omega_rad_s, alpha_rad_s2 : crank speed and angular acceleration at those angles, scalars or shape (n,)
    gas_force_n : gas force on each piston towards the crank, shape (n_cylinders, n)
    """
    g = spec.geometry
    theta = crank_angles_rad(spec, shaft_deg)
    kin = _kinematics_by_tdc(spec, theta, g)
    omega = np.asarray(omega_rad_s, dtype=float)
    alpha = np.asarray(alpha_rad_s2, dtype=float)
    m_osc, r = spec.oscillating_mass_kg, g.crank_radius_m
    m_rot = cylinder_rotating_mass_kg(spec)

    steady = alpha.ndim == 0 and alpha == 0.0  # constant speed: the alpha terms vanish and are skipped
    accel = kin.ddu * omega**2 if steady else kin.ddu * omega**2 + kin.du * alpha
    piston_force = gas_force_n - m_osc * accel
    rod_force = piston_force / kin.cos_beta
    cos_theta, sin_theta = kin.cos_theta, kin.sin_theta

    bank = np.deg2rad([c.bank_deg for c in spec.cylinders])[:, None]
    centrifugal = m_rot * r * omega**2
    axial_inertia = m_osc * accel
    if np.any(bank):
        axis_x, axis_y = np.sin(bank), np.cos(bank)
        pin_x = sin_theta * axis_y + cos_theta * axis_x  # sin(theta + bank)
        pin_y = cos_theta * axis_y - sin_theta * axis_x  # cos(theta + bank)
        free_y = axial_inertia * axis_y + centrifugal * pin_y
        free_x = axial_inertia * axis_x + centrifugal * pin_x
    else:  # every cylinder upright (axis (0, 1)): the same terms without the zeros
        pin_x, pin_y = sin_theta, cos_theta
        free_y = axial_inertia + centrifugal * pin_y
        free_x = centrifugal * pin_x
    if not steady:
        tangential_inertia = m_rot * r * alpha
        free_y = free_y + tangential_inertia * pin_x
        free_x = free_x - tangential_inertia * pin_y
    return CylinderForces(
        crank_angle_rad=theta,
        piston_travel_m=kin.u,
        piston_velocity_m_s=kin.du * omega,
        piston_acceleration_m_s2=accel,
        gas_force_n=gas_force_n,
        piston_force_n=piston_force,
        rod_force_n=rod_force,
        side_force_n=piston_force * kin.sin_beta / kin.cos_beta,
        tangential_force_n=piston_force * kin.du / r,
        radial_force_n=rod_force * (kin.cos_beta * cos_theta - kin.sin_beta * sin_theta),
        gas_moment_nm=gas_force_n * kin.du,
        mass_moment_nm=-axial_inertia * kin.du,
        crank_moment_nm=piston_force * kin.du,
        free_force_vertical_n=free_y,
        free_force_horizontal_n=free_x,
        pin_x=pin_x,
        pin_y=pin_y,
    )


def free_moments_nm(spec: Cranktrain, forces: CylinderForces) -> tuple[np.ndarray, np.ndarray]:
    """Free moments from the cylinders' axial positions z (origin at z = 0, on the flywheel side).

    Returns ``(about_transverse, about_vertical)``: sum of z times the vertical free force
    (pitching) and sum of z times the horizontal free force (yawing), each shape (n,).
    """
    z = np.array([c.axial_position_m for c in spec.cylinders])[:, None]
    return (z * forces.free_force_vertical_n).sum(axis=0), (z * forces.free_force_horizontal_n).sum(axis=0)


def total_series(spec: Cranktrain, forces: CylinderForces) -> dict[str, np.ndarray]:
    """The engine totals of the result contract: free forces, torque, gas torque and free moments."""
    transverse, vertical_axis = free_moments_nm(spec, forces)
    return {
        "free_force_vertical_n": forces.free_force_vertical_n.sum(axis=0),
        "free_force_horizontal_n": forces.free_force_horizontal_n.sum(axis=0),
        "torque_nm": forces.crank_moment_nm.sum(axis=0),
        "gas_torque_nm": forces.gas_moment_nm.sum(axis=0),
        "free_moment_transverse_nm": transverse,
        "free_moment_vertical_nm": vertical_axis,
    }
