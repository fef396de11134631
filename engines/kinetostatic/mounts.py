"""Engine-block reactions at the mounts (kinetostatic, constant crank speed).

Rule: the block is rigid; the mounts (``Cranktrain.mounts``) are equally stiff point supports carrying
vertical and lateral forces (none along the shaft). The block's load is what the moving parts hand it:

- the free forces ``F_y`` (vertical), ``F_x`` (lateral) and free moments ``M_pitch = sum z F_y``,
  ``M_yaw = sum z F_x`` of the result (counterweights and balance shafts included);
- the roll moment about the crank axis, in the direction of rotation: the reaction of the crank's
  driving torque, ``-torque_nm`` (the load acts on the output shaft, not on the block), plus the moment
  of the inertia forces that do not act through the crank axis: the piston's on its pin-offset line
  (``-e sum m_osc x''``) and the balance shafts' beside the axis (``-sum x_b F_y``).

A mount's force is what the block hands it (up, and towards +x). The forces ``f = (V_1..V_N, H_1..H_N)``
meet the five equilibrium equations ``A f = b`` (``sum V = F_y``, ``sum H = F_x``, ``sum z V = M_pitch``,
``sum z H = M_yaw``, ``sum (y H - x V) = R``). Of the solutions the code takes the one of least norm,
``f = A^+ b``; for equally stiff supports of a rigid block this is the elastic solution (deflections
``A^T u`` of a block displacement u, forces ``k A^T u``), and it is the only one when the equations are
statically determinate. Frame: :mod:`engines.kinetostatic.forces` (x horizontal, y vertical, z axial).
"""

import numpy as np

from engines.description.cranktrain import Cranktrain
from engines.kinetostatic.forces import CylinderForces

MOUNT_RULE = ("rigid block on equally stiff point mounts carrying vertical and lateral forces; the block's load is"
              " the free forces, the free moments (pitch, yaw) and the roll moment -torque_nm (plus the pin-offset"
              " and balance-shaft inertia moments about the crank axis); mount forces: the minimum-norm solution of"
              " the five equilibrium equations (exact when statically determinate); a mount's force is what the"
              " block hands it")


def mount_names(spec: Cranktrain) -> list[str]:
    """The mounts' names; a blank one is ``mount i`` (1-based)."""
    return [m.name or f"mount {i}" for i, m in enumerate(spec.mounts, start=1)]


def equilibrium_matrix(spec: Cranktrain) -> np.ndarray:
    """``A``, shape (5, 2 N): rows force y, force x, pitch ``sum z V``, yaw ``sum z H``, roll ``sum (y H - x V)``
    of the mount forces ``(V_1..V_N, H_1..H_N)``."""
    x = np.array([m.lateral_position_m for m in spec.mounts])
    y = np.array([m.vertical_position_m for m in spec.mounts])
    z = np.array([m.axial_position_m for m in spec.mounts])
    zero, one = np.zeros_like(x), np.ones_like(x)
    return np.array([np.concatenate(row) for row in ((one, zero), (zero, one), (z, zero), (zero, z), (-x, y))])


def roll_moment_nm(spec: Cranktrain, forces: CylinderForces, series: dict) -> np.ndarray:
    """The block's roll load about the crank axis in the direction of rotation, shape (n,)."""
    roll = -np.asarray(series["torque_nm"], dtype=float)
    e = spec.geometry.pin_offset_m
    if e:
        roll = roll - e * spec.oscillating_mass_kg * forces.piston_acceleration_m_s2.sum(axis=0)
    if "balance_shaft_roll_moment_nm" in series:
        roll = roll - series["balance_shaft_roll_moment_nm"]
    return roll


def mount_forces(spec: Cranktrain, forces: CylinderForces, series: dict) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(vertical, lateral, roll)``: every mount's forces, shape (N, n) each, and the roll load (n,)."""
    roll = roll_moment_nm(spec, forces, series)
    loads = np.array([series["free_force_vertical_n"], series["free_force_horizontal_n"],
                      series["free_moment_transverse_nm"], series["free_moment_vertical_nm"], roll])
    f = np.linalg.pinv(equilibrium_matrix(spec)) @ loads
    n = len(spec.mounts)
    return f[:n], f[n:], roll


def mount_results(spec: Cranktrain, forces: CylinderForces, series: dict) -> tuple[dict, dict]:
    """The result contract's ``(series, scalars)`` of the mounts; empty without mounts."""
    if not spec.mounts:
        return {}, {}
    vertical, lateral, roll = mount_forces(spec, forces, series)
    out_series = {"mount_force_vertical_n": list(vertical), "mount_force_lateral_n": list(lateral),
                  "mount_roll_moment_nm": roll}
    scalars = {
        "mount_names": mount_names(spec),
        "mount_rule": MOUNT_RULE,
        "mount_force_vertical_mean_n": vertical.mean(axis=1).tolist(),
        "mount_force_vertical_amplitude_n": (0.5 * np.ptp(vertical, axis=1)).tolist(),
        "mount_force_lateral_mean_n": lateral.mean(axis=1).tolist(),
        "mount_force_lateral_amplitude_n": (0.5 * np.ptp(lateral, axis=1)).tolist(),
        "mount_force_max_n": np.sqrt((vertical**2 + lateral**2).max(axis=1)).tolist(),
    }
    return out_series, scalars
