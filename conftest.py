"""pytest settings for the whole checkout (the unit tests in tests/ and the notebooks' nbval run).

The suite runs on every core with pytest-xdist (``--dist loadscope``, pyproject.toml): nbval
runs a notebook's cells one after another in one kernel, and loadscope keeps each notebook (as each
test module, and each test class) on one worker. (``--dist loadgroup`` with an ``xdist_group`` per
notebook would be finer, but pytest-xdist 3.8 cannot group under pytest 9: it rewrites a node id
attribute that pytest 9 no longer reads.)

The suite also records how long it took (``build/test-timing.json``: wall time, outcome counts,
seconds per notebook under nbval) when it ran as ``python3 -m anguilla test`` with no arguments,
so that ``tests/test_readme.py`` can say when the README's times have gone stale;
``python3 -m anguilla reproduce`` writes its own (``build/reproduce/timings.json``).
"""
import json
import os
import time
from collections import Counter, defaultdict
from pathlib import Path

from anguilla.collection import sweep

ROOT = Path(__file__).resolve().parent
TIMING_FILE = ROOT / "build" / "test-timing.json"


def pytest_collection_modifyitems(config, items):
    """``ANGUILLA_TEST_ORDER=reverse``: run the test files, and the tests in each, in reverse order.

    For finding tests that depend on what ran before them (issue 19: the Ctrl-C test passed alone and
    failed in the suite). A notebook's cells keep their order -- nbval runs them as one session --
    so notebooks are reversed as wholes. pytest-randomly cannot be used for this: it shuffles cells.
    """
    if os.environ.get("ANGUILLA_TEST_ORDER", "") != "reverse":
        return
    files = {}
    for item in items:
        files.setdefault(str(item.path), []).append(item)
    reordered = []
    for path, group in reversed(list(files.items())):
        reordered += group if path.endswith(".ipynb") else group[::-1]
    items[:] = reordered


#: this session's record (set up in the controller and in each worker; only the controller writes it)
_TIMING = {}


def pytest_sessionstart(session):
    _TIMING.update(start=time.time(), notebooks=defaultdict(float), outcomes=Counter())


def pytest_runtest_logreport(report):
    # in the controller this sees every worker's reports too
    if not _TIMING:
        return
    path = report.nodeid.split("::")[0]
    if path.endswith(".ipynb"):
        _TIMING["notebooks"][Path(path).name] += report.duration
    if report.when == "call" or (report.when == "setup" and report.outcome != "passed"):
        _TIMING["outcomes"][report.outcome] += 1


def pytest_sessionfinish(session, exitstatus):
    config = session.config
    # only the whole suite as the README's command runs it (which sets ANGUILLA_RECORD_TIMING): a
    # subset, or the emulated-hardware run's inner pytest, says nothing about the README's times
    if not _TIMING or hasattr(config, "workerinput") or config.invocation_params.args or \
            os.environ.get("ANGUILLA_RECORD_TIMING") != "1":
        return
    record = {
        "what": "python3 -m anguilla test (the whole suite)",
        "seconds": round(time.time() - _TIMING["start"], 1),
        "exit_status": int(exitstatus),
        "outcomes": dict(_TIMING["outcomes"]),
        "cores": sweep.available_cores(),
        "nbval_seconds": {k: round(v, 1) for k, v in sorted(_TIMING["notebooks"].items())},
    }
    TIMING_FILE.parent.mkdir(parents=True, exist_ok=True)
    TIMING_FILE.write_text(json.dumps(record, indent=1) + "\n")
