"""The whole torsional drivetrain in the frequency domain (issue 14): free-end disks, damper rings, DMF,
driveline, loss factors; closed forms and independent solutions of the same matrices."""

import numpy as np
import pytest
import scipy.linalg
from numpy.testing import assert_allclose

from engines.models import run_model
from engines.presets import preset
from engines.torsion.chain import equivalent_model, modes

# openTorsion's ICE example (Mendes et al. 2008, Figure 4), pulley first: inertias [kg m^2], stiffnesses [Nm/rad].
MENDES_J = [0.0170, 0.0090, 0.0467, 0.0327, 0.0467, 0.0467, 0.0327, 0.0487, 2.0750]
MENDES_K = [1.106e6, 1.631e6, 1.253e6, 1.253e6, 1.678e6, 1.253e6, 1.253e6, 1.976e6]
# Undamped natural frequencies of that chain (shared/MODEL.md, openTorsion's values) [Hz].
MENDES_HZ = [216.58, 592.74, 984.92, 1171.02, 1416.00, 1660.04, 1794.39, 2993.47]


def chain_matrices(j, k):
    n = len(j)
    stiff = np.zeros((n, n))
    for s, v in enumerate(k):
        stiff[s:s + 2, s:s + 2] += v * np.array([[1.0, -1.0], [-1.0, 1.0]])
    return np.diag(j), stiff


def test_mendes_eigenfrequencies_equal_an_independent_eigh():
    model = equivalent_model(preset("mendes-2008-i6-diesel"))
    m, k = chain_matrices(MENDES_J[::-1], MENDES_K[::-1])  # flywheel first, as the model orders the chain
    assert_allclose(model.M(), m, rtol=1e-12)
    assert_allclose(model.K(), k, rtol=1e-12)
    w2 = scipy.linalg.eigh(k, m, eigvals_only=True)
    independent = np.sqrt(np.clip(w2[1:], 0.0, None)) / (2 * np.pi)
    ours = modes(model).natural_frequencies_hz
    assert_allclose(ours, independent, rtol=1e-9)
    assert_allclose(ours, MENDES_HZ, atol=0.006)
    assert model.names == ("flywheel", *(f"crank {i}" for i in range(1, 7)), "gear train", "pulley")


def test_section_and_element_names():
    result = run_model("frequency", preset("example-i6-viscous-damper"))
    names = result.scalars["section_names"]
    assert names[:5] == [f"crank {i}-crank {i + 1}" for i in range(1, 6)]
    assert names[5:] == ["flywheel-crank 1", "crank 6-gear train", "gear train-pulley", "pulley-viscous damper"]
    assert result.scalars["element_names"][-3:] == ["gear train", "pulley", "viscous damper"]
    assert len(result.series["section_moment_nm"]) == len(names) == len(result.scalars["section_moment_amplitude_nm"])
    assert "loss_factor_model" in result.scalars
    dmf = run_model("frequency", preset("example-i4-dual-mass-flywheel"))
    assert dmf.scalars["section_names"][3:] == ["load-flywheel secondary", "flywheel secondary-flywheel primary",
                                                "flywheel primary-crank 1"]
    assert any("linearised" in w for w in dmf.warnings)
    assert dmf.scalars["dual_mass_linearisation"]["stiffness_nm_per_rad"] == 1500.0


def dense_solve(model, w, force):
    k = model.K() + 1j * (model.C_at(w) - model.C()) * w  # eta k as i w (eta k / w): the hysteretic part
    a = k + 1j * w * model.C() - w * w * model.M()
    return np.linalg.solve(a, force)


@pytest.mark.parametrize("kind", ["viscous", "tuned"])
def test_ring_condensation_and_loss_factor_equal_a_dense_solve(kind):
    spec = preset("example-i6-viscous-damper")
    if kind == "tuned":
        from engines.description.drivetrain import Damper

        spec = spec.with_changes(dampers=(
            Damper(name="rubber", kind="tuned", attached_to="crank 4", ring_inertia_kgm2=0.02,
                   stiffness_nm_per_rad=3e5, damping_nms_per_rad=8.0),
            Damper(name="second", kind="tuned", attached_to="gear train", ring_inertia_kgm2=0.01,
                   stiffness_nm_per_rad=5e5, damping_nms_per_rad=3.0)))
    model = equivalent_model(spec)
    rng = np.random.default_rng(1)
    force = rng.normal(size=model.n_dof) + 1j * rng.normal(size=model.n_dof)
    force[model.n_main:] = 0.0
    for w in (300.0, 2 * np.pi * 216.0, 2 * np.pi * 1000.0, 2 * np.pi * 3000.0):
        x = model.solve(np.array([w]), force[None])[0]
        # The section impedance k (1 + i eta) + i w b: loss factor exact at this frequency (c = eta k / w).
        assert_allclose(x, dense_solve(model, w, force), rtol=1e-10, atol=1e-14 * np.abs(x).max())


def test_viscous_ring_is_a_second_rigid_body_mode():
    md = modes(equivalent_model(preset("example-i6-viscous-damper")))
    assert md.rigid_body_modes == 2 and len(md.natural_frequencies_hz) == 8
    base = modes(equivalent_model(preset("mendes-2008-i6-diesel")))
    assert_allclose(md.natural_frequencies_hz, base.natural_frequencies_hz, rtol=1e-9)
    assert md.damping_ratios[0] > 2 * base.damping_ratios[0]  # the damper damps the first mode


def test_loss_factor_damps_every_mode():
    spec = preset("mendes-2008-i6-diesel")
    md = modes(equivalent_model(spec))
    assert np.all(md.damping_ratios > 0.0135)  # eta / 2 = 0.0175 of the shafts, spread over modes, plus c_abs
    assert len(md.damping_ratios) == len(md.natural_frequencies_hz)


def test_old_descriptions_keep_their_chain():
    spec = preset("thesis-4cyl-gas")
    model = equivalent_model(spec)
    assert model.names == ("crank 1", "crank 2", "crank 3", "crank 4") and model.load_dof == 0
    assert not model.has_loss_factor and model.n_main == 4
