"""The equivalent torsional chain: literature eigenfrequencies (thesis 5.4.3), damped modes, matrices, solve."""

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from engines.description.cranktrain import Crankshaft, Flywheel, Load
from engines.presets import thesis_2cyl_nogas, thesis_4cyl_gas
from engines.torsion.chain import (
    crank_inertia_kgm2,
    cycle_spectrum,
    equivalent_model,
    modes,
    synthesise,
)

R_M, M_OSC = 0.045, 0.5  # Thesis Table 10: crank throw and piston mass (rod massless).
J_CRANK, J_FLYWHEEL = 0.006, 1.0  # Crank inertia and flywheel inertia (lumped on crank 1).


def two_inertias(stiffness: float, damping: float = 2.0):
    return thesis_2cyl_nogas().with_changes(
        crankshaft=Crankshaft(stiffness_nm_per_rad=(stiffness,), relative_damping_nms_per_rad=(damping,)))


def closed_form_hz(j1: float, j2: float, c: float) -> float:
    """Natural frequency of two inertias on a spring: sqrt(c (1/J1 + 1/J2)) / 2 pi."""
    return math.sqrt(c * (1.0 / j1 + 1.0 / j2)) / (2.0 * math.pi)


@pytest.mark.parametrize(("stiffness", "frahme", "printed_hz"), [
    (400000.0, False, 1303.364),
    (50000.0, False, 460.809),
    (400000.0, True, 1251.941),
    (50000.0, True, 442.628),
])
def test_thesis_5_4_3_two_inertias(stiffness, frahme, printed_hz):
    # Without Frahme the chain is J1 = 1 + 0.006 = 1.006 (flywheel lumped on crank 1) and J2 = 0.006.
    # Frahme (eq. 21) adds r^2 (m_rot + m_osc / 2) = 0.045^2 * 0.25 = 5.0625e-4 kg m^2 to BOTH cranks, since both
    # carry a piston: J1 = 1.00650625, J2 = 0.00650625 give 1251.941 Hz and 442.628 Hz. The thesis (Figure 40)
    # prints 1253.97 Hz for the stiff case: that cannot come from any pair of constant inertias that also gives
    # its soft-shaft value 442.64 Hz (Figure 41), because with the same inertias f scales as sqrt(c), so
    # f(400000) / f(50000) must be sqrt(8): 442.64 * sqrt(8) = 1251.97 Hz, the closed form. 1253.97 is a
    # transcription slip (or read off the period 19.14 deg in the figure, which is rounded), not a model effect.
    extra = R_M**2 * 0.5 * M_OSC if frahme else 0.0
    j1, j2 = J_FLYWHEEL + J_CRANK + extra, J_CRANK + extra
    expected = closed_form_hz(j1, j2, stiffness)
    assert_allclose(expected, printed_hz, rtol=5e-7)  # the printed values carry 7 significant digits
    model = equivalent_model(two_inertias(stiffness), "frahme" if frahme else "crank_only")
    assert_allclose(model.inertia_kgm2, [j1, j2], rtol=1e-15)
    md = modes(model)
    assert_allclose(md.natural_frequencies_hz, [expected], rtol=1e-9)
    assert md.rigid_body_modes == 1
    assert_allclose(md.rigid_body_shape, [1.0, 1.0], rtol=1e-9)


@pytest.mark.parametrize("damping", [2.0, 20.0, 80.0])  # zeta 0.02, 0.2, 0.79
def test_two_inertias_damping_ratio(damping):
    # Relative damping acts on the twist only: J_red theta'' + b theta' + c theta = 0 with J_red = J1 J2 / (J1 + J2),
    # so zeta = b / (2 sqrt(c J_red)) exactly and |lambda| is the undamped natural frequency.
    c = 400000.0
    md = modes(equivalent_model(two_inertias(c, damping), "frahme"))
    j1, j2 = J_FLYWHEEL + J_CRANK + R_M**2 * 0.25, J_CRANK + R_M**2 * 0.25
    j_red = j1 * j2 / (j1 + j2)
    zeta = damping / (2.0 * math.sqrt(c * j_red))
    assert_allclose(md.damping_ratios, [zeta], rtol=1e-9)
    assert_allclose(md.damped_natural_frequencies_hz, md.natural_frequencies_hz, rtol=1e-9)
    assert_allclose(md.damped_frequencies_hz, md.natural_frequencies_hz * math.sqrt(1 - zeta**2), rtol=1e-9)


def test_matrices_of_the_four_cylinder_chain():
    spec = thesis_4cyl_gas()
    model = equivalent_model(spec, "frahme")
    j = 0.006 + R_M**2 * 0.25
    assert_allclose(model.M(), np.diag([0.5 + j, j, j, j]), rtol=1e-15)
    c = 400000.0
    k = c * np.array([[1, -1, 0, 0], [-1, 2, -1, 0], [0, -1, 2, -1], [0, 0, -1, 1]], dtype=float)
    assert_allclose(model.K(), k, rtol=1e-15)
    assert_allclose(model.C(), k * (2.0 / c), rtol=1e-15)
    assert_allclose(model.K() @ np.ones(4), 0.0, atol=1e-9)  # free chain: rigid-body mode


