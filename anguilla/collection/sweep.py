"""Parameter sweeps: run a function over a grid, in parallel, with failures recorded.

``sweep(fn, grid)`` calls ``fn(**point)`` for every point of the grid and returns a
:class:`SweepResult`, a labelled table whose columns are the parameters and the results. It
takes any :class:`concurrent.futures.Executor`: by default a local process pool over the
available cores; a ``dask.distributed`` client's ``client.get_executor()`` works unchanged, so
the same notebook runs on a cluster. A point that raises is recorded with its error and does not
lose the rest of the sweep. Progress is shown with ``tqdm.auto`` when the output is a terminal
(and not in notebooks run by papermill or nbval, whose stored outputs must stay clean; pass
``progress=True`` to force it).

Caching of sweep results in ``data/`` is in :mod:`anguilla.collection.cache`.
"""
from __future__ import annotations

import concurrent.futures
import itertools
import math
import os
import sys
import warnings
from dataclasses import dataclass, field

import numpy as np

from anguilla.common import validation

__all__ = ["grid_points", "sweep", "SweepResult", "SweepInterrupted", "residuals", "residual_scales",
           "floors", "physical_floors", "available_cores"]


def available_cores():
    """The cores this process may use (its CPU affinity where the OS has one)."""
    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)


#: environment for processes that run beside others on the same cores (the notebooks' kernels under
#: reproduce, the test workers): one BLAS/OpenMP thread each. The parallelism is the processes';
#: OpenBLAS's own threads, spin-waiting between the small products of a rod simulation, took the
#: cores from the other processes (notebooks 4.1 and 4.2 side by side: 5 min 7 s, 10 min of CPU;
#: with one thread each 2 min 9 s, the same numbers to 2e-13)
SINGLE_THREADED = {"OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}


def _one_thread_each():
    """Initializer of the sweep's worker processes: one BLAS thread each (see SINGLE_THREADED).

    The workers are forked from a process whose BLAS is already loaded, so the environment cannot
    do it: threadpoolctl sets the loaded libraries' thread counts.
    """
    from threadpoolctl import threadpool_limits

    threadpool_limits(1)


def _declaration(attribute, what, valid, values):
    """A decorator that adds ``values`` (field -> number or name) to ``fn.<attribute>``."""
    for name, value in values.items():
        if not valid(value):
            raise ValueError(f"{what}({name}={value!r}): the {attribute.split('_')[-1][:-1]} must be a "
                             f"positive number{' or the name of another result field' if what == 'residuals' else ''}")

    def declare(fn):
        setattr(fn, attribute, {**getattr(fn, attribute, {}), **values})
        return fn

    return declare


def _positive(value):
    return not isinstance(value, bool) and isinstance(value, (int, float)) and math.isfinite(value) and value > 0


def residuals(**scales):
    """Declare the result fields of a point function that are residuals, error estimates or differences.

    Two runs of the same code on different CPUs differ by round-off (SIMD width, fused
    multiply-adds). For a physical quantity -- a speed, an energy -- that difference is relative,
    near 1e-14, and a relative comparison at 1e-9 tells round-off from a change. For a residual,
    an error estimate or a difference of two nearly equal numbers it is not: their round-off is
    that of the quantities they are a residual *of*, so their relative round-off can be as large
    as their value allows (a balance residual of 1.6e-8 differs by 3e-5 of itself between CPUs).
    Such a field is compared absolutely, against the scale it is a residual of
    (:func:`anguilla.collection.reproduce.compare_sweeps`). Declare it here, beside the code that writes it::

        @sweep.residuals(balance_residual=1.0, spread="mas")
        def my_point(...): ...

    Parameters
    ----------
    **scales : float or str
        For each such field, its scale: a number when the field is already relative to its
        scale (a balance residual as a fraction of the work it balances, a relative error or
        estimate against 1, a phase difference in rad against 1 rad), or the name of another
        result field of the same row whose magnitude is the scale. Every field not declared is
        physical.
    """
    return _declaration("residual_scales", "residuals", lambda v: isinstance(v, str) or _positive(v), scales)


def floors(**values):
    """Declare the physical fields of a point function whose relative comparison has a floor.

    A physical field is compared relatively (:func:`residuals`); declared here with a floor, it is
    compared against max(|value|, floor) instead -- the field's own accuracy convention, where it
    has one. The MAS is the case (:data:`anguilla.simulator.simulation.MAS_FLOOR`): the simulator's error
    estimate and accuracy contract are relative with a floor of 0.01 u, and the MAS of a rod that
    hardly swims (6e-9 at E = 700 MPa with constant activation) is itself a near-cancelling
    difference of displacements, whose relative round-off is large (1.7e-8 between CPUs). Above the
    floor the comparison is exactly the relative one.
    """
    return _declaration("physical_floors", "floors", _positive, values)


def identified(point_id):
    """Give a point function the name its cached sweeps store it by, independent of where it lives.

    A cached sweep's key (:func:`anguilla.collection.cache.cache_key`) includes the name of the
    function that computed it, and :func:`anguilla.collection.cache.resolve_function` finds the
    function again by that name to recompute rows. Named by its module path, every file of data/
    would go stale when a module moves. So the collection's point functions carry an explicit,
    stable id of the form ``"module:qualname"``, which must resolve to the function itself::

        @sweep.identified("anguilla.experiments:swim_point")
        def swim_point(...): ...

    A function without one is named by ``fn.__module__:fn.__qualname__`` (:func:`function_id`).
    """
    point_id = str(point_id)
    if point_id.count(":") != 1 or not all(point_id.split(":")):
        raise ValueError(f"point_id = {point_id!r} must be 'module:qualname'")

    def declare(fn):
        fn.point_id = point_id
        return fn

    return declare


def function_id(fn):
    """The name a sweep stores ``fn`` by: its :func:`identified` id, else 'module:qualname'."""
    declared = getattr(fn, "point_id", None)
    if declared:
        return declared
    return f"{getattr(fn, '__module__', '?')}:{getattr(fn, '__qualname__', repr(fn))}"


def residual_scales(fn):
    """The fields that ``fn`` declared with :func:`residuals`, as field -> scale ({} if none)."""
    return dict(getattr(fn, "residual_scales", {}))


def physical_floors(fn):
    """The floors that ``fn`` declared with :func:`floors`, as field -> floor ({} if none)."""
    return dict(getattr(fn, "physical_floors", {}))


class SweepInterrupted(KeyboardInterrupt):
    """Ctrl-C during a sweep: the queued points were cancelled; ``.result`` holds the finished ones."""

    def __init__(self, message, result):
        super().__init__(message)
        self.result = result


def grid_points(grid):
    """The points of a grid: a dict of name -> values (cartesian product) or a list of dicts."""
    if isinstance(grid, dict):
        if not grid:
            raise ValueError("grid = {} is empty: give at least one parameter with values")
        names = list(grid)
        values = []
        for name in names:
            v = grid[name]
            v = list(v) if isinstance(v, (list, tuple, np.ndarray, range)) else [v]
            if not v:
                raise ValueError(f"grid[{name!r}] is empty: give at least one value")
            values.append([x.item() if isinstance(x, np.generic) else x for x in v])
        return [dict(zip(names, combo)) for combo in itertools.product(*values)]
    if isinstance(grid, (list, tuple)) and all(isinstance(p, dict) for p in grid):
        if not grid:
            raise ValueError("grid = [] is empty")
        return [dict(p) for p in grid]
    raise ValueError(f"grid = {grid!r} must be a dict of name -> values or a list of dicts")


class _NoBar:
    """Stands in for tqdm when no progress bar is wanted (not a terminal, nbval, CI logs)."""

    def __init__(self, *args, **kwargs):
        pass

    def update(self, n=1):
        pass

    def close(self):
        pass


def _call(fn, point):
    """Run one point; never raises (errors are returned as text)."""
    try:
        out = fn(**point)
    except Exception as error:  # recorded, not raised: the sweep goes on
        return None, f"{type(error).__name__}: {error}"
    except (SystemExit, KeyboardInterrupt) as error:  # a point's own exit does not end the sweep
        return None, f"{type(error).__name__}: {error} (raised inside the point)"
    if not isinstance(out, dict):
        return None, f"TypeError: {getattr(fn, '__name__', fn)} returned {type(out).__name__}, not a dict"
    return out, None


@dataclass
class SweepResult:
    """A labelled table: one row per grid point, parameter and result columns, errors kept."""

    parameters: list  #: names of the parameter columns
    results: list  #: names of the result columns
    rows: list  #: dicts with parameter and result values and an "error" entry (None if ok)
    units: dict = field(default_factory=dict)  #: column -> unit
    metadata: dict = field(default_factory=dict)

    @property
    def failed(self):
        return [r for r in self.rows if r.get("error")]

    @property
    def ok(self):
        return [r for r in self.rows if not r.get("error")]

    def column(self, name):
        """A column as a float array (NaN where a point failed or has no value)."""
        if name not in self.parameters and name not in self.results:
            raise KeyError(f"no column {name!r}; columns: {', '.join(self.parameters + self.results)}")

        def value(r):
            x = r.get(name)
            return float("nan") if x is None else float(x)

        return np.array([value(r) for r in self.rows])

    def where(self, **fixed):
        """The rows whose parameters equal the given values, as a new SweepResult."""
        rows = [r for r in self.rows if all(r.get(k) == v for k, v in fixed.items())]
        return SweepResult(self.parameters, self.results, rows, self.units, self.metadata)

    def summary(self):
        """One line: how many points ran and how many failed, with the distinct reasons."""
        n, bad = len(self.rows), self.failed
        text = f"{n - len(bad)} of {n} points succeeded"
        if bad:
            reasons = sorted({r["error"] for r in bad})
            text += f"; {len(bad)} failed: " + "; ".join(reasons[:5])
            if len(reasons) > 5:
                text += f"; ... ({len(reasons) - 5} more reasons)"
        return text

    def to_dict(self):
        def clean(x):
            if isinstance(x, (np.floating, np.integer)):
                x = x.item()
            if isinstance(x, float) and not math.isfinite(x):
                return None if math.isnan(x) else ("inf" if x > 0 else "-inf")
            return x

        return {"parameters": self.parameters, "results": self.results, "units": self.units,
                "rows": [{k: clean(v) for k, v in r.items()} for r in self.rows]}

    @classmethod
    def from_dict(cls, d, metadata=None):
        def restore(x):
            return {"inf": math.inf, "-inf": -math.inf}.get(x, x) if isinstance(x, str) else x

        rows = [{k: (v if k == "error" else restore(v)) for k, v in r.items()} for r in d["rows"]]
        return cls(list(d["parameters"]), list(d["results"]), rows, dict(d.get("units", {})),
                   dict(metadata or {}))


def interactive_kernel():
    """True in a kernel started by a Jupyter server for a person (JupyterLab, Notebook).

    The server gives such kernels the variable JPY_SESSION_NAME (jupyter_server >= 2); papermill,
    nbval and nbclient start kernels without it, so batch runs stay free of widget output.
    """
    return bool(os.environ.get("JPY_SESSION_NAME")) and "ipykernel" in sys.modules


def sweep(fn, grid, executor=None, *, max_workers=None, progress=None, desc="sweep", units=None):
    """Run ``fn(**point)`` over ``grid``; return a :class:`SweepResult`.

    Parameters
    ----------
    fn : callable
        A picklable (module-level) function of the grid's parameters returning a dict of
        results (numbers). Exceptions are recorded per point.
    grid : dict or list of dict
        ``{"amplitude": [0.01, 0.02], "n_links": [20, 40]}`` (cartesian product) or a list of
        parameter dicts.
    executor : concurrent.futures.Executor, optional
        Where to run the points: default a ProcessPoolExecutor with ``max_workers`` (default:
        the available cores); any Executor (e.g. a dask client's ``get_executor()``) is used as
        given and not shut down.
    progress : bool, optional
        Show a tqdm.auto progress bar (a widget in JupyterLab, text on a terminal). Default: when
        stderr is a terminal, or in a kernel that a Jupyter server started for a person
        (:func:`interactive_kernel`) -- not under papermill or nbval, whose stored outputs a
        bar would change.
    units : dict, optional
        Units of the columns (stored with the result).
    """
    points = grid_points(grid)
    if max_workers is not None:
        max_workers = validation.integer("max_workers", max_workers, 1, 4096)
    if progress is not None:
        progress = validation.boolean("progress", progress)
    else:
        progress = bool(getattr(sys.stderr, "isatty", lambda: False)()) or interactive_kernel()
    if progress:
        with warnings.catch_warnings():  # tqdm.auto warns when ipywidgets is missing
            warnings.simplefilter("ignore")
            from tqdm.auto import tqdm
    else:
        tqdm = _NoBar

    own = executor is None
    if own:
        workers = max_workers or available_cores()
        executor = concurrent.futures.ProcessPoolExecutor(max_workers=min(workers, len(points)),
                                                          initializer=_one_thread_each)
    bar = tqdm(total=len(points), desc=desc, unit="pt")
    outcomes = [None] * len(points)
    interrupted = False
    futures = {}
    try:
        try:
            # submitting is inside the handler too: a Ctrl-C while the pool starts its workers
            # (slow on a loaded machine) is the same interruption as one during the runs
            for i, p in enumerate(points):
                futures[executor.submit(_call, fn, p)] = i
            for future in concurrent.futures.as_completed(futures):
                i = futures[future]
                try:
                    outcomes[i] = future.result()
                except Exception as error:  # the executor itself failed for this point
                    outcomes[i] = (None, f"{type(error).__name__}: {error}")
                bar.update()
        except KeyboardInterrupt:
            # Ctrl-C: cancel what has not started, keep what has finished
            interrupted = True
            for future, i in futures.items():
                if future.done() and not future.cancelled() and outcomes[i] is None:
                    try:
                        outcomes[i] = future.result()
                    except BaseException as error:
                        outcomes[i] = (None, f"{type(error).__name__}: {error}")
                elif not future.done():
                    future.cancel()
    finally:
        bar.close()
        if own:
            executor.shutdown(wait=not interrupted, cancel_futures=interrupted)
    if interrupted:
        outcomes = [o if o is not None else (None, "cancelled (KeyboardInterrupt)") for o in outcomes]
    names = list(points[0])
    results = []
    rows = []
    for p, (out, err) in zip(points, outcomes):
        row = dict(p)
        if out:
            for k, v in out.items():
                if k not in results:
                    results.append(k)
                row[k] = v.item() if isinstance(v, np.generic) else v
        row["error"] = err
        rows.append(row)
    function = function_id(fn)
    result = SweepResult(names, results, rows, dict(units or {}), {"function": function})
    if interrupted:
        done = sum(1 for r in rows if r["error"] != "cancelled (KeyboardInterrupt)")
        raise SweepInterrupted(f"sweep {desc!r} interrupted: {done} of {len(points)} points "
                               "finished; the rest were cancelled (their rows say so); the finished "
                               "rows are in .result", result)
    return result
