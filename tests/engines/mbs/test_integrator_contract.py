"""The integrator contract (module docstring of ``engines.mbs.integrator``): failure is a state."""

import numpy as np
import pytest

from engines.mbs import GROUND, Moment, MultibodySystem, RevoluteJoint, RigidBody, simulate

from .mbs_models import slider_crank, two_inertias

REV_TIME = 60.0 / 4000.0


def test_absurd_step_fails_with_a_message_naming_the_time():
    """Half a revolution per step at 4000 rpm: Newton cannot converge; the result says when."""
    res = simulate(slider_crank(419.0), 10 * REV_TIME, 0.6 * REV_TIME, path="numpy")
    assert res.status == "failed"
    assert "t = " in res.message and "Newton" in res.message
    assert res.t.shape[0] == res.q.shape[0] >= 1  # the rows up to the failure are kept
    assert res.t[-1] < 10 * REV_TIME


def test_singular_start_fails_without_exception():
    """A massless, inertia-free body with an unconstrained rotation: singular index-1 system."""
    s = MultibodySystem()
    s.add_body(RigidBody("ghost", mass=0.0, inertia=0.0))
    s.add_joint(RevoluteJoint("pin", body_i="ghost", body_j=GROUND))
    res = simulate(s, 1.0, 0.1, path="numpy")
    assert res.status == "failed"
    assert "t = 0 s" in res.message and "singular" in res.message


def test_cancel_from_progress_callback():
    calls = []

    def progress(t, fraction):
        calls.append(fraction)
        return fraction < 0.25

    res = simulate(two_inertias(), 1e-2, 1e-5, path="numpy", progress=progress)
    assert res.status == "cancelled"
    assert "cancelled" in res.message
    assert 0.25 <= res.t[-1] / 1e-2 < 0.26
    assert calls == sorted(calls)


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"t_end": -1.0}, "t_end"),
        ({"step": 0.0}, "step"),
        ({"rho_inf": 1.5}, "rho_inf"),
        ({"path": "gpu"}, "path"),
        ({"store_every": 0}, "store_every"),
        ({"newton_atol": -1.0}, "newton_atol"),
    ],
)
def test_misuse_raises_value_error_naming_the_argument(kwargs, name):
    args = {"t_end": 1e-3, "step": 1e-4}
    args.update(kwargs)
    with pytest.raises(ValueError, match=name):
        simulate(two_inertias(), **args)


def test_model_misuse_raises_value_error():
    s = MultibodySystem()
    s.add_body(RigidBody("a", mass=1.0, inertia=1.0))
    with pytest.raises(ValueError, match="unknown body"):
        s.add_joint(RevoluteJoint("pin", body_i="a", body_j="b"))
    with pytest.raises(ValueError, match="used twice"):
        s.add_body(RigidBody("a", mass=1.0, inertia=1.0))
    with pytest.raises(ValueError, match="mass"):
        RigidBody("c", mass=-1.0, inertia=1.0)
    with pytest.raises(ValueError, match="function"):
        Moment("m", body="a", function=3.0)


def test_result_dictionary_and_statistics():
    res = simulate(slider_crank(419.0), 0.1 * REV_TIME, REV_TIME / 400, path="numpy", store_every=4)
    d = res.to_dict()
    assert d["status"] == "success" and d["path"] == "numpy"
    assert set(d["reactions"]) == {"mount", "bearing", "rod", "liner"}
    assert set(d["reactions"]["mount"]) == {"fx", "fy", "moment", "fx_joint", "fy_joint"}
    stats = res.stats
    assert stats.steps == 40 and stats.newton_iterations >= stats.steps >= stats.factorizations >= 1
    assert res.t.shape == (11,)  # initial row + every 4th of 40 steps
    assert np.all(np.diff(res.t) > 0)


def test_user_function_moment_reads_state():
    """A user moment ``-b * omega`` gives the same run as the built-in speed-proportional law."""
    def build(user):
        s = MultibodySystem()
        s.add_body(RigidBody("wheel", mass=1.0, inertia=0.5, omega=10.0))
        s.add_joint(RevoluteJoint("axle", body_i="wheel", body_j=GROUND))
        index = s.coordinate_index("wheel", "theta")
        if user:
            s.add_force(Moment("brake", body="wheel", function=lambda t, q, v: -0.2 * v[index]))
        else:
            s.add_force(Moment("brake", body="wheel", damping=0.2))
        return s

    a = simulate(build(True), 1.0, 1e-2)
    b = simulate(build(False), 1.0, 1e-2, path="numpy")
    assert a.path == "numpy" and "user-function" in a.path_note
    np.testing.assert_allclose(a.v, b.v, rtol=1e-9, atol=1e-12)  # same equations, Newton tolerance
    np.testing.assert_allclose(a.velocity("wheel")[-1], 10.0 * np.exp(-0.2 / 0.5), rtol=1e-4)  # h^2


def test_adaptive_step_follows_its_tolerance():
    """Adaptive mode reaches t_end; a 100x tighter local tolerance needs more steps and gives a
    smaller crank-speed error (the estimate is O(h^3) per step, so steps grow ~100^(1/3) = 4.6x)."""
    w0 = 419.0
    runs = []
    for rtol in (1e-4, 1e-6):
        res = simulate(slider_crank(w0), 2 * REV_TIME, REV_TIME / 100, adaptive=True, error_atol=1e-8,
                       error_rtol=rtol)
        assert res.status == "success" and res.path == "numpy", res.message
        assert res.t[-1] == pytest.approx(2 * REV_TIME, rel=1e-12)
        phi, w = res.coordinate("crank"), res.velocity("crank")
        lam = 0.3
        du = 0.045 * (np.sin(phi) + lam * np.sin(phi) * np.cos(phi) / np.sqrt(1 - lam**2 * np.sin(phi) ** 2))
        exact = w0 * np.sqrt(0.006 / (0.006 + 0.5 * du**2))
        runs.append((res.stats.steps, np.max(np.abs(w / exact - 1))))
    (steps_loose, err_loose), (steps_tight, err_tight) = runs
    assert 2.0 < steps_tight / steps_loose < 10.0
    assert err_tight < 0.2 * err_loose
