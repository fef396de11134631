"""What a model run will cost before it runs: integrator steps, peak memory, points.

Every model of :data:`engines.models.MODELS` has an estimate ``estimate_cost(spec, options) -> Cost`` next to
it (its module, or the ``cost`` its table entry names), computed from the parsed options and the description
in milliseconds, without running the model. The job service compares the estimate with its limits before a
job is queued (:mod:`backend.jobs.limits`); the engines know their own cost, the service only the limits.

Honesty rule: each estimate is within a factor of about two of what a real small run measures (steps
counted by the integrator, peak bytes traced by ``tracemalloc``); the tests of each model check it.
``bytes`` is the peak of the arrays the run holds at once; ``values`` the numbers its result reports, which
the service's JSON encoding holds several times over (:data:`ENCODED_BYTES_PER_VALUE`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

FLOAT_BYTES = 8  # One float64.
COMPLEX_BYTES = 16  # One complex128.
ENCODED_BYTES_PER_VALUE = 96  # A reported number at the encoder's peak: the array's 8 bytes, the JSON list's
# float object and slot (32), its text (about 20) and the copies on the way (measured 74-146).


@dataclass(frozen=True)
class Cost:
    """The estimated cost of one run.

    steps : integrator time steps (0 for models that do not integrate in time)
    bytes : peak bytes of the arrays the run holds at once
    values : numbers in the result (series and per-cylinder series)
    note : how the numbers were estimated, for messages ("1282 steps/rev x 6 rev x 3 runs")
    steps_options, bytes_options : the option paths ("options.steps_per_rev") that drive each figure, the one
        to change first; a refusal names them
    points : model runs the job makes (a sweep's grid; 1 otherwise)
    per_point : the cost of the costliest point of a sweep (None otherwise)
    """

    steps: float = 0.0
    bytes: float = 0.0
    values: float = 0.0
    note: str = ""
    steps_options: tuple[str, ...] = ()
    bytes_options: tuple[str, ...] = ()
    points: int = 1
    per_point: Cost | None = field(default=None, compare=False)

    @property
    def peak_bytes(self) -> float:
        """The larger of the run's arrays and its encoded result."""
        return max(self.bytes, self.values * ENCODED_BYTES_PER_VALUE)


def total(costs: list[Cost], note: str = "") -> Cost:
    """Several runs one after another in one process: steps add up, the memory peak is the largest one."""
    steps = sum(c.steps for c in costs)
    biggest = max(costs, key=lambda c: c.peak_bytes)
    stepper = max(costs, key=lambda c: c.steps)
    return Cost(steps=steps, bytes=max(c.bytes for c in costs), values=sum(c.values for c in costs),
                note=note or "; ".join(c.note for c in costs if c.note),
                steps_options=stepper.steps_options, bytes_options=biggest.bytes_options)


def grid_values(points: int, series: int) -> float:
    """Numbers of ``series`` curves over ``points`` grid points."""
    return float(points) * float(series)


# ---------------------------------------------------------------------------------------------- fallback


def _num(options, name: str) -> float | None:
    value = getattr(options, name, None)
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        return None
    return float(value)


def generic_estimate(spec, options) -> Cost:
    """Steps from option names alone, for a model without its own estimate (e.g. a test model).

    Recognised: ``steps_per_rev`` x ``revolutions``, or x ``settle_cycles + cycles`` working cycles;
    ``duration_s`` / ``time_step_s``; ``steps``. No memory estimate (0 bytes)."""
    found = [Cost()]
    per_rev = _num(options, "steps_per_rev")
    revs = _num(options, "revolutions")
    if revs is None and any(_num(options, n) is not None for n in ("settle_cycles", "cycles")):
        revs = sum(_num(options, n) or 0.0 for n in ("settle_cycles", "cycles")) * spec.cycle_deg / 360.0
    if per_rev and revs:
        found.append(Cost(steps=per_rev * revs, note=f"steps_per_rev x revolutions = {per_rev:g} x {revs:g}",
                          steps_options=("options.steps_per_rev",)))
    dt, duration = _num(options, "time_step_s"), _num(options, "duration_s")
    if dt and duration:
        found.append(Cost(steps=duration / dt, note=f"duration / time step = {duration:g} / {dt:g}",
                          steps_options=("options.time_step_s",)))
    steps = _num(options, "steps")
    if steps:
        found.append(Cost(steps=steps, note=f"steps = {steps:g}", steps_options=("options.steps",)))
    return max(found, key=lambda c: c.steps)
