"""Cost per step of the cranktrain MBS over the engine size (issue 19): the code of before against today's.

Run: ``.venv/bin/python -m bench.bench_mbs_scaling``. Engines with the thesis geometry and masses of
thesis-4cyl-gas (gas force, mean-gas load, default crankshaft sections), 400 steps/rev, 2 revolutions
from the rigid-shaft start, compiled path, default Newton tolerance:

- inline engines of 1, 2, 4, 6, 8, 12 and 16 cylinders, one throw per cylinder, even firing;
- V8, V12 and V16 with shared pins (two rods side by side on each of n/2 throws, banks at +-360/n deg,
  even firing).

Columns, all measured in the same run, interleaved (each repeat runs every engine: old, dense, banded),
best of REPEATS, in two clocks: the process's CPU time (what a run costs, without the slices the other jobs on the
2 shared cores take from it) and wall-clock time. Neither filters out co-runners that share the caches and the
memory bandwidth, so a run that looks off is to be repeated; the load after each repeat is printed. The old
code runs with BLAS on one thread: its consistent start factorized the N x N matrix by dense LAPACK, which from
about N = 150 on (16 cylinders, V16) starts OpenBLAS threads that spin for ~0.1 s beside the integration (0.09 s
of CPU per run at 16 cylinders, measured per thread; on loaded cores wall time too: up to 489 instead of 84 us per
step). Today's start factorizes in the band layout (``generalized_alpha.augmented_solve``), which does not; so
the old column is its single-thread cost, not inflated by that.

- ``old``: the code when issue 19 was filed (``BASELINE_COMMIT``, the parent of its first commit: dense LU,
  every Newton iteration evaluating the derivative blocks), unpacked with ``git archive`` into a directory of
  its own under the temporary directory (its numba cache beside it, compiled once and kept between runs), run
  in a subprocess whose ``engines`` is that tree. It integrates the very system today's code builds
  (``MultibodySystem`` pickled across: the same bodies, joints and forces, assembled by the old code), so the
  columns differ by the solver alone; the old code takes the same Newton iterations and factorizations and
  ends at the same state (printed). Without the git history (or git) the column is left out, with a message.
- ``dense``, ``banded``: today's solver (residual-only iterations) in either layout of the iteration matrix;
- ``auto``: the layout ``structure.choose_layout`` picks (one of the two columns before it), and the ratio
  old / auto.

The growth exponent is the least-squares slope of log(cost) over log(cylinders) of the inline engines from
4 to 16. ``--quick`` measures 1 revolution, best of 2 (a smoke run). ``--calibrate`` times instead the LU kernels
of ``engines.mbs.banded`` on the real iteration matrices of these engines in every candidate layout of
``structure.layout_candidates`` (and dense), prints them next to the cost model of ``structure.layout_cost``
and fits its constants ``SOLVE_NS`` and ``FACTOR_NS`` again. ``--compile`` measures the cold compilation of the
kernels (each time into an empty ``NUMBA_CACHE_DIR``), the old code's and today's, alternating.
"""

from __future__ import annotations

import io
import json
import math
import os
import pickle
import subprocess
import sys
import tarfile
import tempfile
import time
from pathlib import Path

import numpy as np

INLINE = (1, 2, 4, 6, 8, 12, 16)
V_ENGINES = (8, 12, 16)
STEPS_PER_REV = 400
REVOLUTIONS = 2
REPEATS = 9  # best of
LAYOUTS = ("dense", "banded")
BASELINE_COMMIT = "84c8de6^"  # issue 19's first commit is 84c8de6: its parent is the code the issue measured
REPO = Path(__file__).resolve().parent.parent
WORKER_FLAG = "--baseline-worker"
BLAS_THREADS = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")  # one BLAS thread for the old code


def inline_engine(n):
    """thesis-4cyl-gas with n cylinders in line, firing evenly over the 720-degree cycle."""
    from engines.description.cranktrain import Crankshaft, Cylinder
    from engines.presets import preset

    cylinders = []
    for k in range(n):
        firing = (360.0 + 720.0 * k / n) % 720.0
        cylinders.append(Cylinder(tdc_deg=firing % 360.0, firing_deg=firing, bank_deg=0.0, axial_position_m=0.09 * k))
    return preset("thesis-4cyl-gas").with_changes(name=f"inline {n}", cylinders=tuple(cylinders),
                                                  crankshaft=Crankshaft())


