"""Model container and automatic assembly of ``M q'' + G^T lambda = f(q, q', t)``, ``g(q, t) = 0``.

``MultibodySystem`` collects bodies, joints and force elements by name. ``assemble()`` turns it
into an ``Assembly``: flat integer/float tables (one row per element) that both integrator
paths read, plus the numpy-path evaluation of residuals and derivatives:

- ``mass`` (n,): the mass matrix is constant and diagonal (m, m, J per body, CoM coordinates);
- ``constraints(q, t, lam, v)``: ``g (m,)``, ``G (m, n)``, ``g_t (m,)``, ``d(G^T lam)/dq (n, n)``
  and the convective term ``(dG/dq v) v (m,)`` of the acceleration constraint;
- ``forces(q, v, t)``: ``f (n,)`` with gravity, ``df/dq (n, n)``, ``df/dv (n, n)``.

Magnitude laws with data of their own (``forces.Fourier``) get an integer row in ``f_lidx``
(reference coordinate, first entry and length of their coefficients in the flat side table
``f_ldata``), so a series of any length fits beside the fixed-width parameter rows.

Coordinates: body k (0-based, in the order added) owns ``q[3k:3k+3] = (x, y, theta)``.
Constraint equations are numbered in the order the joints were added.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .bodies import RigidBody
from .constants import (
    CONSTRAINT_EQUATIONS,
    CONSTRAINT_PARAMETERS,
    COORDINATES_PER_BODY,
    FORCE_PARAMETERS,
    GROUND,
    LAW_FOURIER,
    LAW_INDEX_COLUMNS,
    STRUCTURE_AUTO,
    STRUCTURES,
)
from .forces import FORCE_TYPES
from .joints import JOINT_TYPES, DistanceConstraint
from .kernels import constraint_kernel, force_kernel, fourier_law
from .structure import Layout, choose_layout

COORDINATE_NAMES = ("x", "y", "theta")  # Order of a body's coordinates.
TOPOLOGY_TABLES = ("c_type", "c_idx", "c_row", "c_neq", "f_type", "f_law", "f_idx", "f_lidx")  # The
# tables that fix the pattern of the iteration matrix (variants of one model share them).


class MultibodySystem:
    """A planar multibody model: bodies, joints and force elements, referenced by name.

    Parameters
    ----------
    gravity : (2,) float
        Gravitational acceleration [m/s^2] applied to every body, e.g. ``(0, -9.81)``.
    """

    def __init__(self, gravity=(0.0, 0.0)):
        gx, gy = (float(g) for g in gravity)
        if not (np.isfinite(gx) and np.isfinite(gy)):
            raise ValueError(f"gravity must be finite, got {gravity!r}")
        self.gravity = (gx, gy)
        self.bodies: dict[str, RigidBody] = {}
        self.joints: dict = {}
        self.forces: dict = {}

    def add_body(self, body: RigidBody) -> str:
        """Add a body; return its name."""
        if not isinstance(body, RigidBody):
            raise ValueError(f"body must be a RigidBody, got {type(body).__name__}")
        if body.name in self.bodies:
            raise ValueError(f"body name {body.name!r} is used twice")
        self.bodies[body.name] = body
        return body.name

    def add_joint(self, joint) -> str:
        """Add a joint (``joints.py``); return its name."""
        if not isinstance(joint, JOINT_TYPES):
            raise ValueError(f"joint must be one of {[t.__name__ for t in JOINT_TYPES]}, got {joint!r}")
        if joint.name in self.joints:
            raise ValueError(f"joint name {joint.name!r} is used twice")
        self._check_bodies(joint.name, (joint.body_i, joint.body_j))
        self.joints[joint.name] = joint
        return joint.name

    def add_force(self, force) -> str:
        """Add a force element (``forces.py``); return its name."""
        if not isinstance(force, FORCE_TYPES):
            raise ValueError(f"force must be one of {[t.__name__ for t in FORCE_TYPES]}, got {force!r}")
        if force.name in self.forces:
            raise ValueError(f"force name {force.name!r} is used twice")
        self._check_bodies(force.name, force.bodies)
        if force.reference_body is not None:
            self._check_bodies(force.name, (force.reference_body,))
        self.forces[force.name] = force
        return force.name

    def _check_bodies(self, element, names):
        for name in names:
            if name != GROUND and name not in self.bodies:
                raise ValueError(f"element {element!r} refers to unknown body {name!r}")

    def coordinate_index(self, body: str, coordinate: str = "theta") -> int:
        """Index into q of a body's coordinate ``'x'``, ``'y'`` or ``'theta'``."""
        names = list(self.bodies)
        if body not in self.bodies:
            raise ValueError(f"body {body!r} is not in the system")
        if coordinate not in COORDINATE_NAMES:
            raise ValueError(f"coordinate must be one of {COORDINATE_NAMES}, got {coordinate!r}")
        return COORDINATES_PER_BODY * names.index(body) + COORDINATE_NAMES.index(coordinate)

    def assemble(self, structure: str = STRUCTURE_AUTO) -> Assembly:
        """Build the element tables (defaults resolved from the initial poses); ``structure`` picks the
        factorization of the iteration matrix (``constants.STRUCTURES``, ``structure.choose_layout``)."""
        if not self.bodies:
            raise ValueError("the system has no bodies")
        if structure not in STRUCTURES:
            raise ValueError(f"structure must be one of {STRUCTURES}, got {structure!r}")
        return Assembly.from_system(self, structure)


