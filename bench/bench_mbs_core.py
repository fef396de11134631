"""Per-step cost of the multibody core against Exudyn on the thesis 5.1 slider-crank.

Run: ``.venv/bin/python -m bench.bench_mbs_core`` (Exudyn is the optional ``bench`` extra; without
it only cranksim's figures are printed). Model, identical in both codes: crank J = 0.006 kg m^2
(1 kg at its pivot, which does not move) on a revolute joint to ground, r = 45 mm, massless rod
l = 150 mm as a distance constraint, piston 0.5 kg (1e-4 kg m^2, rotation locked) on a prismatic
joint, no gas, no gravity, 4000 rpm from TDC; generalized-alpha rho_inf = 0.9, index 3, 400 steps
per revolution, 4 and 100 revolutions, Newton relative tolerance 1e-10. Runs are interleaved
(cranksim, Exudyn, cranksim, ...) and the best of REPEATS is reported, with the crank-speed
error against eq. 17 at the end of the run so the accuracies can be compared too.
"""

from __future__ import annotations

import math
import time

import numpy as np

from engines.mbs import (
    GROUND,
    DistanceConstraint,
    MultibodySystem,
    PrismaticJoint,
    RevoluteJoint,
    RigidBody,
    simulate,
)
from engines.mbs.batch import simulate_batch

J_CRANK = 0.006  # kg m^2
M_CRANK = 1.0  # kg, at the pivot
M_PISTON = 0.5  # kg
J_PISTON = 1e-4  # kg m^2 (rotation locked)
R = 0.045  # m
L = 0.150  # m
RPM = 4000.0
W0 = 2 * math.pi * RPM / 60  # initial speed at TDC [rad/s]
REV = 60.0 / RPM  # s per revolution at nominal speed
STEPS_PER_REV = 400
RHO_INF = 0.9
NEWTON_RTOL = 1e-10  # both codes
REPEATS = 3  # best of
BATCH = 64  # variants in the batch run


def omega_exact(phi):
    lam = R / L
    du = R * (np.sin(phi) + lam * np.sin(phi) * np.cos(phi) / np.sqrt(1 - lam**2 * np.sin(phi) ** 2))
    return W0 * np.sqrt(J_CRANK / (J_CRANK + M_PISTON * du**2))


def cranksim_model(piston_mass=M_PISTON):
    s = MultibodySystem()
    s.add_body(RigidBody("crank", mass=M_CRANK, inertia=J_CRANK, omega=W0))
    s.add_body(RigidBody("piston", mass=piston_mass, inertia=J_PISTON, y=R + L))
    s.add_joint(RevoluteJoint("bearing", body_i="crank", body_j=GROUND))
    s.add_joint(DistanceConstraint("rod", body_i="crank", body_j="piston", point_i=(0.0, R), length=L))
    s.add_joint(PrismaticJoint("liner", body_i=GROUND, body_j="piston", axis=(0.0, 1.0)))
    return s


def run_cranksim(revolutions, path="compiled"):
    t0 = time.perf_counter()
    res = simulate(cranksim_model(), revolutions * REV, REV / STEPS_PER_REV, rho_inf=RHO_INF,
                   newton_rtol=NEWTON_RTOL, path=path, store_every=STEPS_PER_REV)
    elapsed = time.perf_counter() - t0
    assert res.status == "success", res.message
    phi, w = res.coordinate("crank")[-1], res.velocity("crank")[-1]
    return elapsed, abs(w / omega_exact(phi) - 1), res.stats.newton_iterations / res.stats.steps


