"""Residual-only Newton iterations (``lean_residual``, issue 19) give the numbers of the full evaluation.

The kernels with ``derivatives=False`` compute ``g``, ``G`` and ``Q`` by the same operations in the same
order and skip the blocks only the iteration matrix needs, so whole runs agree to the bit (asserted to
1e-12 of each quantity's amplitude), on both paths.
"""

import numpy as np
import pytest
from numpy.testing import assert_allclose, assert_array_equal

from engines.cranktrain_mbs.assembly import build_model
from engines.mbs import simulate
from engines.mbs.constants import CONSTRAINT_EQUATIONS, CONSTRAINT_PARAMETERS, FORCE_PARAMETERS
from engines.mbs.kernels import constraint_kernel, force_kernel, fourier_law
from engines.presets import preset

from .compiled_path import requires_compiled
from .mbs_models import slider_crank, two_inertias
from .test_compiled import REV_TIME, _gas_slider_crank, _loaded_four_bar
from .test_kernels import CONSTRAINTS, FORCES, QE, VE, _params

NAN = np.nan


@pytest.mark.parametrize("name", list(CONSTRAINTS))
def test_constraint_kernel_without_derivatives_gives_the_same_residual_and_jacobian(name):
    ctype, values = CONSTRAINTS[name]
    p = _params(values, CONSTRAINT_PARAMETERS)
    m = CONSTRAINT_EQUATIONS[ctype]
    full = np.zeros(m), np.zeros((m, 6)), np.zeros((m, 6, 6)), np.zeros(m)
    lean = np.zeros(m), np.zeros((m, 6)), np.full((m, 6, 6), NAN), np.full(m, NAN)
    constraint_kernel(ctype, p, QE, 0.3, *full)
    constraint_kernel(ctype, p, QE, 0.3, *lean, False)
    assert_array_equal(lean[0], full[0])
    assert_array_equal(lean[1], full[1])
    assert np.isnan(lean[2]).all() and np.isnan(lean[3]).all()  # not written: the caller need not zero them


@pytest.mark.parametrize("name", list(FORCES))
def test_force_kernel_without_derivatives_gives_the_same_force(name):
    ftype, law, values = FORCES[name]
    p = _params(values, FORCE_PARAMETERS)
    full = np.zeros(6), np.zeros((6, 6)), np.zeros((6, 6)), np.zeros(6)
    lean = np.zeros(6), np.full((6, 6), NAN), np.full((6, 6), NAN), np.full(6, NAN)
    force_kernel(ftype, law, p, QE, VE, 0.3, 0.0, *full)
    force_kernel(ftype, law, p, QE, VE, 0.3, 0.0, *lean, False)
    assert_array_equal(lean[0], full[0])
    assert all(np.isnan(x).all() for x in lean[1:])


def test_fourier_law_without_slope_gives_the_same_value():
    data = np.array([0.0, 0.0, 0.5, 0.3, 2.0, 1.0, -3.0, 0.4, 0.7, -0.2, 0.1])
    value, slope = fourier_law(data, 2, 3, 1.3)
    assert fourier_law(data, 2, 3, 1.3, False) == (value, 0.0)
    assert slope != 0.0


def _cranktrain(name):
    spec = preset(name)
    return build_model(spec, spec.omega_rad_s).system


MODELS = {
    "slider-crank": lambda: slider_crank(419.0),
    "four-bar with every force": _loaded_four_bar,
    "two inertias": two_inertias,
    "gas slider-crank": _gas_slider_crank,
    "4-cylinder cranktrain": lambda: _cranktrain("thesis-4cyl-gas"),
    "dual-mass flywheel": lambda: _cranktrain("example-i4-dual-mass-flywheel"),
}


def _compare(build, path, steps):
    h = REV_TIME / 400
    lean = simulate(build(), steps * h, h, path=path)
    full = simulate(build(), steps * h, h, path=path, lean_residual=False)
    assert lean.path == full.path == path and lean.status == full.status == "success"
    assert lean.stats == full.stats
    for name in ("t", "q", "v", "a", "lam"):
        x, y = getattr(lean, name), getattr(full, name)
        assert_allclose(x, y, rtol=0.0, atol=1e-12 * max(np.abs(y).max(), 1e-300))


@requires_compiled
@pytest.mark.parametrize("name", list(MODELS))
def test_lean_residual_compiled_equals_full_evaluation(name):
    _compare(MODELS[name], "compiled", 400)


@pytest.mark.parametrize("name", ["four-bar with every force", "gas slider-crank", "dual-mass flywheel"])
def test_lean_residual_numpy_equals_full_evaluation(name):
    _compare(MODELS[name], "numpy", 40)
