"""Result export: the series of a result JSON as a CSV table (cells neutralised, :mod:`engines.core.csvsafe`)."""

import io

from engines.core import csvsafe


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


def rows_table(result: dict) -> tuple[list[str], list[list]] | None:
    """Header and rows of a result that carries a table in ``scalars.rows`` (a sweep), else None.

    Columns in the order of ``scalars.columns`` when given, then any others in order of appearance;
    a missing value (a failed point's metric) is an empty cell."""
    rows = result.get("scalars", {}).get("rows")
    if not isinstance(rows, list) or not rows or not all(isinstance(r, dict) for r in rows):
        return None
    header = [c for c in result["scalars"].get("columns", []) if isinstance(c, str)]
    for row in rows:
        header += [k for k in row if k not in header]
    return header, [["" if row.get(k) is None else row.get(k) for k in header] for row in rows]


def result_csv(result: dict) -> str:
    """The series of a result as CSV text with a header row; a sweep's rows table for a sweep result."""
    table = rows_table(result)
    if table is not None:
        out = io.StringIO()
        writer = csvsafe.writer(out, lineterminator="\n")
        writer.writerow(table[0])
        writer.writerows(table[1])
        return out.getvalue()
    columns = series_columns(result)
    out = io.StringIO()
    writer = csvsafe.writer(out, lineterminator="\n")
    writer.writerow(columns)
    writer.writerows(zip(*columns.values(), strict=True))
    return out.getvalue()
