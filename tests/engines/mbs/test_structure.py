"""The bordered band factorization of the iteration matrix (issue 19) against the dense one.

Tolerances: positions and the index-1 (recovered) reactions agree to 1e-10 of their amplitude. The
raw index-3 multipliers solve a system whose constraint rows are scaled by 1 / beta' ~ 1e10, so two
correct factorizations (even two dense ones: LAPACK against the compiled loop) differ there by
~1e-8 of the amplitude; they are checked at 1e-7.
"""

import numpy as np
import pytest
from numpy.testing import assert_allclose

from engines.description.cranktrain import Crankshaft, Cylinder
from engines.mbs import GROUND, MultibodySystem, RevoluteJoint, RigidBody, RotationalSpringDamper, banded, simulate
from engines.mbs.batch import simulate_batch
from engines.mbs.generalized_alpha import consistent_initial_state, starting_acceleration
from engines.mbs.structure import Factorization, Layout, SingularSystemError, band_trips, dense_cost, layout_cost
from engines.presets import preset

from .compiled_path import requires_compiled
from .mbs_models import four_bar, pendulum, slider_crank

try:  # the cranktrain package is being restructured; either layout of it will do
    from engines.cranktrain_mbs import MbsOptions, build_model
except ImportError:
    from engines.cranktrain_mbs.assembly import build_model
    from engines.cranktrain_mbs.options import MbsOptions

PATHS = ["numpy", pytest.param("compiled", marks=requires_compiled)]


def _layout(N, nb, kl, ku, seed):
    pos = np.random.default_rng(seed).permutation(N).astype(np.int64)
    return Layout("banded", pos, nb, kl, ku, N - nb)


def _matrix(layout, seed):
    """Random matrix with the pattern the layout allows: band block, dense border; a zero diagonal
    in the band (as the multiplier rows have) so that pivoting is needed."""
    rng = np.random.default_rng(seed)
    N, nb = layout.size, layout.nb
    P = np.zeros((N, N))
    for i in range(N):
        for j in range(N):
            if i >= nb or j >= nb or -layout.kl <= j - i <= layout.ku:
                P[i, j] = rng.normal()
    P[np.arange(0, nb, 3), np.arange(0, nb, 3)] = 0.0
    order = layout.order
    S = np.empty_like(P)
    S[np.ix_(order, order)] = P
    return S


def _kernel_solve(S, layout, b):
    AB, C, D, E = layout.storage()
    pos, lay = layout.pos.copy(), layout.lay()
    for i in range(S.shape[0]):
        for j in range(S.shape[0]):
            if S[i, j] != 0.0:
                banded.add_entry(AB, C, D, E, pos, lay, i, j, S[i, j])
    piv = np.zeros(S.shape[0], dtype=np.int64)
    work = np.zeros(S.shape[0])
    if not banded.bordered_factor(AB, C, D, E, lay, piv, work):
        return None
    x = b.copy()
    banded.bordered_solve(AB, C, D, E, lay, pos, piv, x, work)
    return x


@pytest.mark.parametrize("nb, kl, ku, k", [(20, 3, 2, 4), (15, 1, 4, 0), (0, 0, 0, 9), (12, 11, 11, 3)])
def test_bordered_band_lu_solves_like_numpy(nb, kl, ku, k):
    layout = _layout(nb + k, nb, kl, ku, seed=nb + k)
    S = _matrix(layout, seed=kl)
    b = np.random.default_rng(3).normal(size=S.shape[0])
    exact = np.linalg.solve(S, b)
    scale = np.abs(exact).max()
    assert_allclose(_kernel_solve(S, layout, b), exact, rtol=0, atol=1e-10 * scale)  # compiled path's kernels
    assert_allclose(Factorization(S, layout).solve(b), exact, rtol=0, atol=1e-10 * scale)  # numpy path, LAPACK


