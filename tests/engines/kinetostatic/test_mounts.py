"""Engine-mount reactions (engines.kinetostatic.mounts) against hand-solved and closed-form cases.

Frame: x lateral, y vertical, z axial; the block's roll load about the crank axis in the direction of
rotation is -torque (plus the balance shafts' -x_b F_y); a mount's force is what the block hands it.
"""

import math
from dataclasses import replace

import numpy as np
import pytest

from engines.description.cranktrain import Mount, from_dict, to_dict
from engines.description.errors import SpecError
from engines.models import run_model
from engines.presets import preset


def with_mounts(spec, points):
    return spec.with_changes(mounts=tuple(Mount(lateral_position_m=x, vertical_position_m=y, axial_position_m=z)
                                          for x, y, z in points))


def kin(spec):
    result = run_model("kinetostatic", spec, {"step_deg": 1.0})
    assert result.ok, result.message
    return result


def test_three_mount_triangle_by_hand():
    """One cylinder at z = L/3 over mounts (-a, 0, 0), (a, 0, 0), (0, 0, L): the vertical forces are statically
    determinate (three equations, three unknowns), the lateral ones by the symmetry H1 = H2."""
    a, length = 0.2, 0.45
    base = preset("thesis-1cyl-gas")
    cyl = replace(base.cylinders[0], axial_position_m=length / 3)
    spec = with_mounts(base.with_changes(cylinders=(cyl,), masses=replace(base.masses, crank_rotating_kg=0.3)),
                       [(-a, 0.0, 0.0), (a, 0.0, 0.0), (0.0, 0.0, length)])
    r = kin(spec)
    fy, fx, torque = (r.series[k] for k in ("free_force_vertical_n", "free_force_horizontal_n", "torque_nm"))
    roll = -torque
    v1 = (fy * (2 / 3) + roll / a) / 2  # a (V1 - V2) = roll, V1 + V2 + V3 = Fy, L V3 = Fy L / 3
    v2 = (fy * (2 / 3) - roll / a) / 2
    v3 = fy / 3
    expected_v = np.array([v1, v2, v3])
    expected_h = np.array([fx / 3, fx / 3, fx / 3])
    scale = max(np.abs(fy).max(), np.abs(roll).max() / a)
    np.testing.assert_allclose(np.array(r.series["mount_force_vertical_n"]), expected_v, rtol=0, atol=1e-9 * scale)
    np.testing.assert_allclose(np.array(r.series["mount_force_lateral_n"]), expected_h, rtol=0,
                               atol=1e-9 * np.abs(fx).max())
    assert r.scalars["mount_names"] == ["mount 1", "mount 2", "mount 3"]
    amplitude = r.scalars["mount_force_vertical_amplitude_n"]
    assert amplitude[2] == pytest.approx(0.5 * np.ptp(v3), rel=1e-12)
    assert "minimum-norm" in r.scalars["mount_rule"]


def balance_shaft_roll(spec, shaft_deg):
    """-sum x_b F_y of the balance shafts, from layout's rule (unbalance at bank0 + phase + ratio phi)."""
    phi = np.deg2rad(shaft_deg)
    out = np.zeros_like(phi)
    for s in spec.balancing.balance_shafts:
        angle = math.radians(spec.cylinders[0].bank_deg + s.phase_deg) + s.speed_ratio * phi
        out -= s.lateral_position_m * s.unbalance_kgm * (s.speed_ratio * spec.omega_rad_s) ** 2 * np.cos(angle)
    return out


@pytest.mark.parametrize("name", ["example-i4-lanchester", "example-v8-crossplane"])
def test_mount_forces_balance_the_block_load(name):
    points = [(-0.25, -0.1, -0.05), (0.22, -0.12, 0.02), (-0.18, 0.05, 0.55), (0.3, 0.0, 0.48)]
    spec = with_mounts(preset(name), points)
    r = kin(spec)
    v, h = np.array(r.series["mount_force_vertical_n"]), np.array(r.series["mount_force_lateral_n"])
    x, y, z = (np.array(c)[:, None] for c in zip(*points, strict=True))
    roll = -r.series["torque_nm"] + balance_shaft_roll(spec, r.series["shaft_deg"])
    pairs = [(v.sum(axis=0), r.series["free_force_vertical_n"]), (h.sum(axis=0), r.series["free_force_horizontal_n"]),
             ((z * v).sum(axis=0), r.series["free_moment_transverse_nm"]),
             ((z * h).sum(axis=0), r.series["free_moment_vertical_nm"]), ((y * h - x * v).sum(axis=0), roll)]
    for got, want in pairs:
        scale = max(np.abs(want).max(), 1.0)
        np.testing.assert_allclose(got, want, rtol=0, atol=1e-9 * scale)
    np.testing.assert_allclose(r.series["mount_roll_moment_nm"], roll, rtol=0, atol=1e-9 * np.abs(roll).max())


