"""Numbers typed in from the paper, with provenance: the files of ``data/paper/``.

Each file records the figure or page it comes from (see ``data/README.md``). Notebooks set
these beside the computed results in their "compared with the paper" cells.
"""
from __future__ import annotations

import csv
import json
from pathlib import Path

DATA_DIR = Path(__file__).resolve().parent.parent / "data" / "paper"


def path(name):
    """Path of ``data/paper/name``; a clear error if it is missing."""
    p = DATA_DIR / name
    if not p.is_file():
        available = ", ".join(sorted(f.name for f in DATA_DIR.glob("*"))) if DATA_DIR.is_dir() else "none"
        raise FileNotFoundError(f"data/paper/{name} not found (available: {available})")
    return p


def load(name):
    """Load ``data/paper/name``: JSON as a dict, CSV (``#`` comment lines allowed) as a list of dicts."""
    p = path(name)
    if p.suffix == ".json":
        return json.loads(p.read_text())
    if p.suffix == ".csv":
        lines = [line for line in p.read_text().splitlines() if line and not line.startswith("#")]
        return list(csv.DictReader(lines))
    raise ValueError(f"name = {name!r}: unsupported file type {p.suffix!r} (use .json or .csv)")
