"""Stored outputs do not depend on round-off: nbval of every notebook on emulated other hardware.

CPUs differ in SIMD width and fused multiply-adds, which change round-off. The notebooks' stored
outputs must not: they print round-off-level quantities as bounds (anguilla.collection.style.at_most). Here
every notebook is re-run by nbval with numba compiling for a generic x86-64 CPU
(``NUMBA_CPU_NAME=generic``, its own cache directory) and numpy's AVX/AVX2/AVX-512 code paths
switched off (``NPY_DISABLE_CPU_FEATURES``), and must still match its stored outputs.
"""
import os
import platform
import subprocess
import sys
from pathlib import Path

import pytest

from anguilla.collection import catalogue

ROOT = Path(__file__).resolve().parent.parent


def _status():
    """``git status --porcelain`` of what the commands must never rewrite (None outside a checkout)."""
    try:
        out = subprocess.run(["git", "status", "--porcelain", "--", "data", "notebooks"], cwd=ROOT,
                             capture_output=True, text=True, timeout=60)
    except (OSError, subprocess.SubprocessError):
        return None
    return out.stdout if out.returncode == 0 else None


def _dispatched_simd_features():
    try:
        from numpy._core._multiarray_umath import __cpu_dispatch__
    except ImportError:  # numpy < 2
        from numpy.core._multiarray_umath import __cpu_dispatch__
    # numpy refuses to disable its baseline (SSE...); the wide paths are what differ between CPUs
    return [f for f in __cpu_dispatch__ if f.startswith(("AVX", "FMA", "F16C"))]


x86_only = pytest.mark.skipif(platform.machine() not in ("x86_64", "AMD64"), reason="x86-64 only")


@pytest.fixture(scope="module")
def emulated(tmp_path_factory):
    """The environment of emulated other hardware (one numba cache for this module's runs)."""
    env = dict(os.environ, NUMBA_CPU_NAME="generic",
               NUMBA_CACHE_DIR=str(tmp_path_factory.mktemp("numba-generic")),
               NPY_DISABLE_CPU_FEATURES=" ".join(_dispatched_simd_features()))
    env.pop("ANGUILLA_MAINTAINER", None)
    return env


#: recomputes the first rows of committed sweeps that hold residuals, and prints them as JSON
_RECOMPUTE = """
import json, sys
from anguilla import cache
out = {}
for name, count in json.loads(sys.argv[1]).items():
    meta, result = cache.load(name)
    fn = cache.resolve_function(meta["function"])
    rows = []
    for row in result.rows[:count]:
        params = {k: row[k] for k in result.parameters}
        rows.append({**params, **fn(**params), "error": None})
    out[name] = rows
print(json.dumps(out))
"""


@x86_only
def test_recomputed_sweeps_with_residuals_compare_same_on_emulated_other_hardware(emulated):
    import json

    from anguilla.collection import cache, reproduce, sweep

    wanted = {"taper-energetics": 3, "reactive-hydrodynamics": 1, "eel-kinematics": 1}
    result = subprocess.run([sys.executable, "-c", _RECOMPUTE, json.dumps(wanted)], cwd=ROOT, env=emulated,
                            capture_output=True, text=True, timeout=900)
    assert result.returncode == 0, result.stderr[-3000:]
    fresh = json.loads(result.stdout.strip().splitlines()[-1])
    for name, count in wanted.items():
        meta, committed = cache.load(name)
        declared = sweep.residual_scales(cache.resolve_function(meta["function"]))
        assert "balance_residual" in declared  # the case the relative comparison got wrong
        old = committed.rows[:count]
        c = reproduce.compare_tables(fresh[name], old, declared)
        assert c.ok, (name, c)
        # and a change of 1e-7 to a physical field is still caught
        changed = [dict(r) for r in fresh[name]]
        changed[0]["mas"] *= 1 + 1e-7
        bad = reproduce.compare_tables(changed, old, declared)
        assert not bad.ok and bad.worst_physical == "mas", (name, bad)


def _check_notebook_on_emulated_hardware(env, notebook):
    before = _status()
    result = subprocess.run(
        [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "-n", "0", f"notebooks/{notebook}"],
        cwd=ROOT, env=env, capture_output=True, text=True, timeout=1800)
    tail = "\n".join((result.stdout + result.stderr).splitlines()[-40:])
    assert result.returncode == 0, f"nbval of {notebook} on emulated hardware failed:\n{tail}"
    # and running the notebook as the test command does rewrote nothing that is committed
    assert _status() == before


def _emulated_case(notebook):
    @x86_only
    def test_outputs_match_on_emulated_other_hardware(self, emulated):
        _check_notebook_on_emulated_hardware(emulated, notebook)

    return test_outputs_match_on_emulated_other_hardware


# One test class per notebook, not one parametrized test: the parallel suite (--dist loadscope)
# keeps a class on one worker, so the notebooks -- the suite's longest tests -- spread over the cores.
for _notebook in catalogue.files():
    _name = "TestEmulated_" + "".join(c if c.isalnum() else "_" for c in _notebook[:-len(".ipynb")])
    globals()[_name] = type(_name, (), {"notebook": _notebook,
                                        "test_outputs_match_on_emulated_other_hardware": _emulated_case(_notebook)})


def test_reproduce_writes_nothing_into_the_repository(tmp_path):
    from anguilla.collection import reproduce

    before = _status()
    outcomes = reproduce.reproduce(["4.3.4"], output_dir=tmp_path, recompute=True, cell_timeout=600)
    assert all(o.ok for o in outcomes), [o.message for o in outcomes]
    assert (tmp_path / "4.3.4-discretisation-and-softening.ipynb").exists()
    assert _status() == before