def test_four_mount_rectangle_closed_form():
    """Mounts at (+-a, 0, z0 +- b): by symmetry V_i = F_y/4 + s_z (M_pitch - z0 F_y)/(4 b) - s_x R/(4 a),
    H_i = F_x/4 + s_z (M_yaw - z0 F_x)/(4 b) (the twist pattern s_x s_z carries nothing)."""
    a, b, z0 = 0.3, 0.4, 0.2
    signs = [(-1, -1), (1, -1), (-1, 1), (1, 1)]
    spec = with_mounts(preset("example-v8-crossplane"), [(sx * a, 0.0, z0 + sz * b) for sx, sz in signs])
    r = kin(spec)
    s = r.series
    fy, fx, pitch, yaw, roll = (s["free_force_vertical_n"], s["free_force_horizontal_n"],
                                s["free_moment_transverse_nm"], s["free_moment_vertical_nm"], -s["torque_nm"])
    for i, (sx, sz) in enumerate(signs):
        v = fy / 4 + sz * (pitch - z0 * fy) / (4 * b) - sx * roll / (4 * a)
        h = fx / 4 + sz * (yaw - z0 * fx) / (4 * b)
        scale = max(np.abs(v).max(), np.abs(h).max())
        np.testing.assert_allclose(s["mount_force_vertical_n"][i], v, rtol=0, atol=1e-9 * scale)
        np.testing.assert_allclose(s["mount_force_lateral_n"][i], h, rtol=0, atol=1e-9 * scale)


@pytest.mark.parametrize("points, words", [
    ([(0.1, 0, 0), (-0.1, 0, 0.3)], "at least 3"),
    ([(0, 0, 0), (0, 0, 0.2), (0, 0, 0.4)], "one line"),
    ([(0, 0, 0), (0.1, 0.05, 0.2), (0.2, 0.1, 0.4)], "one line"),
    ([(0, 0, 0.1), (0.3, 0, 0.1), (0, 0.2, 0.1)], "axial position"),
])
def test_mounts_that_cannot_carry_the_block_are_refused(points, words):
    data = to_dict(preset("example-i4-lanchester"))
    data["mounts"] = [{"axial_position_m": z, "lateral_position_m": x, "vertical_position_m": y} for x, y, z in points]
    with pytest.raises(SpecError) as err:
        from_dict(data)
    assert err.value.field == "mounts" and words in err.value.message


def test_mounts_round_trip_and_errors_name_the_field():
    data = to_dict(preset("example-i4-lanchester"))
    data["mounts"] = [{"name": "front left", "axial_position_m": 0.0, "lateral_position_m": -0.2},
                      {"name": "front right", "axial_position_m": 0.0, "lateral_position_m": 0.2},
                      {"name": "gearbox", "axial_position_m": -0.3, "lateral_position_m": 0.0}]
    spec = from_dict(data)
    assert from_dict(to_dict(spec)) == spec and spec.mounts[2].vertical_position_m == 0.0
    assert kin(spec).scalars["mount_names"] == ["front left", "front right", "gearbox"]
    data["mounts"][1]["lateral_position_m"] = 11
    with pytest.raises(SpecError) as err:
        from_dict(data)
    assert err.value.field == "mounts[1].lateral_position_m"
    assert "mount_force_vertical_n" not in kin(preset("example-i4-lanchester")).series


def test_mounts_in_the_json_schema():
    from engines.description.cranktrain import Cranktrain
    from engines.description.schema import json_schema

    text = str(json_schema(Cranktrain))
    assert "mounts" in text and "vertical_position_m" in text


def test_roll_moment_with_pin_offset_from_the_forces_on_the_block():
    """Independent route: the block's roll load summed from the forces it receives. Main bearings act on the
    crank axis; the liner takes the side force F_T at the pin's distance s = r cos(theta) + sqrt(l^2 - (r
    sin(theta) - e)^2) along the axis; the gas pushes the head on the pin line (offset e): -sum (s F_T + e F_G)."""
    from engines.kinetostatic.forces import crank_angles_rad

    base = preset("thesis-4cyl-gas")
    e = 0.012
    spec = with_mounts(base.with_changes(geometry=replace(base.geometry, pin_offset_m=e)),
                       [(-0.2, 0.0, 0.0), (0.2, 0.0, 0.0), (0.0, 0.1, 0.4)])
    r = kin(spec)
    g = spec.geometry
    theta = crank_angles_rad(spec, r.series["shaft_deg"])
    s = g.crank_radius_m * np.cos(theta) + np.sqrt(g.rod_length_m**2 - (g.crank_radius_m * np.sin(theta) - e) ** 2)
    side = np.array([c["side_force_n"] for c in r.cylinders])
    gas = np.array([c["gas_force_n"] for c in r.cylinders])
    expected = -(s * side + e * gas).sum(axis=0)
    np.testing.assert_allclose(r.series["mount_roll_moment_nm"], expected, rtol=0, atol=1e-9 * np.abs(expected).max())
