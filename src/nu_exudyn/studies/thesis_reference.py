"""The thesis's stated numbers, ``vehicle/thesis_reference.csv`` (the one reference table), as rows.

Read here, below the report, because studies mark their own rows with the thesis's value (manoeuvres)."""
import csv

from ..paths import vehicle_dir


def load_reference(path=None) -> list[dict]:
    path = path or vehicle_dir() / "thesis_reference.csv"
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))
