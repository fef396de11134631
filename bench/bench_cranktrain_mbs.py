"""The cranktrain multibody model (issue 5) against Exudyn, plus the long runs.

Run: ``.venv/bin/python -m bench.bench_cranktrain_mbs`` (Exudyn is the optional ``bench`` extra; without
it only cranksim's figures are printed).

Steady state of thesis-2cyl-gas and thesis-4cyl-gas: 2 settle + 1 reported 720-degree cycle at
400 steps/rev, generalized-alpha rho_inf = 0.9, index 3, Newton relative tolerance 1e-10 in both codes.
The Exudyn model is translated element by element from cranksim's ``build_model`` system, so both
integrate the same equations from the same initial state:

- every body a ``NodeRigidBody2D`` + ``ObjectRigidBody2D`` (same mass, inertia about the CoM, pose,
  velocity); the engine block fixed to ground by ``ObjectJointRevolute2D`` + a ``CoordinateConstraint``
  on its angle (cranksim: ``FixedJoint``, 3 equations);
- crank bearings ``ObjectJointRevolute2D``; liners ``ObjectJointPrismatic2D`` (rotation locked); the
  massless rods ``DistanceConstraint``;
- crankshaft sections ``ObjectConnectorCoordinateSpringDamper`` between the crank angles; the constant
  load moment a ``LoadCoordinate`` on the angle of crank 1;
- the gas force a ``LoadForceVector`` on each piston whose ``loadVectorUserFunction`` (Python) reads the
  current crank angle (``mbs.GetNodeOutput``) and sums the same Fourier series with numpy: the idiomatic
  way to make an Exudyn load depend on the state. Exudyn leaves the load out of its Jacobian; cranksim's
  built-in ``Fourier`` law is compiled and has its derivative in the Newton matrix. The reaction of the
  gas force on the block is left out in Exudyn (the block is fixed: it only changes the mount reaction,
  which is not compared).

For scale, Exudyn also runs the model with the gas force frozen to its mean (a constant load, no Python
call): the cost of its C++ core alone, a lower bound of any Exudyn gas-force variant (a
``preStepUserFunction`` that updates the load once per step would lie between the two).

Timed: cranksim ``simulate`` (compiled path, with and without ``recover_multipliers``, the consistent
reactions that ``run_mbs`` uses) against Exudyn ``SolveDynamic`` after ``Assemble``; runs interleaved,
best of REPEATS, crank-1 speed at the end compared. Also the whole ``run_mbs`` (with the analytic
initial speed and post-processing), 100 revolutions of thesis-2cyl-gas, and the run-up 1000-7000 rpm of
thesis-2cyl-gas with the ``RunupOptions`` defaults (thesis: 20 minutes).
"""

from __future__ import annotations

import math
import time
from functools import partial

import numpy as np

from engines.cranktrain_mbs.assembly import build_model
from engines.cranktrain_mbs.options import MbsOptions, RunupOptions
from engines.cranktrain_mbs.runup import run_mbs_runup
from engines.cranktrain_mbs.steady import initial_speed_rad_s, run_mbs
from engines.mbs import (
    GROUND,
    DistanceConstraint,
    FixedJoint,
    Moment,
    PointForce,
    PrismaticJoint,
    RevoluteJoint,
    RotationalSpringDamper,
    simulate,
)
from engines.presets import preset

PRESETS = ("thesis-2cyl-gas", "thesis-4cyl-gas")
OPTIONS = MbsOptions(steps_per_rev=400)  # 400 steps/rev, 2 settle + 1 cycle, rho_inf 0.9
NEWTON_RTOL = 1e-10  # both codes
REPEATS = 3  # best of


def model_and_span(name):
    """cranksim's system of a preset, its end time and step (as ``run_mbs`` integrates it)."""
    spec = preset(name)
    omega0, problem = initial_speed_rad_s(spec, OPTIONS)
    assert not problem, problem
    model = build_model(spec, omega0, OPTIONS)
    revolution = 60.0 / spec.speed_rpm
    step = revolution / OPTIONS.steps_per_rev
    t_end = OPTIONS.total_cycles * spec.cycle_deg / 360.0 * revolution
    return model, t_end, step


def run_cranksim(model, t_end, step, recover):
    assembly = model.system.assemble()
    t0 = time.perf_counter()
    res = simulate(assembly, t_end, step, rho_inf=OPTIONS.rho_inf, newton_rtol=NEWTON_RTOL, path="compiled",
                   recover_multipliers=recover)
    elapsed = time.perf_counter() - t0
    assert res.status == "success", res.message
    return elapsed, float(res.velocity("crank1")[-1]), res.stats


def _rot(angle, x, y):
    c, s = math.cos(angle), math.sin(angle)
    return c * x - s * y, s * x + c * y