def test_singular_band_block_falls_back_to_dense():
    """S regular, its band block not (a zero 1 x 1 block): the kernels report it, the numpy
    factorization falls back to dense (the compiled loop does the same with set_dense)."""
    S = np.array([[0.0, 1.0, 0.0], [1.0, 0.0, 2.0], [0.0, 2.0, 1.0]])
    layout = Layout("banded", np.array([0, 1, 2]), 1, 0, 0, 2)
    assert _kernel_solve(S, layout, np.ones(3)) is None
    fac = Factorization(S, layout)
    assert fac.layout_used == "dense"
    assert_allclose(fac.solve(np.ones(3)), np.linalg.solve(S, np.ones(3)), rtol=1e-14)
    with pytest.raises(SingularSystemError):
        Factorization(np.zeros((3, 3)), layout)


def _cranktrain(name="thesis-4cyl-gas"):
    spec = preset(name)
    return build_model(spec, spec.omega_rad_s, MbsOptions()).system, 60.0 / spec.speed_rpm / 400


def _assert_within_amplitude(x, y, fraction):
    """|x - y| <= fraction * amplitude, per column (amplitudes below 1e-6 of the largest count as that)."""
    amplitude = 0.5 * np.ptp(y, axis=0)
    amplitude = np.maximum(amplitude, max(1e-6 * amplitude.max(), 1e-300))
    worst = (np.abs(x - y) / amplitude).max()
    assert worst <= fraction, f"differs by {worst:.3g} of the amplitude"


def _assert_same_run(a, b, rtol_lam=1e-7):
    assert a.status == b.status == "success"
    assert a.stats == b.stats  # same Newton iterations and refreshes
    _assert_within_amplitude(b.q, a.q, 1e-10)
    _assert_within_amplitude(b.lam, a.lam, rtol_lam)


def _assert_same_reactions(a, b):
    parts = [(getattr(a.reaction(j), c), getattr(b.reaction(j), c))
             for j in a.assembly.joint_names for c in ("fx", "fy", "moment")]
    _assert_within_amplitude(np.array([y for _, y in parts]).T, np.array([x for x, _ in parts]).T, 1e-10)


@pytest.mark.parametrize("path", PATHS)
def test_four_cylinder_cranktrain_banded_equals_dense(path):
    system, h = _cranktrain()
    band = system.assemble(structure="banded")
    layout = band.layout
    assert layout.kind == "banded" and np.all(layout.pos[:3] >= layout.nb)  # the engine block: a border hub
    runs = [simulate(system.assemble(structure=s), 150 * h, h, path=path) for s in ("dense", "banded")]
    _assert_same_run(*runs)
    recovered = [simulate(system.assemble(structure=s), 150 * h, h, path=path, recover_multipliers=True)
                 for s in ("dense", "banded")]
    _assert_same_reactions(*recovered)


def _rotor_web(count=12):
    """Unbalanced rotors on revolute joints to ground, every pair coupled by a torsion spring: no chain."""
    s = MultibodySystem(gravity=(0.0, -9.81))
    for k in range(count):
        omega = float(k % 3)
        s.add_body(RigidBody(f"r{k}", mass=1.0, inertia=0.01 * (k + 1), x=k + 0.1, vy=0.1 * omega, omega=omega))
        s.add_joint(RevoluteJoint(f"p{k}", body_i=f"r{k}", body_j=GROUND, point_i=(-0.1, 0.0), point_j=(float(k), 0.0)))
    for i in range(count):
        for j in range(i + 1, count):
            s.add_force(RotationalSpringDamper(f"k{i}_{j}", body_i=f"r{i}", body_j=f"r{j}", stiffness=50.0,
                                               damping=0.01))
    return s


@pytest.mark.parametrize("path", PATHS)
def test_general_system_picks_dense_and_forced_band_agrees(path):
    for system in (_rotor_web(), four_bar(crank_speed=5.0)):
        assert system.assemble().layout.kind == "dense", system.assemble().layout.note
    system = _rotor_web()
    runs = [simulate(system.assemble(structure=s), 0.2, 1e-3, path=path, recover_multipliers=True)
            for s in ("dense", "banded")]
    _assert_same_run(*runs, rtol_lam=1e-10)
    _assert_same_reactions(*runs)


