"""Damper design (issue 14): Den Hartog's tuned absorber found by the study's search, and a real engine."""

import math

import numpy as np
import pytest
from scipy.signal import find_peaks

from engines.models import run_model
from engines.presets import preset
from engines.studies.damper import tune_ring, with_ring
from engines.torsion.chain import TorsionModel

MU = 0.1  # Ring inertia over main inertia.


def main_mass_with_ring(j=1.0, k=1e4):
    """A main mass on a spring to ground (a 1e15 kg m^2 inertia stands in for ground) and a ring on it."""
    return TorsionModel(
        inertia_kgm2=np.array([1e15, j, MU * j]), stiffness_nm_per_rad=np.array([k, 0.0]),
        relative_damping_nms_per_rad=np.zeros(2), absolute_damping_nms_per_rad=np.zeros(3),
        crank_dof=np.array([1]), crank_sections=np.array([], dtype=int), flywheel_dof=None, load_dof=1,
        names=("ground", "main", "ring"), section_ends=np.array([[0, 1], [1, 2]]))


def test_den_hartog_optimum_is_found():
    j, k = 1.0, 1e4
    wn = math.sqrt(k / j)
    model = main_mass_with_ring(j, k)
    w = wn * np.linspace(0.6, 1.4, 4001)
    force = np.zeros((3, w.size), complex)
    force[1] = 1.0

    def amplification(m):  # main-mass amplitude over the static one, F / k
        x = m.solve_dof_first(w, force)
        return np.abs(x[1] - x[0]) * k

    ring = MU * j
    best = tune_ring(model, 1, lambda m: float(amplification(m).max()), tuned=True,
                     start=(0.5 * ring * wn**2, 0.5 * ring * wn))  # far from the optimum
    tuning = math.sqrt(best.stiffness_nm_per_rad / ring) / wn
    zeta = best.damping_nms_per_rad / (2.0 * ring * wn)
    assert tuning == pytest.approx(1.0 / (1.0 + MU), rel=0.01)
    assert zeta == pytest.approx(math.sqrt(3 * MU / (8 * (1 + MU) ** 3)), rel=0.01)
    curve = amplification(with_ring(model, 1, best.stiffness_nm_per_rad, best.damping_nms_per_rad))
    peaks = curve[find_peaks(curve)[0]]
    assert len(peaks) == 2 and peaks == pytest.approx([math.sqrt(1 + 2 / MU)] * 2, rel=0.01)


def test_viscous_damper_design_on_the_six_cylinder():
    result = run_model("damper-design", preset("example-i6-viscous-damper"),
                       {"speed_from_rpm": 1000, "speed_to_rpm": 2500, "speed_step_rpm": 25, "harmonics": 24})
    s = result.scalars
    assert result.ok and s["kind"] == "viscous" and s["stiffness_nm_per_rad"] == 0.0
    assert s["objective_optimum_nm"] <= s["objective_initial_nm"] and s["objective_optimum_nm"] < s[
        "objective_without_nm"]
    assert "pulley-viscous damper" not in s["section_names"] and len(result.series["envelope_optimum_nm"]) == 61
