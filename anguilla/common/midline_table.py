"""Digitised midlines stored as long-format tables: one row per point per frame.

The layout of fishmechr's tables (``data/literature/fishmechr-lamprey-trial.csv``) and of most
tracking software's exports: columns for the time, the point's number along the body and its two
coordinates. Read here once, for :func:`anguilla.analysis.kinematics.read_midline_csv` (and the
``python -m anguilla kinematics`` command) and for :func:`anguilla.common.published.lamprey_trial`.
Only numpy and the standard library: the analysis is in :mod:`anguilla.analysis.kinematics`.
"""
from __future__ import annotations

import csv
from pathlib import Path

import numpy as np

from anguilla.common import units

#: column names accepted for each quantity (a unit suffix on x and y sets the lengths' unit)
COLUMNS = {"t": ("t", "t_s", "time", "time_s"), "point": ("point",),
           "x": ("x", "x_mm", "x_cm", "x_m"), "y": ("y", "y_mm", "y_cm", "y_m")}

#: what a missing coordinate may be written as
MISSING = ("", "NA", "NaN", "nan")


def read(path, units_name=None, trim=True):
    """Read a long-format midline table; returns ``(t, x, y, dropped)`` in SI.

    Columns ``t`` (s; or ``t_s``, ``time``), ``point`` (1 = head ... n = tail, or any increasing
    numbers), ``x`` and ``y`` (or ``x_mm``, ``x_cm``, ``x_m``: the suffix gives the unit); other
    columns are ignored, lines starting with ``#`` are comments, and an empty or ``NA``
    coordinate is a missing point (NaN). ``units_name`` ("mm", "cm" or "m") is needed when the
    coordinate columns carry no suffix. With ``trim``, frames at the record's start or end in
    which no point was tracked are left out, and ``dropped`` lists their indices. ``t`` (s) has
    one entry per frame, ``x`` and ``y`` (m) are (n_frames, n_points).
    """
    path = Path(path)
    if not path.is_file():
        raise ValueError(f"{path}: no such file")
    # utf-8-sig: a byte-order mark (Excel's "CSV UTF-8") is not part of the first column's name
    text = path.read_text(encoding="utf-8-sig", errors="replace")
    numbered = [(k + 1, line) for k, line in enumerate(text.splitlines())
                if line.strip() and not line.lstrip().startswith("#")]
    if not numbered:
        raise ValueError(f"{path}: no table in the file (only comments or blank lines)")
    # fields are stripped of the spaces that spreadsheets write after separators, in the header and the rows alike
    table_rows = [[field.strip() for field in fields] for fields in csv.reader(line for _, line in numbered)]
    names = table_rows[0]
    found = {}
    for key, options in COLUMNS.items():
        match = [name for name in names if name in options]
        if not match:
            raise ValueError(f"{path}: no column for {key} (one of {', '.join(options)}); the header is {', '.join(names)}")
        found[key] = match[0]
    column = {key: names.index(name) for key, name in found.items()}
    suffix = {found["x"].partition("_")[2], found["y"].partition("_")[2]} - {""}
    if len(suffix) > 1:
        raise ValueError(f"{path}: the columns {found['x']} and {found['y']} give different units")
    if suffix and units_name is not None and units_name not in suffix:
        raise ValueError(f"units = {units_name!r} contradicts the columns {found['x']}, {found['y']} (in {suffix.pop()})")
    unit = units_name if units_name is not None else (suffix.pop() if suffix else None)
    if unit not in units.LENGTH_UNITS:
        raise ValueError(f"units = {unit!r}: give the coordinates' unit, one of {', '.join(units.LENGTH_UNITS)} "
                         "(the columns x, y carry none)")

    def number(fields, key, line):
        k = column[key]
        text = fields[k] if k < len(fields) else ""
        if text in MISSING and key in ("x", "y"):
            return float("nan")
        try:
            return float(text)
        except ValueError:
            raise ValueError(f"{path}, line {line}: {found[key]} = {text!r} is not a number") from None

    lines = [line for line, _ in numbered[1:]]  # the file's line numbers of the data rows
    rows = [tuple(number(fields, key, line) for key in ("t", "point", "x", "y"))
            for line, fields in zip(lines, table_rows[1:])]
    if not rows:
        raise ValueError(f"{path}: the table has a header but no rows")
    table = np.array(rows)
    times, points = np.unique(table[:, 0]), np.unique(table[:, 1])
    x = np.full((times.size, points.size), np.nan)
    y = np.full_like(x, np.nan)
    i, j = np.searchsorted(times, table[:, 0]), np.searchsorted(points, table[:, 1])
    cell = i * points.size + j
    if np.unique(cell).size != len(rows):
        order = np.argsort(cell, kind="stable")
        twice = np.flatnonzero(np.diff(cell[order]) == 0)[0]
        first, second = order[twice], order[twice + 1]
        raise ValueError(f"{path}: point {table[first, 1]:g} appears twice in the frame t = {table[first, 0]:g} s "
                         f"(lines {lines[first]} and {lines[second]}): a repeated row, or times rounded so that two "
                         "frames share one")
    scale = units.LENGTH_UNITS[unit]
    x[i, j], y[i, j] = table[:, 2] * scale, table[:, 3] * scale
    tracked = np.flatnonzero(~np.all(np.isnan(x) | np.isnan(y), axis=1))
    if tracked.size == 0:
        raise ValueError(f"{path}: no point was tracked in any frame")
    if not trim:
        return times, x, y, []
    keep = slice(tracked[0], tracked[-1] + 1)
    dropped = [k for k in range(times.size) if k < tracked[0] or k > tracked[-1]]
    return times[keep], x[keep], y[keep], dropped
