"""Stored outputs do not depend on round-off: nbval of every notebook on emulated other hardware.

CPUs differ in SIMD width and fused multiply-adds, which change round-off. The notebooks' stored
outputs must not: they print round-off-level quantities as bounds (anguilla.style.at_most). Here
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


@pytest.mark.skipif(platform.machine() not in ("x86_64", "AMD64"), reason="x86-64 only")
def test_notebook_outputs_match_on_emulated_other_hardware(tmp_path):
    env = dict(os.environ, NUMBA_CPU_NAME="generic", NUMBA_CACHE_DIR=str(tmp_path / "numba"),
               NPY_DISABLE_CPU_FEATURES=" ".join(_dispatched_simd_features()))
    env.pop("ANGUILLA_MAINTAINER", None)
    before = _status()
    result = subprocess.run(
        [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "notebooks"],
        cwd=ROOT, env=env, capture_output=True, text=True, timeout=1800)
    tail = "\n".join((result.stdout + result.stderr).splitlines()[-40:])
    assert result.returncode == 0, f"nbval on emulated hardware failed:\n{tail}"
    # and running every notebook as the test command does rewrote nothing that is committed
    assert _status() == before


def test_reproduce_writes_nothing_into_the_repository(tmp_path):
    from anguilla import reproduce

    before = _status()
    outcomes = reproduce.reproduce(["4.3.4"], output_dir=tmp_path, recompute=True, cell_timeout=600)
    assert all(o.ok for o in outcomes), [o.message for o in outcomes]
    assert (tmp_path / "4.3.4-discretisation-and-softening.ipynb").exists()
    assert _status() == before
