"""Result export: the series of a result JSON as a CSV table."""

import csv
import io


def _flatten(series: dict, prefix: str = ""):
    """(name, value) pairs with nested mappings (a comparison's ``models``) as ``model.name``."""
    for name, value in series.items():
        if isinstance(value, dict):
            inner = name if name != "models" else ""
            yield from _flatten(value, f"{prefix}{inner}." if inner else prefix)
        else:
            yield f"{prefix}{name}", value


def series_columns(result: dict) -> dict[str, list]:
    """Flat columns of a result's series: arrays by name, lists of arrays as ``name_1..``, cylinders as
    ``cyl1_<name>``. Only columns as long as the first one (the grid) are kept."""
    series = result.get("series", {})
    columns: dict[str, list] = {}
    for name, value in _flatten(series):
        if name == "cylinders":
            for k, cylinder in enumerate(value, start=1):
                for sub, array in cylinder.items():
                    columns[f"cyl{k}_{sub}"] = array
        elif value and isinstance(value[0], list):
            for k, array in enumerate(value, start=1):
                columns[f"{name}_{k}"] = array
        elif value and isinstance(value[0], int | float):
            columns[name] = value
    if not columns:
        return {}
    length = len(next(iter(columns.values())))
    return {k: v for k, v in columns.items() if len(v) == length}


def result_csv(result: dict) -> str:
    """The series of a result as CSV text with a header row."""
    columns = series_columns(result)
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(columns)
    writer.writerows(zip(*columns.values(), strict=True))
    return out.getvalue()
