"""Per-job work limit: the integrator steps a job would take, estimated from its options.

Recognised option patterns (read from the parsed options, so defaults count):

- ``steps_per_rev`` x revolutions, the revolutions from ``revolutions``, or from
  ``settle_cycles + cycles`` working cycles (720 deg four-stroke), or from ``duration_s`` /
  ``end_time_s`` at the nominal speed, or for a run-up from ``speed_from_rpm``, ``speed_to_rpm`` and
  ``rate_rpm_per_s``;
- ``time_step_s`` (or ``dt_s``) with ``duration_s`` (or ``end_time_s``);
- explicit ``steps`` / ``n_steps``;
- speed sweeps: ``(speed_to_rpm - speed_from_rpm) / speed_step_rpm`` points.

A job whose estimate exceeds ``CRANKSIM_MAX_STEPS`` is refused with 422 naming the option.
"""

import math


def _num(options, name: str) -> float | None:
    value = getattr(options, name, None)
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        return None
    return float(value)


def _revolutions(spec, options) -> tuple[float, str] | None:
    revs = _num(options, "revolutions")
    if revs:
        return revs, "revolutions"
    cycles = [_num(options, n) for n in ("settle_cycles", "cycles")]
    if any(c is not None for c in cycles):
        total = sum(c or 0.0 for c in cycles)
        names = " + ".join(n for n, c in zip(("settle_cycles", "cycles"), cycles, strict=True) if c is not None)
        return total * spec.cycle_deg / 360.0, f"({names}) x {spec.cycle_deg / 360.0:g} rev"
    for name in ("duration_s", "end_time_s"):
        t = _num(options, name)
        if t:
            return t * spec.speed_rpm / 60.0, f"{name} x speed"
    lo, hi, rate = (_num(options, n) for n in ("speed_from_rpm", "speed_to_rpm", "rate_rpm_per_s"))
    if lo is not None and hi is not None and rate:
        return abs(hi - lo) / abs(rate) * (lo + hi) / 120.0, "run-up revolutions"
    return None


def estimate_steps(spec, options) -> tuple[float, str, str] | None:
    """``(steps, option path, how it was estimated)`` for the largest recognisable estimate, or None."""
    found = []
    per_rev = _num(options, "steps_per_rev")
    revs = _revolutions(spec, options)
    if per_rev and revs:
        found.append((per_rev * revs[0], "options.steps_per_rev",
                      f"steps_per_rev x revolutions = {per_rev:g} x {revs[0]:g} ({revs[1]})"))
    dt = _num(options, "time_step_s") or _num(options, "dt_s")
    duration = _num(options, "duration_s") or _num(options, "end_time_s")
    if dt and duration:
        found.append((duration / dt, "options.time_step_s", f"duration / time step = {duration:g} / {dt:g}"))
    for name in ("steps", "n_steps"):
        n = _num(options, name)
        if n:
            found.append((n, f"options.{name}", f"{name} = {n:g}"))
    lo, hi, step = (_num(options, n) for n in ("speed_from_rpm", "speed_to_rpm", "speed_step_rpm"))
    if lo is not None and hi is not None and step:
        found.append((abs(hi - lo) / abs(step) + 1, "options.speed_step_rpm",
                      f"speed points = |{hi:g} - {lo:g}| / {step:g} + 1"))
    return max(found, key=lambda f: f[0]) if found else None


def check_steps(spec, options, max_steps: int) -> tuple[str, str] | None:
    """``(path, message)`` if the job's estimated steps exceed ``max_steps``, else None."""
    estimate = estimate_steps(spec, options)
    if estimate is None or estimate[0] <= max_steps:
        return None
    steps, path, how = estimate
    return path, f"the job would take about {steps:.3g} steps ({how}), more than CRANKSIM_MAX_STEPS = {max_steps:g}"