def test_mode_shapes_are_normalised_and_mass_orthogonal():
    model = equivalent_model(thesis_4cyl_gas(), "frahme")
    md = modes(model)
    shapes = md.mode_shapes
    assert_allclose(np.abs(shapes).max(axis=1), 1.0, rtol=1e-12)
    assert_allclose(shapes.max(axis=1), 1.0, rtol=1e-12)  # the largest entry is +1
    gram = shapes @ model.M() @ shapes.T
    assert_allclose(gram - np.diag(gram.diagonal()), 0.0, atol=1e-12 * gram.diagonal().max())
    for f, x in zip(md.natural_frequencies_hz, shapes, strict=True):  # each solves K x = w^2 M x
        assert_allclose(model.K() @ x, (2 * np.pi * f) ** 2 * model.M() @ x, atol=1e-8 * np.abs(model.K() @ x).max())
    assert np.all(np.diff(md.natural_frequencies_hz) > 0)
    assert_allclose(md.rigid_body_shape, 1.0, rtol=1e-9)


def test_exact_mean_inertia_is_the_series_to_order_lambda4():
    spec = thesis_2cyl_nogas()
    lam = spec.geometry.rod_ratio
    series = 0.006 + M_OSC * R_M**2 * (0.5 + lam**2 / 8)
    # The next term of mean(u'^2) / r^2 is O(lam^4) (about 3 lam^4 / 64 here); 0.3^4 * r^2 * m_osc = 8.2e-6 of J.
    assert_allclose(crank_inertia_kgm2(spec, "exact_mean"), series, atol=M_OSC * R_M**2 * lam**4 / 8)
    assert crank_inertia_kgm2(spec, "exact_mean") != pytest.approx(series, abs=1e-12)
    assert crank_inertia_kgm2(spec, "crank_only") == 0.006
    assert crank_inertia_kgm2(spec, "frahme") == pytest.approx(0.006 + R_M**2 * 0.25, rel=1e-15)


def test_separate_flywheel_becomes_its_own_inertia():
    spec = thesis_2cyl_nogas().with_changes(flywheel=Flywheel(inertia_kgm2=1.0, stiffness_nm_per_rad=1e5))
    model = equivalent_model(spec, "crank_only")
    assert model.names == ("flywheel", "crank 1", "crank 2")
    assert_allclose(model.inertia_kgm2, [1.0, 0.006, 0.006])
    assert_allclose(model.stiffness_nm_per_rad, [1e5, 4e5])
    assert list(model.crank_dof) == [1, 2] and list(model.crank_sections) == [1]
    w2 = np.linalg.eigvals(np.linalg.solve(model.M(), model.K())).real
    assert_allclose(modes(model).natural_frequencies_hz, np.sqrt(np.sort(w2)[1:]) / (2 * np.pi), rtol=1e-9)
    # A very stiff flywheel shaft tends to the lumped flywheel.
    stiff = spec.with_changes(flywheel=Flywheel(inertia_kgm2=1.0, stiffness_nm_per_rad=1e12))
    assert_allclose(modes(equivalent_model(stiff, "crank_only")).natural_frequencies_hz[0], 1303.364, rtol=1e-6)


def test_damping_load_is_an_absolute_damper_on_crank_1():
    spec = thesis_2cyl_nogas().with_changes(load=Load(kind="damping", coefficient_nms_per_rad=0.2))
    model = equivalent_model(spec)
    assert_allclose(model.absolute_damping_nms_per_rad, [0.2, 0.0])
    assert_allclose(model.C()[0, 0], 2.2)


def test_batched_solve_equals_dense_solve_also_at_a_zero_pivot():
    model = equivalent_model(thesis_4cyl_gas().with_changes(
        crankshaft=Crankshaft(relative_damping_nms_per_rad=(0.0,))), "frahme")
    # Undamped, w^2 = c / J1 makes the first Thomas pivot zero to rounding: the dense LU takes over for that entry.
    w = np.concatenate([np.linspace(10.0, 2e4, 500), [math.sqrt(4e5 / model.inertia_kgm2[0])]])
    rng = np.random.default_rng(1)
    force = rng.normal(size=(w.size, 4)) + 1j * rng.normal(size=(w.size, 4))
    x = model.solve(w, force)
    dense = model.K() - w[:, None, None] ** 2 * model.M()
    assert_allclose(np.einsum("bij,bj->bi", dense, x), force, atol=1e-8 * np.abs(force).max())


def test_static_moments_with_an_unbalanced_load_include_dalembert_moments():
    model = equivalent_model(thesis_4cyl_gas(), "frahme")
    mean = np.array([45.5, 45.5, 45.5, 45.5])
    static, alpha = model.static_section_moments(mean)
    assert_allclose(alpha, mean.sum() / model.inertia_kgm2.sum(), rtol=1e-14)
    j = model.inertia_kgm2
    assert_allclose(static, [sum(mean[i] - j[i] * alpha for i in range(s + 1, 4)) for s in range(3)], rtol=1e-13)
    balanced, alpha0 = model.static_section_moments(mean - np.array([182.0, 0, 0, 0]))
    assert alpha0 == pytest.approx(0.0, abs=1e-12)
    assert_allclose(balanced, [136.5, 91.0, 45.5], rtol=1e-14)


def test_spectrum_and_synthesis_are_inverse():
    grid = np.arange(1440) * 0.5
    a = 2 * np.pi * grid / 720.0
    signal = 3.0 + 2.0 * np.cos(a) - 1.5 * np.sin(7 * a + 0.3) + 0.25 * np.cos(50 * a)
    spec = cycle_spectrum(signal, 50)
    assert_allclose(spec[0], 3.0, rtol=1e-14)
    assert_allclose(abs(spec[1]), 2.0, rtol=1e-13)
    assert_allclose(abs(spec[7]), 1.5, rtol=1e-13)
    assert_allclose(synthesise(spec, 1440), signal, atol=1e-12)
    with pytest.raises(ValueError, match="samples"):
        synthesise(spec, 100)