def exudyn_model(model, t_end, step, frozen_gas=False):
    """The same system in Exudyn; returns ``(exu, mbs, settings, crank1 node)``. ``frozen_gas``: the gas
    force a constant load (its mean, no user function): Exudyn's cost without Python calls."""
    import exudyn as exu
    from exudyn.itemInterface import (
        CoordinateConstraint,
        LoadCoordinate,
        LoadForceVector,
        MarkerBodyPosition,
        MarkerBodyRigid,
        MarkerNodeCoordinate,
        NodePointGround,
        NodeRigidBody2D,
        ObjectConnectorCoordinateSpringDamper,
        ObjectGround,
        ObjectJointPrismatic2D,
        ObjectJointRevolute2D,
        ObjectRigidBody2D,
    )
    from exudyn.itemInterface import DistanceConstraint as XDistance

    system = model.system
    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    ground = mbs.AddObject(ObjectGround())
    ground_node = mbs.AddNode(NodePointGround())
    ground_coordinate = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=ground_node, coordinate=0))
    nodes, objects, poses = {}, {}, {GROUND: (0.0, 0.0, 0.0)}
    for name, body in system.bodies.items():
        nodes[name] = mbs.AddNode(NodeRigidBody2D(referenceCoordinates=list(body.pose),
                                                  initialVelocities=list(body.velocity)))
        objects[name] = mbs.AddObject(ObjectRigidBody2D(mass=body.mass, inertia=body.inertia,
                                                        nodeNumber=nodes[name]))
        poses[name] = body.pose

    def position_marker(body, point, rigid=False):
        kind = MarkerBodyRigid if rigid else MarkerBodyPosition
        number = ground if body == GROUND else objects[body]
        return mbs.AddMarker(kind(bodyNumber=number, localPosition=[point[0], point[1], 0.0]))

    def angle_marker(body):
        return mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=nodes[body], coordinate=2))

    for joint in system.joints.values():
        if isinstance(joint, FixedJoint):
            assert joint.body_j == GROUND and poses[joint.body_i][2] == 0.0, "block fixed to ground at angle 0"
            x, y, _ = poses[joint.body_i]
            mbs.AddObject(ObjectJointRevolute2D(markerNumbers=[position_marker(GROUND, (x, y)),
                                                               position_marker(joint.body_i, (0.0, 0.0))]))
            mbs.AddObject(CoordinateConstraint(markerNumbers=[ground_coordinate, angle_marker(joint.body_i)]))
        elif isinstance(joint, PrismaticJoint):
            th_i, th_j = poses[joint.body_i][2], poses[joint.body_j][2]
            gx, gy = _rot(th_i, *joint.axis)
            nx, ny = _rot(-th_j, -gy, gx)
            mbs.AddObject(ObjectJointPrismatic2D(
                markerNumbers=[position_marker(joint.body_i, joint.point_i, rigid=True),
                               position_marker(joint.body_j, joint.point_j, rigid=True)],
                axisMarker0=[joint.axis[0], joint.axis[1], 0.0], normalMarker1=[nx, ny, 0.0], constrainRotation=True))
        elif isinstance(joint, DistanceConstraint):
            mbs.AddObject(XDistance(markerNumbers=[position_marker(joint.body_i, joint.point_i),
                                                   position_marker(joint.body_j, joint.point_j)],
                                    distance=joint.length))
        elif isinstance(joint, RevoluteJoint):
            mbs.AddObject(ObjectJointRevolute2D(markerNumbers=[position_marker(joint.body_i, joint.point_i),
                                                               position_marker(joint.body_j, joint.point_j)]))
        else:
            raise NotImplementedError(f"joint {joint!r}")

    for force in system.forces.values():
        if isinstance(force, RotationalSpringDamper):
            free = 0.0 if force.free_angle is None else force.free_angle - (poses[force.body_j][2]
                                                                             - poses[force.body_i][2])
            mbs.AddObject(ObjectConnectorCoordinateSpringDamper(
                markerNumbers=[angle_marker(force.body_i), angle_marker(force.body_j)],
                stiffness=force.stiffness, damping=force.damping, offset=free))
        elif isinstance(force, Moment) and force.law is None and force.function is None and force.damping == 0:
            mbs.AddLoad(LoadCoordinate(markerNumber=angle_marker(force.body), load=force.value))
        elif isinstance(force, PointForce) and force.law is not None and force.direction is not None:
            assert force.body_i == "block" and poses["block"][2] == 0.0
            law = force.law
            crank_node, crank_reference = nodes[law.body], poses[law.body][2]
            k = np.arange(1, law.harmonics + 1)
            cos_c, sin_c = np.array(law.cos), np.array(law.sin)
            ux, uy = force.direction
            coordinates = exu.OutputVariableType.Coordinates

            def gas(mbs, t, load, crank_node=crank_node, crank_reference=crank_reference, law=law, k=k,
                    cos_c=cos_c, sin_c=sin_c, ux=ux, uy=uy, value=force.value, coordinates=coordinates):
                theta = crank_reference + mbs.GetNodeOutput(crank_node, coordinates)[2]
                x = law.scale * (theta - law.phase) * k
                f = value + law.mean + cos_c @ np.cos(x) + sin_c @ np.sin(x)
                return [f * ux, f * uy, 0.0]

            marker = position_marker(force.body_j, force.point_j)
            if frozen_gas:
                mean = force.value + law.mean
                mbs.AddLoad(LoadForceVector(markerNumber=marker, loadVector=[mean * ux, mean * uy, 0.0]))
            else:
                mbs.AddLoad(LoadForceVector(markerNumber=marker, loadVector=[0.0, 0.0, 0.0],
                                            loadVectorUserFunction=gas))
        else:
            raise NotImplementedError(f"force {force!r}")
    mbs.Assemble()
    st = exu.SimulationSettings()
    ti = st.timeIntegration
    ti.endTime = t_end
    ti.numberOfSteps = int(round(t_end / step))
    ti.generalizedAlpha.spectralRadius = OPTIONS.rho_inf
    ti.generalizedAlpha.useIndex2Constraints = False
    ti.generalizedAlpha.useNewmark = False
    ti.generalizedAlpha.computeInitialAccelerations = True
    ti.newton.relativeTolerance = NEWTON_RTOL
    ti.verboseMode = 0
    st.solution.file.write = False
    st.solution.sensors.writePeriod = 1e9
    return exu, mbs, st, nodes["crank1"]