def v_engine(n):
    """thesis-4cyl-gas as a V of n cylinders with shared pins: n/2 throws 1440/n deg apart, banks at -+360/n
    deg (a 720/n-degree V), the rods 12 mm either side of the throw; firing every 720/n deg."""
    from engines.description.cranktrain import Crankshaft, Cylinder, Throw
    from engines.presets import preset

    bank = 360.0 / n
    throws, cylinders = [], []
    for j in range(n // 2):
        base = 1440.0 * j / n
        throws.append(Throw(angle_deg=base % 360.0, axial_position_m=round(0.09 * j, 6)))
        cylinders.append(Cylinder(firing_deg=(base - bank) % 720.0, bank_deg=-bank, throw=j,
                                  axial_position_m=round(0.09 * j + 0.012, 6)))
        cylinders.append(Cylinder(firing_deg=(base + bank + 360.0) % 720.0, bank_deg=bank, throw=j,
                                  axial_position_m=round(0.09 * j - 0.012, 6)))
    return preset("thesis-4cyl-gas").with_changes(name=f"V{n}", cylinders=tuple(cylinders), throws=tuple(throws),
                                                  crankshaft=Crankshaft())


def engines_to_measure():
    """``[(label, cylinders, spec)]``: the inline engines, then the V engines."""
    return ([(f"I{n}", n, inline_engine(n)) for n in INLINE] + [(f"V{n}", n, v_engine(n)) for n in V_ENGINES])


def exponent(counts, costs):
    return float(np.polyfit(np.log(counts), np.log(costs), 1)[0])


# ---- the code of before, in a subprocess ------------------------------------------------------------------
def baseline_tree():
    """``(directory, message)``: the tree of ``BASELINE_COMMIT`` (only ``engines/``), unpacked once under the
    temporary directory; ``(None, why)`` when the git history is not at hand."""
    try:
        sha = subprocess.run(["git", "-C", str(REPO), "rev-parse", "--verify", "--quiet",
                              f"{BASELINE_COMMIT}^{{commit}}"], capture_output=True, text=True, timeout=60)
    except (OSError, subprocess.SubprocessError) as exc:
        return None, f"git is not available ({exc})"
    if sha.returncode != 0 or not sha.stdout.strip():
        return None, f"commit {BASELINE_COMMIT} is not in the git history of {REPO} (a copy without history?)"
    sha = sha.stdout.strip()
    target = Path(tempfile.gettempdir()) / f"cranksim-mbs-baseline-{sha[:12]}"
    if (target / "engines" / "mbs" / "compiled.py").exists():
        return target, f"{BASELINE_COMMIT} = {sha[:10]} in {target} (reused)"
    archive = subprocess.run(["git", "-C", str(REPO), "archive", "--format=tar", sha, "engines"], capture_output=True,
                             timeout=120)
    if archive.returncode != 0:
        return None, f"git archive {sha[:10]} failed: {archive.stderr.decode(errors='replace').strip()}"
    staging = Path(tempfile.mkdtemp(prefix=target.name + ".", dir=target.parent))
    with tarfile.open(fileobj=io.BytesIO(archive.stdout)) as tar:
        tar.extractall(staging, filter="data")
    try:
        staging.rename(target)
    except OSError:  # another run unpacked it meanwhile
        pass
    return target, f"{BASELINE_COMMIT} = {sha[:10]} unpacked into {target}"


class Baseline:
    """The worker process (``WORKER_FLAG``) that runs the old code: ``time(index)`` runs case ``index``."""

    def __init__(self, tree, cases):
        self.file = tempfile.NamedTemporaryFile(suffix=".pkl", delete=False)
        pickle.dump(cases, self.file)
        self.file.close()
        env = dict(os.environ, PYTHONPATH=str(tree), CRANKSIM_NUMBA="1")
        for name in BLAS_THREADS:  # the old code's dense LU of the start would leave OpenBLAS threads spinning
            env.setdefault(name, "1")
        self.proc = subprocess.Popen([sys.executable, str(Path(__file__).resolve()), WORKER_FLAG, self.file.name],
                                     cwd=str(tree), env=env, stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
        self.ready = self._reply()

    def _reply(self):
        line = self.proc.stdout.readline()
        if not line:
            raise RuntimeError(f"the baseline worker ended (exit code {self.proc.wait()})")
        return json.loads(line)

    def time(self, index):
        self.proc.stdin.write(f"{index}\n")
        self.proc.stdin.flush()
        return self._reply()

    def close(self):
        try:
            if self.proc.poll() is None:
                self.proc.stdin.write("quit\n")
                self.proc.stdin.flush()
                self.proc.wait(timeout=60)
        finally:
            os.unlink(self.file.name)


def baseline_worker(path):
    """Worker loop (runs under the old tree): compile / load, then one timed run per index read from stdin."""
    import engines
    from engines.mbs import simulate

    if not str(Path(engines.__file__).resolve()).startswith(str(Path.cwd().resolve())):
        raise SystemExit(f"the baseline worker imported {engines.__file__}, not the old tree in {Path.cwd()}")
    with open(path, "rb") as f:
        cases = pickle.load(f)
    assemblies = [system.assemble() for system, _, _ in cases]
    t0 = time.perf_counter()
    for asm, (_, _, step) in zip(assemblies, cases, strict=True):
        simulate(asm, 5 * step, step, path="compiled")  # compile / load, warm
    print(json.dumps({"warm_s": time.perf_counter() - t0}), flush=True)
    for line in sys.stdin:
        if line.strip() == "quit":
            break
        k = int(line)
        _, t_end, step = cases[k]
        wall, cpu = time.perf_counter(), time.process_time()
        res = simulate(assemblies[k], t_end, step, path="compiled")
        cpu, wall = time.process_time() - cpu, time.perf_counter() - wall
        s = res.stats
        print(json.dumps({"wall": wall, "cpu": cpu, "status": res.status, "q": res.q[-1].tolist(),
                          "stats": [s.steps, s.newton_iterations, s.factorizations]}), flush=True)


# ---- cold compilation (--compile) ------------------------------------------------------------------------
COMPILE_FLAG = "--compile-worker"
COMPILE_PRESET = "thesis-2cyl-gas"  # any cranktrain calls the same kernels


def compile_worker(path):
    """Under a fresh ``NUMBA_CACHE_DIR``: the first run with consistent reactions (``advance``, ``_recover``,
    ``_reactions``, what ``cranksim warm`` compiles) and the first batch run (``advance_batch``), timed."""
    import engines
    from engines.mbs import simulate, simulate_batch

    print(f"engines from {Path(engines.__file__).parent}", file=sys.stderr)
    with open(path, "rb") as f:
        system, step = pickle.load(f)
    asm = system.assemble()
    t0 = time.perf_counter()
    simulate(asm, 5 * step, step, path="compiled", recover_multipliers=True)
    t1 = time.perf_counter()
    simulate_batch([asm, asm], 5 * step, step)
    print(json.dumps({"run": t1 - t0, "batch": time.perf_counter() - t1}), flush=True)


def compile_times(repeats=2):
    """Cold compilation of the MBS kernels, the code of before against today's (alternating, best of ``repeats``)."""
    from engines.cranktrain_mbs import MbsOptions, build_model
    from engines.presets import preset

    tree, message = baseline_tree()
    print(f"old code: {message if tree else 'NOT MEASURED: ' + message}")
    spec = preset(COMPILE_PRESET)
    case = (build_model(spec, spec.omega_rad_s, MbsOptions()).system, 60.0 / spec.speed_rpm / STEPS_PER_REV)
    trees = {"old": tree, "today": REPO} if tree else {"today": REPO}
    best = {name: {"run": math.inf, "batch": math.inf} for name in trees}
    with tempfile.TemporaryDirectory() as scratch:
        path = Path(scratch) / "case.pkl"
        path.write_bytes(pickle.dumps(case))
        for k in range(repeats):
            for name, root in trees.items():
                cache = Path(scratch) / f"cache-{name}-{k}"
                env = dict(os.environ, PYTHONPATH=str(root), NUMBA_CACHE_DIR=str(cache), CRANKSIM_NUMBA="1")
                out = subprocess.run([sys.executable, str(Path(__file__).resolve()), COMPILE_FLAG, str(path)],
                                     cwd=str(root), env=env, capture_output=True, text=True, check=True)
                times = json.loads(out.stdout.strip().splitlines()[-1])
                for key in best[name]:
                    best[name][key] = min(best[name][key], times[key])
                print(f"  {name:5s} run {times['run']:5.1f} s, batch {times['batch']:5.1f} s"
                      f" (load {os.getloadavg()[0]:.2f})", flush=True)
    for name, b in best.items():
        print(f"{name:5s}: cold compile, first run with consistent reactions {b['run']:.1f} s + first batch"
              f" {b['batch']:.1f} s = {b['run'] + b['batch']:.1f} s (best of {repeats})")


# ---- calibration of the layout cost model (--calibrate) ---------------------------------------------------
def _kernel_timers():
    """Compiled loops that time ``banded.bordered_factor`` (on a fresh copy each time, the copy timed alone
    too) and ``bordered_solve``."""
    from numba import njit

    from engines.mbs import compiled  # noqa: F401 - registers the kernels of banded with numba
    from engines.mbs.banded import bordered_factor, bordered_solve

    @njit
    def copy(AB0, C0, D0, E0, reps):
        AB, C, D, E = AB0.copy(), C0.copy(), D0.copy(), E0.copy()
        for _ in range(reps):
            AB[:], C[:], D[:], E[:] = AB0, C0, D0, E0
        return AB, C, D, E

    @njit
    def factor(AB0, C0, D0, E0, lay, piv, work, reps):
        AB, C, D, E = AB0.copy(), C0.copy(), D0.copy(), E0.copy()
        ok = True
        for _ in range(reps):
            AB[:], C[:], D[:], E[:] = AB0, C0, D0, E0
            ok = bordered_factor(AB, C, D, E, lay, piv, work)
        return ok, AB, C, D, E

    @njit
    def solve(AB, C, D, E, lay, pos, piv, b0, work, reps):
        b = b0.copy()
        for _ in range(reps):
            b[:] = b0
            bordered_solve(AB, C, D, E, lay, pos, piv, b, work)
        return b

    return copy, factor, solve


def _best(fn, args, reps, repeats=5):
    fn(*args, 1)
    best = math.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn(*args, reps)
        best = min(best, time.perf_counter() - t0)
    return best / reps * 1e9


def kernel_times(asm, layout, state, h, timers):
    """``(factor_ns, solve_ns)`` of the iteration matrix of ``asm`` at ``state`` in ``layout``."""
    from engines.mbs.compiled import tables
    from engines.mbs.evaluation import _evaluate, new_work
    from engines.mbs.generalized_alpha import chung_hulbert

    copy, factor, solve = timers
    am, af, beta, gamma = chung_hulbert(0.9)
    bp, gp = h * h * beta * (1 - af) / (1 - am), h * gamma * (1 - af) / (1 - am)
    N = layout.size
    AB, C, D, E = layout.storage()
    pos, lay = layout.pos.copy(), layout.lay()
    work = new_work(asm.n, asm.c_par.shape[1], asm.f_par.shape[1])
    _evaluate(*tables(asm), *state, 0.0, bp, gp, np.zeros(N), (AB, C, D, E, pos, lay), True, True, work)
    piv, scratch = np.zeros(N, dtype=np.int64), np.zeros(N)
    reps = max(20, int(2e6 / N**2))
    t_factor = (_best(factor, (AB, C, D, E, lay, piv, scratch), reps) - _best(copy, (AB, C, D, E), reps))
    ok, *factors = factor(AB, C, D, E, lay, piv, scratch, 1)
    assert ok, layout.note
    b = np.random.default_rng(0).standard_normal(N)
    return t_factor, _best(solve, (*factors, lay, pos, piv, b, scratch), 10 * reps)


def calibrate():
    """Time the LU kernels on every candidate layout of the bench's engines and fit ``SOLVE_NS``, ``FACTOR_NS``."""
    from scipy.optimize import nnls

    from engines.cranktrain_mbs import MbsOptions, build_model
    from engines.mbs import simulate
    from engines.mbs import structure as st

    timers = _kernel_timers()
    terms, times = [], []
    print(f"load before: {os.getloadavg()[0]:.2f}")
    print(f"{'engine':>6} {'layout':>20} {'factor':>8} {'model':>8} {'solve':>7} {'model':>7}  ns")
    for label, _, spec in engines_to_measure():
        system = build_model(spec, spec.omega_rad_s, MbsOptions()).system
        h = 60.0 / spec.speed_rpm / STEPS_PER_REV
        asm = system.assemble(structure="dense")
        r = simulate(asm, 20 * h, h, path="compiled")
        state = (r.q[-1], r.v[-1], r.a[-1], r.lam[-1])
        for layout in [st.Layout.dense(asm.n + asm.m, "")] + st.layout_candidates(asm):
            t_factor, t_solve = kernel_times(asm, layout, state, h, timers)
            solve, factor = st.cost_terms(layout.nb, layout.kl, layout.ku, layout.k)
            terms.append((solve, factor))
            times.append((t_solve, t_factor))
            shape = f"{layout.nb} ({layout.kl}, {layout.ku}) + {layout.k}"
            print(f"{label:>6} {shape:>20} {t_factor:8.0f} {np.dot(st.FACTOR_NS, factor):8.0f} {t_solve:7.0f}"
                  f" {np.dot(st.SOLVE_NS, solve):7.0f}", flush=True)
    print(f"load after: {os.getloadavg()[0]:.2f}")
    for k, (name, now) in enumerate((("SOLVE_NS", st.SOLVE_NS), ("FACTOR_NS", st.FACTOR_NS))):
        X = np.array([t[k] for t in terms])
        y = np.array([t[k] for t in times])
        fit = nnls(X / y[:, None], np.ones_like(y))[0]
        err = [np.sqrt(np.mean((X @ c / y - 1) ** 2)) for c in (fit, np.array(now))]
        print(f"{name}: fitted ({', '.join(f'{c:.3g}' for c in fit)}), relative error rms {err[0]:.2f};"
              f" the module's ({', '.join(f'{c:.3g}' for c in now)}) {err[1]:.2f}")


# ---- today's code -------------------------------------------------------------------------------------------
CLOCKS = ("cpu", "wall")  # process CPU time (what a run costs, whoever else runs), wall-clock time


def timed(assembly, t_end, step):
    """``({"cpu": s, "wall": s}, result)`` of one compiled run."""
    from engines.mbs import simulate

    wall, cpu = time.perf_counter(), time.process_time()
    res = simulate(assembly, t_end, step, path="compiled")
    spent = {"cpu": time.process_time() - cpu, "wall": time.perf_counter() - wall}
    assert res.status == "success", res.message
    return spent, res


def _verdict(ok):
    return "pass" if ok else "FAIL"


def report(clock, runs, assemblies, best, res, old):
    """The table and the targets in ``clock``'s times; returns ``{engine: {column: us/step}}``."""
    us = {}
    print(f"\n{clock} time per step [us]:")
    print(f"{'engine':>6} {'N':>4} {'old':>7} {'dense':>7} {'banded':>7} {'auto':>7}  old / auto, auto layout: band"
          f" (kl, ku) + border; old vs today")
    for k, (label, system, _, steps) in enumerate(runs):
        auto = system.assemble().layout.kind
        cost = {name: best[k][name][clock] / steps * 1e6 for name in best[k]}
        cost["auto"] = cost[auto]
        us[label] = cost
        band = assemblies[k]["banded"].layout
        same = ""
        if old[k] is not None:
            s = res[k][auto].stats
            q_new = res[k][auto].q[-1]
            dq = np.abs(np.array(old[k]["q"]) - q_new).max() / max(np.abs(q_new).max(), 1e-300)
            equal = old[k]["stats"] == [s.steps, s.newton_iterations, s.factorizations]
            same = f"{'same' if equal else 'DIFFERENT'} iterations, final q to {dq:.1e}"
        ratio = f"{cost['old'] / cost['auto']:5.2f}x" if old[k] is not None else "    -"
        old_text = f"{cost['old']:7.1f}" if old[k] is not None else "      -"
        print(f"{label:>6} {band.size:4d} {old_text} {cost['dense']:7.1f} {cost['banded']:7.1f}"
              f" {cost['auto']:7.1f}  {ratio} {auto:6s} {band.nb} ({band.kl}, {band.ku}) + {band.k}; {same}")
    large = [n for n in INLINE if n >= 4]
    for name in ("old", "auto") if old[0] is not None else ("auto",):
        slope = exponent(large, [us[f"I{n}"][name] for n in large])
        ratio = us["I12"][name] / us["I4"][name]
        print(f"inline, {name:4s}: growth exponent 4-16 cylinders {slope:.2f} (target <= 1.1:"
              f" {_verdict(slope <= 1.1)}),"
              f" 12 / 4 cylinders {ratio:.2f}x (target <= 3.5: {_verdict(ratio <= 3.5)}),"
              f" 16 / 4 {us['I16'][name] / us['I4'][name]:.2f}x")
    if old[0] is not None:
        gain = us["I4"]["old"] / us["I4"]["auto"]
        print(f"4 cylinders: today's auto {gain:.2f}x faster than the code of before (target >= 1.3: "
              f"{_verdict(gain >= 1.3)}); V engines, old / auto: "
              + ", ".join(f"V{n} {us[f'V{n}']['old'] / us[f'V{n}']['auto']:.2f}x" for n in V_ENGINES))
    wrong = [label for label, cost in us.items() if cost["auto"] > 1.05 * min(cost["dense"], cost["banded"])]
    print("auto picks the faster layout (within 5 %) at every size" if not wrong else
          f"auto slower than the other layout by more than 5 % at: {', '.join(wrong)}")
    return us


def main(argv=()):
    from engines.cranktrain_mbs import MbsOptions, build_model
    from engines.mbs.integrator import numba_available

    if not numba_available():
        print("numba not available (or CRANKSIM_NUMBA=0): the compiled path is what this bench measures; skipped")
        return
    quick = "--quick" in argv
    revolutions, repeats = (1, 2) if quick else (REVOLUTIONS, REPEATS)
    print(f"load before: {os.getloadavg()[0]:.2f} {os.getloadavg()[1]:.2f} {os.getloadavg()[2]:.2f} (1, 5, 15 min)")
    cases, runs = [], []
    for label, _, spec in engines_to_measure():
        system = build_model(spec, spec.omega_rad_s, MbsOptions()).system
        step = 60.0 / spec.speed_rpm / STEPS_PER_REV
        steps = revolutions * STEPS_PER_REV
        cases.append((system, steps * step, step))
        runs.append((label, system, step, steps))
    tree, message = baseline_tree()
    baseline = None
    if tree is not None:
        try:
            baseline = Baseline(tree, cases)
            message += f"; compiled / loaded in {baseline.ready['warm_s']:.1f} s"
        except (OSError, RuntimeError, ValueError) as exc:
            message, baseline = f"the baseline worker failed: {exc}", None
    print(f"old code: {message if baseline else 'NOT MEASURED: ' + message}")
    assemblies = [{name: system.assemble(structure=name) for name in LAYOUTS} for _, system, _, _ in runs]
    for (_, _, step, _), layouts in zip(runs, assemblies, strict=True):
        for asm in layouts.values():
            timed(asm, 5 * step, step)  # compile / load
    best = [{name: dict.fromkeys(CLOCKS, math.inf) for name in (*LAYOUTS, "old")} for _ in runs]
    res = [{} for _ in runs]
    old = [None for _ in runs]
    loads = []
    try:
        for _ in range(repeats):  # every engine in each repeat: a burst of load spoils one repeat, not one engine
            for k, (_, _, step, steps) in enumerate(runs):
                spent = {}
                if baseline is not None:
                    old[k] = baseline.time(k)
                    assert old[k]["status"] == "success", old[k]
                    spent["old"] = old[k]
                for name, asm in assemblies[k].items():
                    spent[name], res[k][name] = timed(asm, steps * step, step)
                for name, t in spent.items():
                    for clock in CLOCKS:
                        best[k][name][clock] = min(best[k][name][clock], t[clock])
            loads.append(os.getloadavg()[0])
    finally:
        if baseline is not None:
            baseline.close()
    for k in range(len(runs)):
        assert res[k]["dense"].stats == res[k]["banded"].stats
    print("1-minute load after each repeat: " + " ".join(f"{x:.2f}" for x in loads))
    print(f"load after: {os.getloadavg()[0]:.2f} {os.getloadavg()[1]:.2f} {os.getloadavg()[2]:.2f} (1, 5, 15 min)")
    for clock in CLOCKS:
        report(clock, runs, assemblies, best, res, old)


if __name__ == "__main__":
    if sys.argv[1:2] == [WORKER_FLAG]:
        baseline_worker(sys.argv[2])
    elif sys.argv[1:2] == [COMPILE_FLAG]:
        compile_worker(sys.argv[2])
    elif "--calibrate" in sys.argv:
        calibrate()
    elif "--compile" in sys.argv:
        compile_times()
    else:
        main(sys.argv[1:])
