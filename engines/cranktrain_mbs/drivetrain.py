"""Drivetrain elements of issue 14 in the cranktrain MBS: which ones it carries.

The multibody model does not carry them yet (free-end disks, damper rings, the dual-mass flywheel with its
piecewise spring, stops and friction, the driveline, per-crank inertias and loss factors): a description
that uses one is refused with a SpecError naming the field, rather than simulated without it. The
frequency-domain, analytic and damper-design models carry them all.
"""

from engines.description.cranktrain import Cranktrain
from engines.description.errors import SpecError

NOT_YET = "is not carried by the multibody model yet (the frequency-domain and analytic models carry it)"


def refuse_unsupported(spec: Cranktrain) -> None:
    """SpecError naming the first drivetrain field of ``spec`` the multibody model cannot carry."""
    checks = (
        ("free_end", bool(spec.free_end)),
        ("dampers", bool(spec.dampers)),
        ("flywheel.dual_mass", spec.flywheel.dual_mass is not None),
        ("load.inertia_kgm2", spec.load.inertia_kgm2 is not None),
        ("crankshaft.crank_inertias_kgm2", spec.crankshaft.crank_inertias_kgm2 is not None),
        ("crankshaft.loss_factor", any(spec.crankshaft.loss_factor)),
        ("flywheel.loss_factor", spec.flywheel.loss_factor != 0.0),
    )
    for field, used in checks:
        if used:
            raise SpecError(field, NOT_YET)