def run_exudyn(model, t_end, step, frozen_gas=False):
    exu, mbs, st, crank1 = exudyn_model(model, t_end, step, frozen_gas)
    t0 = time.perf_counter()
    exu.SolveDynamic(mbs, st)
    elapsed = time.perf_counter() - t0
    omega = mbs.GetNodeOutput(crank1, exu.OutputVariableType.Coordinates_t)[2]
    return elapsed, float(omega), None


def steady_state(exudyn_available):
    ratios = {}
    for name in PRESETS:
        model, t_end, step = model_and_span(name)
        steps = int(round(t_end / step))
        runners = {"cranksim": partial(run_cranksim, model, t_end, step, False),
                   "cranksim+recover": partial(run_cranksim, model, t_end, step, True)}
        if exudyn_available:
            runners["exudyn"] = partial(run_exudyn, model, t_end, step)
            runners["exudyn frozen gas"] = partial(run_exudyn, model, t_end, step, True)
        runners["cranksim"]()  # numba cache
        best = {key: (math.inf,) for key in runners}
        for _ in range(REPEATS):
            for key, runner in runners.items():
                out = runner()
                if out[0] < best[key][0]:
                    best[key] = out
        print(f"{name}: {steps} steps, 400 steps/rev, 2 settle + 1 cycle")
        for key, out in best.items():
            line = f"  {key:17s} {out[0] * 1e3:8.1f} ms {out[0] / steps * 1e6:8.2f} us/step"
            line += f"  crank-1 speed at the end {out[1]:.9f} rad/s"
            if out[2] is not None:
                line += f"  {out[2].newton_iterations / out[2].steps:.2f} Newton it/step"
            print(line)
        if exudyn_available:
            for key in ("cranksim", "cranksim+recover"):
                ratios[(name, key)] = best[key][0] / best["exudyn"][0]
                print(f"  ratio {key} / exudyn: {ratios[(name, key)]:.3f}"
                      f"  (speeds differ by {abs(best[key][1] / best['exudyn'][1] - 1):.1e} relative);"
                      f" / exudyn frozen gas: {best[key][0] / best['exudyn frozen gas'][0]:.3f}")
        wall = min(_timed(lambda name=name: run_mbs(preset(name))) for _ in range(REPEATS))
        print(f"  run_mbs (analytic start, recovery, resampling) {wall * 1e3:8.1f} ms")
    return ratios


def _timed(call):
    t0 = time.perf_counter()
    result = call()
    assert result.ok, result.message
    return time.perf_counter() - t0


def long_runs():
    spec = preset("thesis-2cyl-gas")
    t0 = time.perf_counter()
    result = run_mbs(spec, MbsOptions(settle_cycles=0, cycles=50))
    wall = time.perf_counter() - t0
    assert result.ok, result.message
    print(f"thesis-2cyl-gas 100 revolutions: {wall:.2f} s wall ({result.scalars['solve_wall_s']:.2f} s solve),"
          f" mean speed {result.scalars['mean_speed_rpm']:.4f} rpm")
    t0 = time.perf_counter()
    runup = run_mbs_runup(spec, RunupOptions(steps_per_rev_at_start=800))
    wall = time.perf_counter() - t0
    assert runup.ok, runup.message
    s = runup.scalars
    print(f"thesis-2cyl-gas run-up 1000-7000 rpm (RunupOptions defaults): {wall:.2f} s wall,"
          f" {s['steps']} steps ({s['solve_wall_s'] / s['steps'] * 1e6:.2f} us/step),"
          f" peak section moment amplitude {s['section_moment_amplitude_max_nm'][0]:.0f} Nm at"
          f" {s['section_moment_peak_speed_rpm'][0]:.0f} rpm (thesis: 20 minutes)")


def main():
    try:
        import exudyn

        version = exudyn.__version__
    except ImportError:
        version = None
    print(f"exudyn: {version or 'not installed: skipped'}")
    steady_state(version is not None)
    long_runs()


if __name__ == "__main__":
    main()
