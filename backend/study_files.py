"""Files of the thesis study on disk (``cranksim study thesis --out DIR``): the engines compute, this writes."""

import csv
import json
from pathlib import Path

from engines.core.csvsafe import safe_row


def write_outputs(out: dict, directory: Path) -> list[Path]:
    """study.json, summary.txt and table14.csv in ``directory``."""
    directory.mkdir(parents=True, exist_ok=True)
    paths = [directory / "study.json", directory / "summary.txt", directory / "table14.csv"]
    paths[0].write_text(json.dumps(out, indent=1, default=float) + "\n")
    paths[1].write_text(out["summary_text"])
    with paths[2].open("w", newline="") as handle:
        keys = ["case", "quantity", "ours", "thesis", "relative_difference", "letters", "mbs_value",
                "kinetostatic_value", "mbs_amplitude"]
        writer = csv.DictWriter(handle, keys, extrasaction="ignore", lineterminator="\n")
        writer.writeheader()
        writer.writerows(safe_row(row) for row in out["table14"])
    return paths
