"""Cached sweep results in ``data/``: JSON files with the full parameter set and provenance.

Each file holds one :class:`anguilla.collection.sweep.SweepResult` with the grid that produced it, the
function (``module:name``), the package version, a *key* (SHA-256 of the grid, function and
version) and a hash of the rows. :func:`cached_sweep` returns the stored result when the key
matches, and recomputes (and rewrites the file) when it does not or when ``recompute=True``.
A file that does not parse, is not a sweep file, or whose rows do not match their hash is
reported as corrupted (:class:`CacheError`) rather than used.

``tests/test_cache.py`` recomputes a cheap point of every cached sweep, so cached
data cannot go stale silently when the code changes.

The committed files in ``data/`` are written only by the maintainer command (``python -m anguilla
refresh``, which sets ``ANGUILLA_MAINTAINER=1``). Anywhere else -- a notebook run with other
parameters, ``reproduce``, the tests, a user's session -- a result that would replace a committed
file goes to ``build/data/`` instead (and is read from there when its key matches), and the
reason is reported; a corrupted or edited committed file is reported with a warning and left as
it is.
"""
from __future__ import annotations

import hashlib
import importlib
import json
import os
import warnings
from pathlib import Path

from anguilla import _paths
from anguilla import __version__
from anguilla.collection import sweep as sweepmod

DATA_DIR = _paths.DATA
#: where results go that must not replace the committed files of DATA_DIR (see module docstring)
BUILD_DATA_DIR = _paths.BUILD / "data"
MAINTAINER_FLAG = "ANGUILLA_MAINTAINER"
FORMAT = "anguilla-sweep-1"


class CacheError(RuntimeError):
    """A cache file exists but cannot be trusted (corrupted or not a sweep file)."""


def _canonical(obj):
    return json.dumps(obj, sort_keys=True, separators=(",", ":"), default=str)


def cache_key(name, grid, function, version=__version__):
    """SHA-256 of what determines a sweep's result: its name, grid, function and version."""
    points = sweepmod.grid_points(grid)
    return hashlib.sha256(_canonical({"name": name, "points": points, "function": function,
                                      "version": version}).encode()).hexdigest()


def _rows_hash(table):
    return hashlib.sha256(_canonical(table).encode()).hexdigest()


def path(name, directory=None):
    return Path(directory or DATA_DIR) / f"{name}.json"


def load(name, directory=None):
    """Read data/<name>.json; returns (metadata, SweepResult) or None if absent.

    Raises CacheError if the file is corrupted.
    """
    p = path(name, directory)
    if not p.exists():
        return None
    try:
        doc = json.loads(p.read_text())
    except (OSError, ValueError) as error:
        raise CacheError(f"cache file {p.name} is corrupted (not valid JSON: {error})") from None
    if not isinstance(doc, dict) or doc.get("format") != FORMAT or "table" not in doc:
        raise CacheError(f"cache file {p.name} is not an anguilla sweep file (format {FORMAT})")
    if _rows_hash(doc["table"]) != doc.get("table_sha256"):
        raise CacheError(f"cache file {p.name} is corrupted: its rows do not match their hash")
    grid = doc.get("grid", {})
    points = grid["points"] if isinstance(grid, dict) and list(grid) == ["points"] else grid
    try:
        own_key = cache_key(doc.get("name"), points, doc.get("function"), doc.get("version"))
    except (TypeError, ValueError) as error:
        raise CacheError(f"cache file {p.name} has an invalid grid ({error})") from None
    if own_key != doc.get("key") or doc.get("name") != name:
        raise CacheError(f"cache file {p.name} was edited: its name, grid, function or version "
                         "no longer match its key")
    meta = {k: v for k, v in doc.items() if k != "table"}
    return meta, sweepmod.SweepResult.from_dict(doc["table"], meta)


