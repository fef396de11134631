"""Models shared by the multibody tests (built from the public API only)."""

import math

from engines.mbs import (
    GROUND,
    DistanceConstraint,
    FixedJoint,
    MultibodySystem,
    PrismaticJoint,
    RevoluteJoint,
    RigidBody,
    RotationalSpringDamper,
)

# Thesis 5.1 single-cylinder slider-crank (Table 4, no flywheel)
CRANK_INERTIA = 0.006  # kg m^2, about the crank pivot
PISTON_MASS = 0.5  # kg
CRANK_RADIUS = 0.045  # m
ROD_LENGTH = 0.150  # m
RPM = 4000.0  # nominal speed


def slider_crank(omega0, inertia=CRANK_INERTIA, mass=PISTON_MASS, r=CRANK_RADIUS, l=ROD_LENGTH):
    """Block fixed to ground, crank on a revolute joint, massless rod, piston on a prismatic joint.

    Vertical cylinder, piston above the crank, started at TDC (crank pin straight up); the crank
    turns counter-clockwise, so its angle theta is the crank angle phi from TDC.
    """
    s = MultibodySystem()
    s.add_body(RigidBody("block", mass=10.0, inertia=1.0))
    s.add_body(RigidBody("crank", mass=0.0, inertia=inertia, omega=omega0))
    s.add_body(RigidBody("piston", mass=mass, inertia=0.0, y=r + l))
    s.add_joint(FixedJoint("mount", body_i="block", body_j=GROUND))
    s.add_joint(RevoluteJoint("bearing", body_i="crank", body_j="block"))
    s.add_joint(DistanceConstraint("rod", body_i="crank", body_j="piston", point_i=(0.0, r), length=l))
    s.add_joint(PrismaticJoint("liner", body_i="block", body_j="piston", axis=(0.0, 1.0)))
    return s


def two_inertias(j1=1.006, j2=0.006, stiffness=400000.0, omega2=1.0):
    """Two rotors on revolute joints to ground coupled by a rotational spring, zero momentum."""
    s = MultibodySystem()
    s.add_body(RigidBody("rotor1", mass=1.0, inertia=j1, omega=-j2 / j1 * omega2))
    s.add_body(RigidBody("rotor2", mass=1.0, inertia=j2, x=1.0, omega=omega2))
    s.add_joint(RevoluteJoint("pivot1", body_i="rotor1", body_j=GROUND))
    s.add_joint(RevoluteJoint("pivot2", body_i="rotor2", body_j=GROUND, point_j=(1.0, 0.0)))
    s.add_force(RotationalSpringDamper("shaft", body_i="rotor1", body_j="rotor2", stiffness=stiffness))
    return s


def pendulum(theta0, length=1.0, mass=1.0, gravity=9.81):
    """Slender rod pinned at one end, released at rest theta0 [rad] from the downward vertical."""
    s = MultibodySystem(gravity=(0.0, -gravity))
    angle = -math.pi / 2 + theta0  # body x axis along the rod, from the pivot to the free end
    half = 0.5 * length
    s.add_body(
        RigidBody(
            "rod", mass=mass, inertia=mass * length**2 / 12.0,
            x=half * math.cos(angle), y=half * math.sin(angle), theta=angle,
        )
    )
    s.add_joint(RevoluteJoint("pivot", body_i="rod", body_j=GROUND, point_i=(-half, 0.0)))
    return s


FOUR_BAR = {"ground": 0.4, "crank": 0.1, "coupler": 0.35, "rocker": 0.3}  # link lengths [m]


def four_bar(crank_angle=1.0471975511965976, crank_speed=0.0, gravity=9.81):
    """Crank-rocker (Grashof) four-bar: pivots A = (0, 0), D = (0.4, 0), crank at 60 degrees.

    Rods with the CoM at mid-length.

    Every link has its body x axis along the rod; joints named A (crank-ground), B (crank-coupler),
    C (coupler-rocker), D (rocker-ground).
    """
    a, b, c, d = FOUR_BAR["crank"], FOUR_BAR["coupler"], FOUR_BAR["rocker"], FOUR_BAR["ground"]
    bx, by = a * math.cos(crank_angle), a * math.sin(crank_angle)
    # C: intersection of circles |C - B| = b and |C - D| = c, the upper branch
    ex, ey = d - bx, -by
    dist = math.hypot(ex, ey)
    along = (b * b - c * c + dist * dist) / (2 * dist)
    h = math.sqrt(b * b - along * along)
    cx = bx + along * ex / dist - h * ey / dist
    cy = by + along * ey / dist + h * ex / dist
    if cy < 0:
        cx = bx + along * ex / dist + h * ey / dist
        cy = by + along * ey / dist - h * ex / dist
    s = MultibodySystem(gravity=(0.0, -gravity))
    masses = {"crank": 1.0, "coupler": 2.0, "rocker": 1.5}
    ends = {"crank": ((0.0, 0.0), (bx, by)), "coupler": ((bx, by), (cx, cy)), "rocker": ((d, 0.0), (cx, cy))}
    for name, ((x0, y0), (x1, y1)) in ends.items():
        length = math.hypot(x1 - x0, y1 - y0)
        s.add_body(
            RigidBody(
                name, mass=masses[name], inertia=masses[name] * length**2 / 12.0,
                x=0.5 * (x0 + x1), y=0.5 * (y0 + y1), theta=math.atan2(y1 - y0, x1 - x0),
                omega=crank_speed if name == "crank" else 0.0,
                vx=-0.5 * crank_speed * by if name == "crank" else 0.0,
                vy=0.5 * crank_speed * bx if name == "crank" else 0.0,
            )
        )
    half = {k: 0.5 * FOUR_BAR[k] for k in ("crank", "coupler", "rocker")}
    s.add_joint(RevoluteJoint("A", body_i="crank", body_j=GROUND, point_i=(-half["crank"], 0.0)))
    s.add_joint(RevoluteJoint("B", body_i="crank", body_j="coupler", point_i=(half["crank"], 0.0),
                              point_j=(-half["coupler"], 0.0)))
    s.add_joint(RevoluteJoint("C", body_i="coupler", body_j="rocker", point_i=(half["coupler"], 0.0),
                              point_j=(half["rocker"], 0.0)))
    s.add_joint(RevoluteJoint("D", body_i="rocker", body_j=GROUND, point_i=(-half["rocker"], 0.0),
                              point_j=(d, 0.0)))
    return s
