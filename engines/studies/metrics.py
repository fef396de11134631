"""The metrics a sweep collects per point: built-in ones (:data:`METRICS`) or any scalar of the model's result."""

from __future__ import annotations

import math

import numpy as np

METRICS = (  # Built-in metrics; any other name is looked up among the model's scalars.
    "cyclic_irregularity",
    "free_force_amplitude",
    "torque_amplitude",
    "section_moment_amplitudes",
    "differences",
)



def number(value):
    """A JSON-safe number: floats that are not finite become None."""
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, bool) or value is None:
        return value
    if isinstance(value, int | float):
        return float(value) if math.isfinite(value) else None
    return value


def _lookup(scalars: dict, name: str, model: str):
    """A scalar by name; a dotted name reaches into nested scalars; compare falls back to its MBS scalars."""
    node = scalars
    for part in name.split("."):
        if not isinstance(node, dict) or part not in node:
            node = None
            break
        node = node[part]
    if node is None and model == "compare" and isinstance(scalars.get("mbs"), dict):
        return _lookup(scalars["mbs"], name, "")
    return node


def _columns(name: str, value) -> dict:
    if isinstance(value, list | tuple):
        if all(isinstance(v, int | float | np.generic) for v in value):
            return {f"{name}_{k}": number(v) for k, v in enumerate(value, start=1)}
        return {}
    if isinstance(value, int | float | np.generic) or value is None:
        return {name: number(value)}
    return {}


def collect_metrics(result: dict, metrics) -> tuple[dict, list[str]]:
    """Metric columns of one result (its JSON form), and the names that the result does not have."""
    scalars, model = result.get("scalars", {}), result.get("model", "")
    out, missing = {}, []

    def get(name):
        value = _lookup(scalars, name, model)
        if value is None:
            missing.append(name)
        return value

    for name in metrics:
        if name == "free_force_amplitude":
            for direction in ("vertical", "horizontal"):
                key = f"free_force_{direction}_amplitude_n"
                out[key] = number(_lookup(scalars, key, model))
            if out["free_force_vertical_amplitude_n"] is None:
                missing.append(name)
        elif name == "torque_amplitude":
            top, bottom = _lookup(scalars, "torque_max_nm", model), _lookup(scalars, "torque_min_nm", model)
            out["torque_amplitude_nm"] = number(0.5 * (top - bottom)) if top is not None else None
            if top is None:
                missing.append(name)
        elif name == "section_moment_amplitudes":
            value = get("section_moment_amplitude_nm")
            out.update(_columns("section_moment_amplitude_nm", value if value is not None else []))
        elif name == "differences":
            for item in scalars.get("differences", []):
                out[f"{item['quantity']}_relative_difference"] = number(item.get("relative_difference"))
                out[f"{item['quantity']}_mbs_amplitude"] = number(item.get("mbs_amplitude"))
        else:
            value = get(name)
            columns = _columns(name, value)
            if value is not None and not columns:
                missing.append(name)
            out.update(columns or {name: None})
    return out, missing
