"""The equivalent torsional model of a whole drivetrain, built from a description: the tree of inertias of
:class:`~engines.torsion.chain.TorsionModel`.

Main line, load side first (every element present only when the description has it)::

    load (driveline) - flywheel secondary (DMF) - flywheel (primary) - crank 1 ... crank n - free_end[0] ...

one crank per throw (``Cranktrain.cranks``: without ``throws`` one per cylinder), then one branch inertia per
damper ring, joined to the element it is ``attached_to``: a viscous damper by
its damping only (its section has no stiffness), a tuned one by stiffness and damping. A flywheel without
its own shaft stiffness is lumped onto crank 1 (a damper attached to it sits on crank 1). The load moment
acts on the driveline inertia, else on the secondary mass, else on a flywheel with its own shaft, else on crank 1
(the thesis' chain, whose flywheel is lumped onto crank 1).

Shared crank pins (V, W, boxer): a throw's inertia is its own (``crank_inertias_kgm2``) plus the slider-crank
inertia of every cylinder on it (the crank's unbalanced mass once, each rod's big-end share and each oscillating
mass: :func:`throw_slider_inertias_kgm2`) plus its counterweights (``m e r``); the cylinders' crank moments are
summed onto their throw (:func:`throw_moments`). Balance shafts are geared rigidly to crank 1 (the flywheel
end, as in the multibody model) and add ``speed_ratio^2 inertia_kgm2`` to it.

Loss factors (``crankshaft.loss_factor``, ``free_end[].loss_factor``) are hysteretic damping, exact at every
harmonic: the section's stiffness becomes ``k (1 + i eta)``, i.e. ``c = eta k / (n Omega)``.

The dual-mass flywheel's arc spring (:mod:`engines.core.dual_mass`) is linearised at the operating point of
the nominal speed: the mean moment the spring carries there (the load balancing the mean gas moment) sets
the mean twist, and the stage's stiffness at that twist is the section's stiffness; friction and stops are
left out. The model says so in ``notes`` (a warning of every frequency-domain result).
"""

import math

import numpy as np

from engines.core import dual_mass, loads
from engines.description.constants import INERTIA_MODELS
from engines.description.cranktrain import Cranktrain
from engines.description.drivetrain import crank_inertias_kgm2, flywheel_name, geared_inertia_kgm2
from engines.description.layout import counterweight_inertias_kgm2
from engines.kinetostatic.kinematics import slider_crank
from engines.torsion.chain import MEAN_INERTIA_POINTS, TorsionModel

RING = "ring"  # Kind of a branch element (a damper ring).


def slider_crank_inertia_kgm2(spec: Cranktrain, inertia_model: str = "frahme") -> float:
    """The inertia the slider-crank adds to every crank [kg m^2] for ``inertia_model`` (see
    :mod:`engines.torsion.chain`): ``r^2 (m_rot + m_osc / 2)`` (frahme), the exact mean, or 0 (crank_only)."""
    if inertia_model not in INERTIA_MODELS:
        raise ValueError(f"inertia_model must be one of {INERTIA_MODELS}, got {inertia_model!r}")
    g = spec.geometry
    r = g.crank_radius_m
    if inertia_model == "crank_only":
        return 0.0
    if inertia_model == "frahme":
        return r * r * (spec.rotating_mass_kg + 0.5 * spec.oscillating_mass_kg)
    theta = np.arange(MEAN_INERTIA_POINTS) * (2.0 * np.pi / MEAN_INERTIA_POINTS)
    du = slider_crank(theta, r, g.rod_length_m, g.pin_offset_m).du
    return r * r * spec.rotating_mass_kg + spec.oscillating_mass_kg * float(np.mean(du * du))


