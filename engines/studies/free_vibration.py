"""Study (d) of the thesis (5.4.10, Figure 51): the period error of generalized-alpha on a free torsional vibration.

The computed vibration's period and decay come from the oscillatory eigenvalue of the step map, fitted to the
samples (Prony); :func:`engines.cranktrain_mbs.accuracy.discrete_mode` gives the same numbers in closed form.
"""

import math

import numpy as np

from engines.core.units import revolution_s
from engines.cranktrain_mbs.accuracy import discrete_mode

THESIS_PERIOD_ERROR = {180: 0.05, 400: 0.02}  # Thesis 5.4.10: about 5 % at 180 steps/rev, 2 % at 400


def free_vibration_period(steps_per_rev: int, rho_inf: float = 0.9, speed_rpm: float = 4000.0,
                          inertias=(1.006, 0.006), stiffness: float = 400000.0, periods: int = 12) -> dict:
    """(d) Two inertias on a torsional spring (the two-cylinder engine's shaft, thesis Figure 40) vibrating freely,
    integrated by generalized-alpha with the step of ``steps_per_rev`` at ``speed_rpm``: the period and the
    amplitude decay per period of the computed vibration (:func:`_oscillatory_root`) against the exact period,
    next to the closed form (:func:`engines.cranktrain_mbs.accuracy.discrete_mode`)."""
    from engines.mbs import GROUND, MultibodySystem, RevoluteJoint, RigidBody, RotationalSpringDamper, simulate

    j1, j2 = inertias
    omega_n = math.sqrt(stiffness * (1.0 / j1 + 1.0 / j2))
    exact = 2.0 * math.pi / omega_n
    rate = 1.0  # rad/s relative speed at t = 0, zero net momentum
    s = MultibodySystem()
    s.add_body(RigidBody("crank1", mass=1.0, inertia=j1, omega=-rate * j2 / (j1 + j2)))
    s.add_body(RigidBody("crank2", mass=1.0, inertia=j2, omega=rate * j1 / (j1 + j2)))
    s.add_joint(RevoluteJoint("bearing1", body_i="crank1", body_j=GROUND))
    s.add_joint(RevoluteJoint("bearing2", body_i="crank2", body_j=GROUND))
    s.add_force(RotationalSpringDamper("section1", body_i="crank1", body_j="crank2", stiffness=stiffness))
    step = revolution_s(speed_rpm) / steps_per_rev
    steps = math.ceil(periods * exact / step)  # whole steps: the step is exactly the one of steps_per_rev
    sim = simulate(s, steps * step, step, rho_inf=rho_inf, path="numpy")
    if not sim.success:
        return {"steps_per_rev": steps_per_rev, "status": "failed", "message": sim.message}
    twist = sim.coordinate("crank2") - sim.coordinate("crank1")
    root = _oscillatory_root(twist)
    theta = math.atan2(root.imag, root.real)  # rad of the vibration per step
    period = 2.0 * math.pi / theta * step
    theory = discrete_mode(omega_n * step, rho_inf)
    return {"steps_per_rev": steps_per_rev, "status": "succeeded", "message": "",
            "steps_per_period": exact / step, "exact_period_ms": exact * 1e3, "period_ms": period * 1e3,
            "period_error": period / exact - 1.0, "amplitude_ratio_per_period": abs(root) ** (2.0 * math.pi / theta),
            "theory_period_error": theory.period_error,
            "theory_amplitude_ratio_per_period": theory.amplitude_ratio_per_period,
            "thesis_period_error": THESIS_PERIOD_ERROR.get(steps_per_rev)}


def _oscillatory_root(samples: np.ndarray) -> complex:
    """The oscillatory eigenvalue of the step map from the samples of one free vibration (Prony, order 3).

    Generalized-alpha maps ``(q, h v, h^2 a)`` linearly from step to step, so the samples obey a three-term
    recurrence whose roots are the map's eigenvalues; a least-squares fit of it gives them to round-off
    (zero crossings interpolated linearly and sampled peaks are biased by the coarse steps of study (d))."""
    x = np.asarray(samples, dtype=float)
    design = np.column_stack([x[2:-1], x[1:-2], x[:-3]])
    c, *_ = np.linalg.lstsq(design, x[3:], rcond=None)
    roots = np.roots([1.0, -c[0], -c[1], -c[2]])
    return complex(roots[np.argmax(roots.imag)])