def run_exudyn(revolutions):
    import exudyn as exu
    from exudyn.itemInterface import (
        DistanceConstraint as XDistance,
    )
    from exudyn.itemInterface import (
        MarkerBodyPosition,
        MarkerBodyRigid,
        NodeRigidBody2D,
        ObjectGround,
        ObjectJointPrismatic2D,
        ObjectJointRevolute2D,
        ObjectRigidBody2D,
    )

    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    ground = mbs.AddObject(ObjectGround())
    n_crank = mbs.AddNode(NodeRigidBody2D(referenceCoordinates=[0, 0, 0], initialVelocities=[0, 0, W0]))
    crank = mbs.AddObject(ObjectRigidBody2D(mass=M_CRANK, inertia=J_CRANK, nodeNumber=n_crank))
    n_piston = mbs.AddNode(NodeRigidBody2D(referenceCoordinates=[0, R + L, 0]))
    piston = mbs.AddObject(ObjectRigidBody2D(mass=M_PISTON, inertia=J_PISTON, nodeNumber=n_piston))
    m_ground = mbs.AddMarker(MarkerBodyRigid(bodyNumber=ground, localPosition=[0, 0, 0]))
    m_crank = mbs.AddMarker(MarkerBodyRigid(bodyNumber=crank, localPosition=[0, 0, 0]))
    m_pin = mbs.AddMarker(MarkerBodyPosition(bodyNumber=crank, localPosition=[0, R, 0]))
    m_piston_pos = mbs.AddMarker(MarkerBodyPosition(bodyNumber=piston, localPosition=[0, 0, 0]))
    m_piston = mbs.AddMarker(MarkerBodyRigid(bodyNumber=piston, localPosition=[0, 0, 0]))
    mbs.AddObject(ObjectJointRevolute2D(markerNumbers=[m_ground, m_crank]))
    mbs.AddObject(XDistance(markerNumbers=[m_pin, m_piston_pos], distance=L))
    mbs.AddObject(ObjectJointPrismatic2D(markerNumbers=[m_ground, m_piston], axisMarker0=[0, 1, 0],
                                         normalMarker1=[1, 0, 0], constrainRotation=True))
    mbs.Assemble()
    st = exu.SimulationSettings()
    ti = st.timeIntegration
    ti.endTime = revolutions * REV
    ti.numberOfSteps = revolutions * STEPS_PER_REV
    ti.generalizedAlpha.spectralRadius = RHO_INF
    ti.generalizedAlpha.useIndex2Constraints = False
    ti.generalizedAlpha.useNewmark = False
    ti.generalizedAlpha.computeInitialAccelerations = True
    ti.newton.relativeTolerance = NEWTON_RTOL
    ti.verboseMode = 0
    st.solution.file.write = False
    st.solution.sensors.writePeriod = 1e9
    t0 = time.perf_counter()
    exu.SolveDynamic(mbs, st)
    elapsed = time.perf_counter() - t0
    q = mbs.GetNodeOutput(n_crank, exu.OutputVariableType.Coordinates)
    v = mbs.GetNodeOutput(n_crank, exu.OutputVariableType.Coordinates_t)
    return elapsed, abs(v[2] / omega_exact(q[2]) - 1), float("nan")


def run_batch(revolutions):
    base = cranksim_model().assemble()
    variants = []
    for k in range(BATCH):
        mass = base.mass.copy()
        mass[3:5] = M_PISTON * (1 + 0.005 * k)
        variants.append(base.with_parameters(mass=mass))
    t0 = time.perf_counter()
    results = simulate_batch(variants, revolutions * REV, REV / STEPS_PER_REV, rho_inf=RHO_INF,
                             newton_rtol=NEWTON_RTOL, store_every=STEPS_PER_REV)
    elapsed = time.perf_counter() - t0
    assert all(r.status == "success" for r in results)
    return elapsed


def main():
    try:
        import exudyn

        version = exudyn.__version__
    except ImportError:
        exudyn, version = None, None
    print(f"slider-crank, {STEPS_PER_REV} steps/rev, rho_inf {RHO_INF}, Newton rtol {NEWTON_RTOL:g}")
    print(f"exudyn: {version or 'not installed: skipped'}")
    run_cranksim(1)  # compile / load the numba cache
    run_batch(1)
    rows = {}
    for revolutions in (4, 100):
        steps = revolutions * STEPS_PER_REV
        best = {"cranksim": (math.inf,), "exudyn": (math.inf,)}
        for _ in range(REPEATS):
            for name, runner in (("cranksim", run_cranksim), ("exudyn", run_exudyn)):
                if name == "exudyn" and exudyn is None:
                    continue
                out = runner(revolutions)
                if out[0] < best[name][0]:
                    best[name] = out
        for name, out in best.items():
            if math.isfinite(out[0]):
                line = f"{revolutions:4d} rev {name:9s}: {out[0] * 1e3:8.2f} ms"
                line += f"  {out[0] / steps * 1e6:7.2f} us/step  end speed error {out[1]:.2e}"
                if out[2] == out[2]:
                    line += f"  {out[2]:.2f} Newton it/step"
                print(line)
        rows[revolutions] = best
        if exudyn is not None:
            ratio = best["cranksim"][0] / best["exudyn"][0]
            print(f"{revolutions:4d} rev ratio cranksim / exudyn: {ratio:.3f}")
    t_np = run_cranksim(4, path="numpy")[0]
    print(f"   4 rev numpy path: {t_np * 1e3:8.2f} ms  {t_np / (4 * STEPS_PER_REV) * 1e6:7.2f} us/step")
    for revolutions in (4, 100):
        elapsed = min(run_batch(revolutions) for _ in range(REPEATS))
        per = elapsed / (BATCH * revolutions * STEPS_PER_REV) * 1e6
        line = f"{revolutions:4d} rev batch of {BATCH}: {elapsed * 1e3:8.1f} ms"
        line += f"  {per:6.2f} us per variant-step"
        if exudyn is not None:
            sequential = BATCH * rows[revolutions]["exudyn"][0]
            line += f"  throughput vs Exudyn sequential: {sequential / elapsed:.1f}x"
        print(line)


if __name__ == "__main__":
    main()
