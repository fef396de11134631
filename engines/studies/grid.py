"""The grid of a sweep: parameter values (lists and ranges), parameter paths into the description, points.

A path names a declared field of the description (``"flywheel.inertia_kgm2"``, ``"cylinders[0].tdc_deg"``);
values are a list, ``{"from", "to", "step"}`` or ``{"start", "stop", "num"}``; the grid is their product.
"""

from __future__ import annotations

import math
import re
from itertools import product

import numpy as np

from engines.description import fields as fd
from engines.description.cranktrain import Cranktrain
from engines.description.errors import SpecError

MAX_POINTS = 20000  # Most points one sweep runs.

_PATH_PART = re.compile(r"^([A-Za-z_][A-Za-z0-9_]*)((?:\[\d+\])*)$")



def expand_values(path: str, values) -> list:
    """The values of one parameter: a list, ``{"from", "to", "step"}`` or ``{"start", "stop", "num"}``."""
    where = f"options.parameters.{path}"
    if isinstance(values, list | tuple):
        if not values:
            raise SpecError(where, "must hold at least one value")
        return list(values)
    if isinstance(values, dict):
        keys = set(values)
        if keys == {"from", "to", "step"}:
            lo, hi, step = (_finite(f"{where}.{k}", values[k]) for k in ("from", "to", "step"))
            if step <= 0 or hi < lo:
                raise SpecError(where, f"needs step > 0 and to >= from, got from={lo:g} to={hi:g} step={step:g}")
            count = int(math.floor((hi - lo) / step * (1 + 1e-12) + 1e-9)) + 1
            if count > MAX_POINTS:
                raise SpecError(where, f"gives {count} values, more than {MAX_POINTS}")
            return [_tidy(lo + k * step) for k in range(count)]
        if keys == {"start", "stop", "num"}:
            lo, hi = _finite(f"{where}.start", values["start"]), _finite(f"{where}.stop", values["stop"])
            num = values["num"]
            if isinstance(num, bool) or not isinstance(num, int) or not 1 <= num <= MAX_POINTS:
                raise SpecError(f"{where}.num", f"must be an integer in [1, {MAX_POINTS}], got {num!r}")
            return [_tidy(float(v)) for v in np.linspace(lo, hi, num)]
    raise SpecError(where, 'must be a list, {"from", "to", "step"} or {"start", "stop", "num"}')


def _finite(where: str, value) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise SpecError(where, f"must be a finite number, got {value!r}")
    return float(value)


def _tidy(value: float) -> float:
    """Round away the last-bit noise of ``lo + k * step`` (0.30000000000000004 -> 0.3)."""
    return float(f"{value:.12g}")


def _split_path(path: str) -> list:
    if not isinstance(path, str) or not path:
        raise SpecError("options.parameters", f"a parameter path must be a non-empty string, got {path!r}")
    keys: list = []
    for part in path.split("."):
        match = _PATH_PART.match(part)
        if not match:
            raise SpecError(f"options.parameters.{path}", "is not a JSON path like 'flywheel.inertia_kgm2'"
                                                          " or 'cylinders[1].firing_deg'")
        keys.append(match.group(1))
        keys += [int(i) for i in re.findall(r"\[(\d+)\]", match.group(2))]
    return keys


def check_path(path: str) -> None:
    """SpecError naming ``options.parameters.<path>`` unless ``path`` names a declared field of the description
    (objects by name, lists of objects and per-section lists by ``[index]``); indices are checked against the
    description itself when the points are made (:func:`set_path`)."""
    where = f"options.parameters.{path}"
    keys = _split_path(path)
    cls, info = Cranktrain, None
    for depth, key in enumerate(keys):
        if isinstance(key, int):
            if info is None or info.kind not in ("objects", "numbers") or isinstance(keys[depth - 1], int):
                raise SpecError(where, f"[{key}]: only a list of objects or of numbers takes an index")
            cls = info.cls if info.kind == "objects" else None
            continue
        if cls is None:
            raise SpecError(where, f"'{key}': {keys[depth - 1]!r} has no fields")
        declared = {f.name: i for f, i in fd.declared(cls)}
        if key not in declared:
            raise SpecError(where, f"'{key}' is not a field of {cls.__name__}; fields: {', '.join(declared)}")
        info = declared[key]
        cls = info.cls if info.kind == "object" else None
        if info.kind == "objects" and depth + 1 < len(keys) and not isinstance(keys[depth + 1], int):
            raise SpecError(where, f"'{key}' is a list: name one item, e.g. {key}[0]")


def grid_size(parameters) -> int:
    """Points of the full grid of ``{path: values}`` (every path and its values checked, nothing expanded)."""
    if not isinstance(parameters, dict) or not parameters:
        raise SpecError("options.parameters", "must be an object {path: values} with at least one path")
    for path in parameters:
        _split_path(path)
        check_path(path)
    return math.prod(len(expand_values(p, v)) for p, v in parameters.items())


def set_path(data: dict, path: str, value) -> None:
    """Set ``path`` (``a.b[1].c``) in the JSON form ``data``; SpecError when the path does not exist.

    A missing last key of an object is created (optional fields such as ``flywheel.stiffness_nm_per_rad``
    or ``load.moment_nm`` are left out of the JSON form when unset)."""
    keys = _split_path(path)
    node = data
    for depth, key in enumerate(keys):
        last = depth == len(keys) - 1
        if isinstance(key, int):
            if not isinstance(node, list) or key >= len(node):
                raise SpecError(f"options.parameters.{path}", f"index [{key}] does not exist in the description")
        elif not isinstance(node, dict) or (key not in node and not last):
            raise SpecError(f"options.parameters.{path}", f"'{key}' does not exist in the description")
        if last:
            node[key] = value
        else:
            node = node[key]


def grid_points(parameters: dict) -> list[dict]:
    """The full grid of ``{path: values}`` as a list of ``{path: value}``, the first path varying slowest."""
    if not isinstance(parameters, dict) or not parameters:
        raise SpecError("options.parameters", "must be an object {path: values} with at least one path")
    paths = list(parameters)
    axes = [expand_values(p, parameters[p]) for p in paths]
    count = math.prod(len(a) for a in axes)
    if count > MAX_POINTS:
        raise SpecError("options.parameters", f"the grid has {count} points, more than {MAX_POINTS}")
    return [dict(zip(paths, combo, strict=True)) for combo in product(*axes)]
