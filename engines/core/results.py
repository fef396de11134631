"""The result every model returns: named scalars and series on one grid, plus status.

JSON form (a public contract): ``{"model", "status", "message", "warnings", "spec", "scalars",
"series": {"shaft_deg", ..., "cylinders": [{...}, ...]}}``. Names carry their units
(``free_force_vertical_n``, ``torque_nm``). A list of arrays (``section_moment_nm``) holds one
array per crankshaft section.
"""

from dataclasses import dataclass, field

import numpy as np

from engines.description.cranktrain import Cranktrain, to_dict

STATUSES = ("succeeded", "failed", "cancelled")  # Final states of a model run.


def _plain(value):
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_plain(v) for v in value]
    return value


def non_finite_names(values: dict, prefix: str = "") -> list[str]:
    """Names of the entries of a (nested) result mapping that hold NaN or infinity."""
    bad = []
    for name, value in values.items():
        path = f"{prefix}{name}"
        if isinstance(value, dict):
            bad += non_finite_names(value, f"{path}.")
        elif isinstance(value, list | tuple) and value and isinstance(value[0], dict):
            for i, item in enumerate(value):
                bad += non_finite_names(item, f"{path}[{i}].")
        elif value is not None:
            try:
                numbers = np.asarray(value, dtype=float)
            except (TypeError, ValueError):
                continue
            if not np.all(np.isfinite(numbers)):
                bad.append(path)
    return bad


@dataclass
class ModelResult:
    """Output of one model run.

    Attributes
    ----------
    model : name of the model, e.g. ``"kinetostatic"``
    spec : the normalised description the model ran on
    scalars : named numbers (units in the name) and small lists (e.g. ``natural_frequencies_hz``)
    series : arrays on a common grid (``shaft_deg`` or ``speed_rpm``); values are arrays or lists of arrays
    cylinders : one mapping of per-cylinder arrays per cylinder (reported under ``series.cylinders``)
    status, message : ``"succeeded"``, or ``"failed"`` / ``"cancelled"`` with the reason
    warnings : conditions the user should know about that did not stop the run
    """

    model: str
    spec: Cranktrain
    scalars: dict = field(default_factory=dict)
    series: dict = field(default_factory=dict)
    cylinders: list = field(default_factory=list)
    status: str = "succeeded"
    message: str = ""
    warnings: list = field(default_factory=list)

    @property
    def ok(self) -> bool:
        return self.status == "succeeded"

    def to_dict(self) -> dict:
        """The JSON-ready form (lists and floats only)."""
        series = {k: _plain(v) for k, v in self.series.items()}
        if self.cylinders:
            series["cylinders"] = [_plain(c) for c in self.cylinders]
        return {
            "model": self.model,
            "status": self.status,
            "message": self.message,
            "warnings": list(self.warnings),
            "spec": to_dict(self.spec),
            "scalars": _plain(self.scalars),
            "series": series,
        }


def failed(model: str, spec: Cranktrain, message: str, **partial) -> ModelResult:
    """A failed run: the reason, and whatever was computed before the failure."""
    return ModelResult(model=model, spec=spec, status="failed", message=message, **partial)