def save(name, result, grid, function, rebuild, directory=None, description=""):
    """Write a sweep result with its provenance to data/<name>.json; returns the path."""
    table = result.to_dict()
    doc = {
        "format": FORMAT,
        "name": name,
        "description": description,
        "function": function,
        "grid": grid if isinstance(grid, dict) else {"points": grid},
        "version": __version__,
        "key": cache_key(name, grid, function),
        "rebuild": rebuild,
        "table_sha256": _rows_hash(table),
        "table": table,
    }
    p = path(name, directory)
    p.parent.mkdir(parents=True, exist_ok=True)
    p.write_text(json.dumps(doc, indent=1, default=str) + "\n")
    return p


def resolve_function(spec):
    """The callable named 'module:qualname'."""
    module, _, qual = spec.partition(":")
    obj = importlib.import_module(module)
    for part in qual.split("."):
        obj = getattr(obj, part)
    return obj


def cached_sweep(name, fn, grid, *, recompute=False, executor=None, max_workers=None,
                 directory=None, units=None, description="", rebuild=None, report=print):
    """The sweep of ``fn`` over ``grid``, from data/<name>.json if its key matches.

    Parameters
    ----------
    name : str
        File stem in data/.
    fn, grid, executor, max_workers, units
        As for :func:`anguilla.collection.sweep.sweep`.
    recompute : bool
        Recompute even if the cache matches (papermill parameter ``recompute=True``).
    rebuild : str
        The command that rebuilds the file (stored in it and listed in data/README.md).
    report : callable
        Where to say whether the cache was used and why not (default print).

    Returns
    -------
    SweepResult
    """
    function = sweepmod.function_id(fn)
    key = cache_key(name, grid, function)
    here = Path(directory).resolve() if directory is not None else DATA_DIR.resolve()
    committed = here == DATA_DIR.resolve()
    maintainer = os.environ.get(MAINTAINER_FLAG) == "1"
    label = f"data/{name}.json" if committed else f"{name}.json (in {directory})"
    # where a result may be written: the committed data/ only for the maintainer command
    target = here if (not committed or maintainer) else BUILD_DATA_DIR.resolve()
    target_label = label if target == here else f"build/data/{name}.json"
    if not here.is_dir():
        # e.g. a notebook opened from a copy of notebooks/ without the checkout's data/ beside it
        report(f"cache: the directory {directory!s} ({here}) does not exist, so no cached sweep can be "
               f"loaded: computing {name} from scratch ({len(sweepmod.grid_points(grid))} points) and "
               "writing it there; give the notebook data_dir = <the checkout's data/> to use the cache")
    if not recompute:
        places = [here] if target == here else [here, target]
        for place in places:
            where = label if place == here else target_label
            try:
                found = load(name, place)
            except CacheError as error:
                if place == here and committed:
                    warnings.warn(f"{error}; it is left as it is (the committed file is restored by "
                                  "'git checkout data/' or rebuilt by 'python -m anguilla refresh')",
                                  stacklevel=2)
                report(f"cache: {error}; not used")
                continue
            if found is None:
                continue
            meta, result = found
            if meta.get("key") == key:
                report(f"cache: loaded {where} ({result.summary()})")
                return result
            if place == here:
                why = "version" if meta.get("version") != __version__ else "parameters or function"
                report(f"cache: {where} does not match ({why} differ); recomputing")
    else:
        report(f"cache: recomputing {label} (recompute=True)")
    try:
        result = sweepmod.sweep(fn, grid, executor, max_workers=max_workers, units=units, desc=name)
    except sweepmod.SweepInterrupted as stop:
        # keep the finished points where they cannot be mistaken for the cache
        partial = save(f"{name}.partial", stop.result, grid, function, rebuild or "",
                       BUILD_DATA_DIR, description)
        report(f"cache: {stop}; they were saved to {partial.relative_to(partial.parents[2])}")
        raise
    save(name, result, grid, function, rebuild or "", target, description)
    report(f"cache: wrote {target_label} ({result.summary()})"
           + ("" if target == here else f"; the committed {label} is unchanged"))
    return result