def _pose(system, name):
    return (0.0, 0.0, 0.0) if name == GROUND else system.bodies[name].pose


@dataclass
class Assembly:
    """Flat tables of one model; see the module docstring. Shapes: n coordinates, m equations."""

    body_names: tuple
    joint_names: tuple
    force_names: tuple
    mass: np.ndarray  # (n,) diagonal of M [kg, kg, kg m^2]
    gravity_force: np.ndarray  # (n,) m g on x, y of each body [N]
    q0: np.ndarray  # (n,) initial coordinates
    v0: np.ndarray  # (n,) initial velocities
    c_type: np.ndarray  # (J,) constraint kernel code
    c_idx: np.ndarray  # (J, 6) global coordinate of each local one, n for ground
    c_row: np.ndarray  # (J,) first equation of the element
    c_neq: np.ndarray  # (J,) number of equations
    c_par: np.ndarray  # (J, CONSTRAINT_PARAMETERS)
    c_frame: np.ndarray  # (J,) joint-axes angle in body-i axes [rad]; NaN: along the rod
    f_type: np.ndarray  # (F,) force kernel code
    f_law: np.ndarray  # (F,) magnitude law code
    f_idx: np.ndarray  # (F, 6)
    f_par: np.ndarray  # (F, FORCE_PARAMETERS)
    f_lidx: np.ndarray = None  # (F, LAW_INDEX_COLUMNS) reference coordinate (n: none), data start, harmonics
    f_ldata: np.ndarray = None  # (K,) side table of the law data (kernels.fourier_law layout)
    user_functions: tuple = field(default=())  # (F,) callable or None
    coordinate_index: dict = field(default_factory=dict)  # (body, coordinate) -> index
    structure: str = STRUCTURE_AUTO  # requested layout of the iteration matrix (constants.STRUCTURES)
    _layout: Layout | None = field(default=None, repr=False)  # chosen on first use

    @property
    def n(self) -> int:
        return self.mass.shape[0]

    @property
    def m(self) -> int:
        return int(self.c_neq.sum())

    def __post_init__(self):
        if self.f_lidx is None:
            self.f_lidx = np.zeros((self.f_type.shape[0], LAW_INDEX_COLUMNS), dtype=np.int64)
            self.f_lidx[:, 0] = self.mass.shape[0]
        if self.f_ldata is None:
            self.f_ldata = np.zeros(1)

    @property
    def layout(self) -> Layout:
        """Order and factorization of the iteration matrix (``structure.choose_layout``, once)."""
        if self._layout is None:
            self._layout = choose_layout(self, self.structure)
        return self._layout

    def with_structure(self, structure: str) -> Assembly:
        """Copy whose iteration matrix is factorized in the layout ``structure`` (constants.STRUCTURES)."""
        if structure not in STRUCTURES:
            raise ValueError(f"structure must be one of {STRUCTURES}, got {structure!r}")
        return Assembly(**dict(self.__dict__, structure=structure, _layout=None))

    @property
    def has_user_functions(self) -> bool:
        return any(f is not None for f in self.user_functions)

    @classmethod
    def from_system(cls, system: MultibodySystem, structure: str = STRUCTURE_AUTO) -> Assembly:
        names = list(system.bodies)
        n = COORDINATES_PER_BODY * len(names)

        def idx6(bi, bj):
            out = []
            for name in (bi, bj):
                if name == GROUND:
                    out += [n, n, n]
                else:
                    k = COORDINATES_PER_BODY * names.index(name)
                    out += [k, k + 1, k + 2]
            return out

        mass = np.zeros(n)
        grav = np.zeros(n)
        q0 = np.zeros(n)
        v0 = np.zeros(n)
        for k, body in enumerate(system.bodies.values()):
            mass[3 * k : 3 * k + 3] = body.mass, body.mass, body.inertia
            grav[3 * k : 3 * k + 2] = body.mass * system.gravity[0], body.mass * system.gravity[1]
            q0[3 * k : 3 * k + 3] = body.pose
            v0[3 * k : 3 * k + 3] = body.velocity
        c_rows = []
        row = 0
        for joint in system.joints.values():
            ctype, par = joint.kernel(_pose(system, joint.body_i), _pose(system, joint.body_j))
            frame = np.nan if isinstance(joint, DistanceConstraint) else joint.frame_angle()
            neq = CONSTRAINT_EQUATIONS[ctype]
            c_rows.append((ctype, idx6(joint.body_i, joint.body_j), row, neq, par, frame))
            row += neq
        f_rows = []
        law_data = [0.0]  # entry 0 unused: the table is never empty
        for force in system.forces.values():
            bi, bj = force.bodies
            ftype, par = force.kernel(_pose(system, bi), _pose(system, bj))
            lidx = [n, 0, 0]
            if force.law_code() == LAW_FOURIER:
                ref = force.reference_body
                lidx = [COORDINATES_PER_BODY * names.index(ref) + 2, len(law_data), force.law.harmonics]
                law_data += force.law.data()
            f_rows.append((ftype, force.law_code(), idx6(bi, bj), par, force.function, lidx))
        coordinate_index = {
            (name, c): 3 * k + i for k, name in enumerate(names) for i, c in enumerate(COORDINATE_NAMES)
        }
        return cls(
            body_names=tuple(names),
            joint_names=tuple(system.joints),
            force_names=tuple(system.forces),
            mass=mass,
            gravity_force=grav,
            q0=q0,
            v0=v0,
            c_type=np.array([r[0] for r in c_rows], dtype=np.int64),
            c_idx=np.array([r[1] for r in c_rows], dtype=np.int64).reshape(-1, 6),
            c_row=np.array([r[2] for r in c_rows], dtype=np.int64),
            c_neq=np.array([r[3] for r in c_rows], dtype=np.int64),
            c_par=np.array([r[4] for r in c_rows], dtype=float).reshape(-1, CONSTRAINT_PARAMETERS),
            c_frame=np.array([r[5] for r in c_rows], dtype=float),
            f_type=np.array([r[0] for r in f_rows], dtype=np.int64),
            f_law=np.array([r[1] for r in f_rows], dtype=np.int64),
            f_idx=np.array([r[2] for r in f_rows], dtype=np.int64).reshape(-1, 6),
            f_par=np.array([r[3] for r in f_rows], dtype=float).reshape(-1, FORCE_PARAMETERS),
            f_lidx=np.array([r[5] for r in f_rows], dtype=np.int64).reshape(-1, LAW_INDEX_COLUMNS),
            f_ldata=np.array(law_data, dtype=float),
            user_functions=tuple(r[4] for r in f_rows),
            coordinate_index=coordinate_index,
            structure=structure,
        )

    # ---- numpy-path evaluation -------------------------------------------------------------
    def constraints(self, q, t, lam=None, v=None, derivatives=True):
        """Constraint residual and derivatives at ``(q, t)``.

        Returns ``g (m,)``, ``G (m, n)``, ``g_t (m,)``, ``K (n, n) = d(G^T lam)/dq`` (zeros if
        ``lam`` is None) and ``conv (m,) = (dG/dq v) v`` (zeros if ``v`` is None).
        ``derivatives=False`` (a residual alone): ``g`` and ``G`` only, ``g_t`` zeros, no Hessians
        (``lam`` and ``v`` must then be None).
        """
        if not derivatives and (lam is not None or v is not None):
            raise ValueError("constraints(derivatives=False) computes no Hessians: lam and v must be None")
        n, m = self.n, self.m
        qpad = np.append(q, 0.0)
        vpad = None if v is None else np.append(v, 0.0)
        g = np.zeros(m)
        G = np.zeros((m, n + 1))
        gt = np.zeros(m)
        K = np.zeros((n + 1, n + 1))
        conv = np.zeros(m)
        for e in range(self.c_type.shape[0]):
            neq, row, idx = self.c_neq[e], self.c_row[e], self.c_idx[e]
            ge, Ge, gte = np.zeros(neq), np.zeros((neq, 6)), np.zeros(neq)
            He = np.zeros((neq, 6, 6)) if derivatives else None
            constraint_kernel(self.c_type[e], self.c_par[e], qpad[idx], t, ge, Ge, He, gte, derivatives)
            sl = slice(row, row + neq)
            g[sl] = ge
            gt[sl] = gte
            np.add.at(G, (np.arange(row, row + neq)[:, None], idx[None, :]), Ge)
            if lam is not None:
                np.add.at(K, (idx[:, None], idx[None, :]), np.tensordot(lam[sl], He, axes=1))
            if vpad is not None:
                ve = vpad[idx]
                conv[sl] = np.einsum("a,kab,b->k", ve, He, ve)
        return g, G[:, :n], gt, K[:n, :n], conv

    def user_values(self, q, v, t):
        """Values of the user-function force laws, (F,) (0 for other laws)."""
        ext = np.zeros(self.f_type.shape[0])
        for e, function in enumerate(self.user_functions):
            if function is not None:
                ext[e] = float(function(t, q, v))
        return ext

    def law_values(self, q, derivatives=True):
        """Values and reference-angle derivatives of the Fourier laws, two (F,) arrays (0 elsewhere; the
        derivatives all 0 with ``derivatives=False``)."""
        value = np.zeros(self.f_type.shape[0])
        slope = np.zeros(self.f_type.shape[0])
        for e in np.flatnonzero(self.f_law == LAW_FOURIER):
            ref, start, harmonics = self.f_lidx[e]
            value[e], slope[e] = fourier_law(self.f_ldata, start, harmonics, q[ref], derivatives)
        return value, slope

    def forces(self, q, v, t, derivatives=True):
        """Applied generalized forces ``f (n,)`` and their derivatives ``df/dq, df/dv (n, n)``
        (``derivatives=False``: ``f`` alone, the derivatives None)."""
        n = self.n
        qpad = np.append(q, 0.0)
        vpad = np.append(v, 0.0)
        f = np.append(self.gravity_force, 0.0)
        dfdq = np.zeros((n + 1, n + 1)) if derivatives else None
        dfdv = np.zeros((n + 1, n + 1)) if derivatives else None
        ext = self.user_values(q, v, t)
        law_value, law_slope = self.law_values(q, derivatives)
        ext += law_value
        for e in range(self.f_type.shape[0]):
            idx = self.f_idx[e]
            Qe = np.zeros(6)
            Kq, Kv, U = (np.zeros((6, 6)), np.zeros((6, 6)), np.zeros(6)) if derivatives else (None, None, None)
            force_kernel(self.f_type[e], self.f_law[e], self.f_par[e], qpad[idx], vpad[idx], t, ext[e], Qe, Kq, Kv,
                         U, derivatives)
            np.add.at(f, idx, Qe)
            if not derivatives:
                continue
            np.add.at(dfdq, (idx[:, None], idx[None, :]), Kq)
            np.add.at(dfdv, (idx[:, None], idx[None, :]), Kv)
            if law_slope[e] != 0.0:
                np.add.at(dfdq, (idx, self.f_lidx[e, 0]), U * law_slope[e])
        if not derivatives:
            return f[:n], None, None
        return f[:n], dfdq[:n, :n], dfdv[:n, :n]

    def with_parameters(self, **arrays) -> Assembly:
        """Copy with some tables replaced (``mass``, ``c_par``, ``f_par``, ``f_ldata``, ``q0``, ``v0`` ...)."""
        values = dict(self.__dict__)
        for key, value in arrays.items():
            if key not in values:
                raise ValueError(f"unknown table {key!r}")
            old = values[key]
            new = np.asarray(value, dtype=old.dtype) if isinstance(old, np.ndarray) else value
            if isinstance(old, np.ndarray) and new.shape != old.shape:
                raise ValueError(f"{key} must have shape {old.shape}, got {new.shape}")
            values[key] = new
            if key in TOPOLOGY_TABLES:
                values["_layout"] = None
        return Assembly(**values)