def test_layout_follows_the_topology():
    system, _ = _cranktrain()
    asm = system.assemble(structure="banded")
    layout = asm.layout
    assert asm.with_parameters(mass=asm.mass * 2.0).layout is layout  # chosen once per topology
    assert asm.with_structure("dense").layout.kind == "dense"
    with pytest.raises(ValueError, match="structure"):
        system.assemble(structure="sparse")


@requires_compiled
def test_batch_runs_in_the_band_layout():
    system, h = _cranktrain()
    base = system.assemble(structure="banded")
    variants = [base.with_parameters(f_par=base.f_par * (1.0 + 0.01 * k)) for k in range(3)]
    batch = simulate_batch(variants, 60 * h, h)
    for asm, res in zip(variants, batch, strict=True):
        single = simulate(asm, 60 * h, h, path="compiled")
        assert res.status == "success"
        assert_allclose(res.q, single.q, rtol=0, atol=1e-14)


def test_band_trips_count_the_kernel_loops():
    # nb = 5, kl = 1, ku = 1: below the diagonal 1 + 1 + 1 + 1 + 0, above min(2, j) = 0 + 1 + 2 + 2 + 2;
    # factorization: min(1, 4 - j) * min(2, 4 - j) = 2 + 2 + 2 + 1 + 0
    assert band_trips(5, 1, 1) == (11, 7)
    assert band_trips(0, 0, 0) == (0, 0)
    assert layout_cost(0, 0, 0, 40) == dense_cost(40)
    assert layout_cost(200, 10, 10, 6) < dense_cost(206) / 2  # a long narrow band


def _inline(cylinders):
    """thesis-4cyl-gas with its cylinders repeated along the shaft (one throw each, 90 mm apart, default sections)."""
    spec = preset("thesis-4cyl-gas")
    phases = [(360.0 + 720.0 * k / cylinders) % 720.0 for k in range(cylinders)]
    return spec.with_changes(cylinders=tuple(Cylinder(tdc_deg=f % 360.0, firing_deg=f, axial_position_m=0.09 * k)
                                             for k, f in enumerate(phases)), crankshaft=Crankshaft())


def test_inline_cranktrains_get_the_band_small_systems_the_dense_lu():
    """The choice of ``choose_layout`` for the sizes bench_mbs_scaling measures (there the band is the faster
    from 4 cylinders on, dense below)."""
    for cylinders in (4, 6, 8, 12, 16):
        spec = _inline(cylinders)
        layout = build_model(spec, spec.omega_rad_s, MbsOptions()).system.assemble().layout
        assert layout.kind == "banded", (cylinders, layout.note)
        assert layout.k <= 0.25 * layout.size and layout.kl + layout.ku <= 30, layout.note
    spec = preset("example-v8-crossplane")  # shared pins
    assert build_model(spec, spec.omega_rad_s, MbsOptions()).system.assemble().layout.kind == "banded"
    spec = preset("thesis-1cyl-gas")
    assert build_model(spec, spec.omega_rad_s, MbsOptions()).system.assemble().layout.kind == "dense"
    for system in (slider_crank(100.0), pendulum(0.3), four_bar(), _rotor_web(), _rotor_web(30)):
        assert system.assemble().layout.kind == "dense", system.assemble().layout.note


def test_consistent_start_in_the_band_layout_equals_dense():
    """The start (projection, index-1 accelerations, the starting acceleration) factorizes in the assembly's
    layout: the band gives the dense LU's numbers to rounding."""
    system, h = _cranktrain()
    dense, band = (system.assemble(structure=s) for s in ("dense", "banded"))
    starts = [consistent_initial_state(asm, 0.0) for asm in (dense, band)]
    for x, y in zip(*starts, strict=True):
        assert_allclose(y, x, rtol=0, atol=1e-12 * np.abs(x).max())
    a0 = [starting_acceleration(asm, 0.0, *start[:3], 0.3 * h)
          for asm, start in zip((dense, band), starts, strict=True)]
    assert_allclose(a0[1], a0[0], rtol=0, atol=1e-12 * np.abs(a0[0]).max())
