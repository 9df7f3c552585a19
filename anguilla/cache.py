"""Cached sweep results in ``data/``: JSON files with the full parameter set and provenance.

Each file holds one :class:`anguilla.sweep.SweepResult` with the grid that produced it, the
function (``module:name``), the package version, a *key* (SHA-256 of the grid, function and
version) and a hash of the rows. :func:`cached_sweep` returns the stored result when the key
matches, and recomputes (and rewrites the file) when it does not or when ``recompute=True``.
A file that does not parse, is not a sweep file, or whose rows do not match their hash is
reported as corrupted (:class:`CacheError`) rather than used.

``tests/test_cache_staleness.py`` recomputes a cheap point of every cached sweep, so cached
data cannot go stale silently when the code changes.
"""
from __future__ import annotations

import hashlib
import importlib
import json
from pathlib import Path

from anguilla import __version__
from anguilla import sweep as sweepmod

DATA_DIR = Path(__file__).resolve().parent.parent / "data"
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
        As for :func:`anguilla.sweep.sweep`.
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
    function = f"{fn.__module__}:{fn.__qualname__}"
    key = cache_key(name, grid, function)
    here = Path(directory).resolve() if directory is not None else DATA_DIR
    label = f"data/{name}.json" if here == DATA_DIR.resolve() else f"{name}.json (in {here.name}/)"
    if not recompute:
        try:
            found = load(name, directory)
        except CacheError as error:
            report(f"cache: {error}; recomputing")
            found = None
        if found is not None:
            meta, result = found
            if meta.get("key") == key:
                report(f"cache: loaded {label} ({result.summary()})")
                return result
            why = "version" if meta.get("version") != __version__ else "parameters or function"
            report(f"cache: {label} does not match ({why} changed); recomputing")
    else:
        report(f"cache: recomputing {label} (recompute=True)")
    result = sweepmod.sweep(fn, grid, executor, max_workers=max_workers, units=units, desc=name)
    save(name, result, grid, function, rebuild or "", directory, description)
    report(f"cache: wrote {label} ({result.summary()})")
    return result