def throw_slider_inertias_kgm2(spec: Cranktrain, inertia_model: str = "frahme") -> np.ndarray:
    """The slider-crank inertia on every throw [kg m^2], (n_cranks,): :func:`slider_crank_inertia_kgm2` (one
    cylinder with the crank's unbalanced mass) plus, per further cylinder on the throw, its rod's big-end share
    and its oscillating mass (``r^2 (m_rod,rot + m_osc / 2)`` for frahme)."""
    base = slider_crank_inertia_kgm2(spec, inertia_model)
    count = np.array([len(c.cylinders) for c in spec.cranks], dtype=float)
    if inertia_model == "crank_only" or not np.any(count > 1.0):
        return np.full(count.size, base)
    r = spec.geometry.crank_radius_m
    crank_part = r * r * spec.masses.crank_rotating_kg
    return base + (count - 1.0) * (base - crank_part)


def is_one_throw_per_cylinder(spec: Cranktrain) -> bool:
    """True when cylinder k runs on throw k alone (every description without ``throws``)."""
    return all(c.cylinders == (j,) for j, c in enumerate(spec.cranks))


def throw_moments(spec: Cranktrain, per_cylinder: np.ndarray, axis: int = -2) -> np.ndarray:
    """Per-cylinder moments (cylinders along ``axis``) summed onto their throws (the same array when every
    cylinder has its own throw k = cylinder k)."""
    if is_one_throw_per_cylinder(spec):
        return per_cylinder
    x = np.moveaxis(np.asarray(per_cylinder), axis, 0)
    return np.moveaxis(np.stack([x[list(c.cylinders)].sum(axis=0) for c in spec.cranks]), 0, axis)


def dual_mass_operating_point(spec: Cranktrain) -> dict | None:
    """The linearisation of the dual-mass flywheel at the nominal speed, or None without one.

    ``{"speed_rpm", "mean_moment_nm", "mean_twist_deg", "stiffness_nm_per_rad", "stage_twist_deg": [lo, hi],
    "friction_nm"}``: the spring carries the load moment (the mean gas moment of all cylinders when the load
    balances it), which sets the mean twist; the stage's slope there is the linear stiffness, valid while the
    twist stays within ``stage_twist_deg``.
    """
    dmf = spec.flywheel.dual_mass
    if dmf is None:
        return None
    from engines.gas.pressure import mean_gas_moment_nm  # noqa: PLC0415 (the gas model is needed only here)

    total = float(mean_gas_moment_nm(spec).sum())
    moment = float(loads.mean_moment_nm(spec.load, total, spec.speed_rpm)) if spec.load.kind != "none" else 0.0
    twist = dual_mass.twist_at_moment_rad(dmf, moment)
    lo, hi = dual_mass.stage_interval_rad(dmf, twist)
    return {"speed_rpm": spec.speed_rpm, "mean_moment_nm": moment, "mean_twist_deg": math.degrees(twist),
            "stiffness_nm_per_rad": dual_mass.tangent_stiffness_nm_per_rad(dmf, twist),
            "stage_twist_deg": [math.degrees(lo), math.degrees(hi)], "friction_nm": dmf.friction_nm}


