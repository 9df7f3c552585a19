"""The README's statements about time, checked against the last measured runs.

The README says how long its two commands take ("about N minutes") and, per notebook, how long
``reproduce`` (recomputing every sweep) and the test suite's nbval run take. Those numbers were
measured, not guessed, and they go stale as the code changes. ``python3 -m anguilla reproduce``
writes ``build/reproduce/timings.json`` and ``python3 -m anguilla test`` writes
``build/test-timing.json`` (conftest.py); here each statement is compared with them. Machines
differ, so a stale statement is a warning (:class:`StaleReadmeWarning`, listed in the summary),
not a failure. What does fail: a time statement that cannot be told apart as the time of one
command, or a notebook row without both of its times.
"""
import json
import re
import warnings
from pathlib import Path

import pytest

from anguilla.collection import catalogue

ROOT = Path(__file__).resolve().parent.parent
README = ROOT / "README.md"
REPRODUCE_TIMINGS = ROOT / "build" / "reproduce" / "timings.json"
TEST_TIMINGS = ROOT / "build" / "test-timing.json"

ABOUT = re.compile(r"about\s+(\d+(?:\.\d+)?)\s+minutes?", re.IGNORECASE)
COMMAND = re.compile(r"anguilla (reproduce|test)\b")
DURATION = re.compile(r"^\s*(\d+(?:\.\d+)?)\s*(s|min)\s*$")


#: a stale time statement (defined in the library: see its docstring)
StaleReadmeWarning = catalogue.StaleTimeWarning


def time_statements(text):
    """(command, minutes, excerpt) for every "about N minutes" of the README.

    A statement times the command named last before it in its paragraph, or else the command of
    the code block just before the paragraph; ``command`` is None when there is neither.
    """
    out = []
    after_block = None
    in_block, block = False, []
    paragraph = []

    def close_paragraph():
        nonlocal after_block
        joined = " ".join(paragraph)
        for match in ABOUT.finditer(joined):
            named = COMMAND.findall(joined[:match.start()])
            command = named[-1] if named else after_block
            out.append((command, float(match.group(1)), joined[max(0, match.start() - 80):match.end()]))
        if paragraph:
            after_block = None  # a code block names the command of the one paragraph after it
        paragraph.clear()

    for line in text.splitlines():
        if line.startswith("```"):
            if in_block:
                named = COMMAND.findall(" ".join(block))
                after_block = named[-1] if len(set(named)) == 1 else None
                block = []
            else:
                close_paragraph()
            in_block = not in_block
            continue
        if in_block:
            block.append(line)
        elif not line.strip():
            close_paragraph()
        else:
            paragraph.append(line.strip())
    close_paragraph()
    return out


def seconds(cell):
    """A table cell such as "95 s" or "2.5 min", in seconds (None if it is not one)."""
    m = DURATION.match(cell)
    if not m:
        return None
    return float(m.group(1)) * (60.0 if m.group(2) == "min" else 1.0)


def notebook_rows(text):
    """notebook file -> (reproduce seconds, test seconds) from the README's notebook table."""
    rows = {}
    for line in text.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        for nb in catalogue.NOTEBOOKS:
            if line.startswith("|") and nb.file in cells[0]:
                rows[nb.file] = (seconds(cells[-2]), seconds(cells[-1]))
    return rows


def test_time_statements_are_parsed_and_attributed():
    sample = ("Run\n\n```\npython3 -m anguilla reproduce\n```\n\nit reruns all; about 8 minutes.\n\n"
              "Later text, about 3 minutes.\n\n`python3 -m anguilla test` takes about 12 minutes.\n")
    assert time_statements(sample) == [
        ("reproduce", 8.0, "it reruns all; about 8 minutes"),
        (None, 3.0, "Later text, about 3 minutes"),
        ("test", 12.0, "`python3 -m anguilla test` takes about 12 minutes")]
    assert seconds("95 s") == 95.0 and seconds("2.5 min") == 150.0 and seconds("fast") is None


def test_every_time_in_the_readme_says_what_it_times():
    statements = time_statements(README.read_text())
    unattributed = [excerpt for command, _, excerpt in statements if command is None]
    assert not unattributed, f"README time statements that name no command: {unattributed}"
    assert {command for command, _, _ in statements} == {"reproduce", "test"}


def test_every_notebook_row_gives_both_measured_times():
    rows = notebook_rows(README.read_text())
    for nb in catalogue.NOTEBOOKS:
        assert nb.file in rows, f"{nb.file} has no row in the README's notebook table"
        assert None not in rows[nb.file], (f"{nb.file}: the last two cells of its README row must be its "
                                           "reproduce and nbval times, e.g. '95 s' or '2.5 min'")
        assert rows[nb.file] == (seconds(nb.reproduce_time), seconds(nb.test_time)), \
            f"{nb.file}: README and anguilla.collection.catalogue give different times"


def _stale(stated, measured, floor):
    """Off by more than half the measured time, and by more than ``floor`` seconds."""
    return abs(stated - measured) > max(0.5 * measured, floor)


def _load(path):
    try:
        return json.loads(path.read_text())
    except (OSError, ValueError):
        return None


def test_readme_times_match_the_last_measured_runs():
    text = README.read_text()
    measured = {"reproduce": _load(REPRODUCE_TIMINGS), "test": _load(TEST_TIMINGS)}
    # only complete runs of everything count: a subset or a cached reproduce times something else
    if measured["reproduce"] and not (measured["reproduce"].get("all_notebooks")
                                      and measured["reproduce"].get("recompute")):
        measured["reproduce"] = None
    if not any(measured.values()):
        pytest.skip("no measured run yet: `python3 -m anguilla reproduce` and `python3 -m anguilla test` "
                    "write build/reproduce/timings.json and build/test-timing.json")
    stale = []
    for command, minutes, excerpt in time_statements(text):
        record = measured.get(command)
        if record and _stale(60.0 * minutes, record["seconds"], 60.0):
            stale.append(f"'{excerpt}': the last {command} took {record['seconds'] / 60:.1f} min "
                         f"on {record.get('cores')} cores")
    rows = notebook_rows(text)
    for file, (rep, nbval) in rows.items():
        r = (measured["reproduce"] or {}).get("notebooks", {}).get(file)
        t = (measured["test"] or {}).get("nbval_seconds", {}).get(file)
        if r is not None and rep is not None and _stale(rep, r, 15.0):
            stale.append(f"{file}: README says reproduce takes {rep:g} s, the last run {r:g} s")
        if t is not None and nbval is not None and _stale(nbval, t, 15.0):
            stale.append(f"{file}: README says nbval takes {nbval:g} s, the last run {t:g} s")
    for message in stale:
        warnings.warn(message, StaleReadmeWarning)