def equivalent_model(spec: Cranktrain, inertia_model: str = "frahme") -> TorsionModel:
    """The equivalent torsional model of the whole drivetrain (module docstring).

    A load of kind ``damping`` (``M_L = b w``) is linearised about the nominal speed: its mean ``b w`` is a
    constant load, its fluctuating part an absolute damper ``b`` on the load inertia.
    """
    n_crank = spec.n_cranks
    shaft = spec.crankshaft
    fw, load = spec.flywheel, spec.load
    names, inertia, absolute = [], [], []
    sections = []  # (stiffness, damping, loss factor) from the previous main-line element

    def element(name, j, d=0.0, section=None):
        if section is not None:
            sections.append(section)
        names.append(name)
        inertia.append(float(j))
        absolute.append(float(d))
        return len(names) - 1

    link = None
    if load.inertia_kgm2 is not None:
        element("load", load.inertia_kgm2)
        link = (load.stiffness_nm_per_rad, load.damping_nms_per_rad or 0.0, 0.0)
    notes = []
    if fw.dual_mass is not None:
        element("flywheel secondary", fw.dual_mass.secondary_inertia_kgm2, section=link)
        point = dual_mass_operating_point(spec)
        link = (point["stiffness_nm_per_rad"], fw.dual_mass.damping_nms_per_rad, 0.0)
        lo, hi = point["stage_twist_deg"]
        notes.append(f"the dual-mass flywheel is linearised at the operating point of {point['speed_rpm']:g} rpm:"
                     f" mean moment {point['mean_moment_nm']:.4g} Nm, mean twist {point['mean_twist_deg']:.3g} deg,"
                     f" stiffness {point['stiffness_nm_per_rad']:.4g} Nm/rad (valid while the twist stays within"
                     f" {lo:.3g}..{hi:.3g} deg); its friction ({fw.dual_mass.friction_nm:g} Nm) and end stops are"
                     " left out (the multibody model carries them)")
    flywheel_dof = None
    if fw.stiffness_nm_per_rad is not None:
        flywheel_dof = element(flywheel_name(spec), fw.inertia_kgm2, section=link)
        link = (fw.stiffness_nm_per_rad, 0.0, fw.loss_factor)
    crank_j = np.array(crank_inertias_kgm2(spec)) + throw_slider_inertias_kgm2(spec, inertia_model)
    if spec.balancing.counterweights:
        crank_j += counterweight_inertias_kgm2(spec.balancing, n_crank, spec.geometry.crank_radius_m)
    if flywheel_dof is None:
        crank_j[0] += fw.inertia_kgm2
    if spec.balancing.balance_shafts:
        crank_j[0] += geared_inertia_kgm2(spec)
    crank_dof = []
    for k in range(n_crank):
        if k:
            link = (shaft.stiffness_nm_per_rad[k - 1], shaft.relative_damping_nms_per_rad[k - 1],
                    shaft.loss_factor[k - 1])
        crank_dof.append(element(f"crank {k + 1}", crank_j[k], shaft.absolute_damping_nms_per_rad[k], link))
    dof_of = {name: i for i, name in enumerate(names)}
    for disk in spec.free_end:
        dof_of[disk.name] = element(disk.name, disk.inertia_kgm2, disk.absolute_damping_nms_per_rad,
                                    (disk.stiffness_nm_per_rad, disk.relative_damping_nms_per_rad, disk.loss_factor))
    dof_of["flywheel"] = crank_dof[0] if flywheel_dof is None else flywheel_dof
    ends = [(i, i + 1) for i in range(len(names) - 1)]
    n_main = len(names)
    for damper in spec.dampers:
        hub = dof_of[damper.attached_to]
        sections.append((damper.stiffness_nm_per_rad or 0.0, damper.damping_nms_per_rad, 0.0))
        ends.append((hub, element(damper.name, damper.ring_inertia_kgm2)))
    # the load end of the main line: the driveline, the secondary, a flywheel on its own shaft; else crank 1
    load_dof = 0 if (load.inertia_kgm2 is not None or fw.dual_mass is not None or flywheel_dof is not None) \
        else crank_dof[0]
    absolute[load_dof] += loads.damping_nms_per_rad(load)
    table = np.array(sections, dtype=float).reshape(-1, 3)
    crank_sections = np.arange(crank_dof[0], crank_dof[0] + n_crank - 1)
    return TorsionModel(
        inertia_kgm2=np.array(inertia), stiffness_nm_per_rad=table[:, 0].copy(),
        relative_damping_nms_per_rad=table[:, 1].copy(), absolute_damping_nms_per_rad=np.array(absolute),
        crank_dof=np.array(crank_dof), crank_sections=crank_sections, flywheel_dof=flywheel_dof,
        load_dof=load_dof, names=tuple(names), loss_factor=table[:, 2].copy(),
        section_ends=np.array(ends, dtype=int).reshape(-1, 2), notes=tuple(notes), n_main=n_main)
