"""The command line: ``python -m anguilla`` and the set-up it does."""
import shutil
import subprocess
import sys
from pathlib import Path

import nbformat
import numpy as np
import pytest
from nbformat.v4 import new_code_cell, new_notebook

import anguilla
from anguilla import _bootstrap
from anguilla.collection import reproduce

ROOT = Path(__file__).resolve().parent.parent


def _run(*args, python=sys.executable):
    return subprocess.run([python, "-m", "anguilla", *args], cwd=ROOT, capture_output=True,
                          text=True, timeout=120)


def test_version_and_help():
    out = _run("--version")
    assert out.returncode == 0 and out.stdout.strip() == f"anguilla {anguilla.__version__}"
    out = _run("--help")
    assert out.returncode == 0
    for command in ("reproduce", "test", "list"):
        assert command in out.stdout
    out = _run("reproduce", "--help")
    assert "--cell-timeout" in out.stdout and "--output" in out.stdout


def test_list_names_every_notebook():
    out = _run("list")
    assert out.returncode == 0
    for nb in anguilla.collection.catalogue.NOTEBOOKS:
        assert nb.file in out.stdout


def test_unknown_notebook_is_a_clear_error():
    out = _run("reproduce", "--no-venv", "9.9-nothing")
    assert out.returncode == 2
    assert "notebook '9.9-nothing' is unknown; choose from: 2.2-taylor" in out.stderr


def test_bad_option_values_are_clear_errors():
    out = _run("reproduce", "--no-venv", "--jobs", "0")
    assert out.returncode == 2 and "--jobs = 0 must be >= 1" in out.stderr


def _old_python():
    """A working Python 3.6-3.9 on this machine, if any (pyenv shims may exist but not run)."""
    candidates = [shutil.which(f"python3.{minor}") for minor in (9, 8, 7, 6)]
    candidates += sorted(str(p) for p in Path.home().glob(".pyenv/versions/3.[6-9].*/bin/python"))
    for python in filter(None, candidates):
        try:
            out = subprocess.run([python, "-c", "import sys; print(sys.version_info[1])"],
                                 capture_output=True, text=True, timeout=30)
        except OSError:
            continue
        if out.returncode == 0 and out.stdout.strip() in {"6", "7", "8", "9"}:
            return python
    return None


OLD_PYTHON = _old_python()


@pytest.mark.skipif(OLD_PYTHON is None, reason="no Python 3.6-3.9 on this machine")
def test_too_old_python_gets_a_message_not_a_traceback():
    out = _run("test", python=OLD_PYTHON)
    assert out.returncode == 2
    assert "anguilla needs Python >= 3.10, but this is Python 3." in out.stderr
    assert "Traceback" not in out.stderr


def test_ci_runs_exactly_the_readme_test_command():
    ci = (ROOT / ".ci" / "run").read_text()
    readme = (ROOT / "README.md").read_text()
    assert "python3 -m anguilla test" in readme and "exec python3 -m anguilla test" in ci
    assert "python3 -m anguilla reproduce" in readme


def test_environment_is_pinned_exactly():
    lines = [l.strip() for l in (ROOT / "environment.txt").read_text().splitlines()
             if l.strip() and not l.startswith("#")]
    assert lines and all("==" in l for l in lines)
    names = {l.split("==")[0].lower() for l in lines}
    for needed in ("numpy", "scipy", "mpmath", "matplotlib", "jupyterlab", "papermill", "nbval",
                   "ipykernel", "pytest", "tqdm"):
        assert needed in names
    # Binder reads requirements.txt, which must defer to the same pins
    assert "-r environment.txt" in (ROOT / "requirements.txt").read_text()


def test_bootstrap_stamp_tracks_environment_files(tmp_path, monkeypatch):
    # the stamp is a hash of environment.txt + pyproject.toml (+ the Python version): a change in
    # either file triggers a reinstall, the same contents do not
    (tmp_path / "environment.txt").write_text("numpy==2.2.6\n")
    (tmp_path / "pyproject.toml").write_text("[project]\nname = 'x'\n")
    monkeypatch.setattr(_bootstrap, "ROOT", str(tmp_path))
    first = _bootstrap._environment_hash()
    assert _bootstrap._environment_hash() == first
    (tmp_path / "environment.txt").write_text("numpy==2.2.5\n")
    second = _bootstrap._environment_hash()
    assert second != first
    (tmp_path / "pyproject.toml").write_text("[project]\nname = 'y'\n")
    assert _bootstrap._environment_hash() not in (first, second)


def test_failed_notebook_reports_name_cell_and_error(tmp_path):
    nb = new_notebook()
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    nb.cells = [new_code_cell("x = 1"), new_code_cell("raise ValueError('broken on purpose')")]
    source = tmp_path / "broken.ipynb"
    nbformat.write(nb, source)
    outcome = reproduce.run_notebook(source, tmp_path / "out.ipynb", {}, cell_timeout=60)
    assert not outcome.ok
    assert outcome.message.startswith("broken.ipynb failed in cell 1")
    assert "ValueError: broken on purpose" in outcome.message


def test_simulate_command_prints_summary_and_writes_results(tmp_path):
    import json

    import numpy as np

    out = _run("simulate", "--n-links", "10", "--t-end", "1.0", "--json",
               "--output", str(tmp_path / "run.npz"))
    assert out.returncode == 0, out.stderr
    summary = json.loads(out.stdout)
    assert 0 < summary["mas"] < 1 and summary["complete"] is True
    # where the run lies between the elastic and fluid regimes: the paper's rod, deep in the elastic one
    assert 0 < summary["regime"]["moment_ratio"] < 0.1 and summary["regime"]["frequency_ratio"] > 0
    data = np.load(tmp_path / "run.npz")
    assert data["phi"].shape == (1001, 10) and data["com"].shape == (1001, 2)
    out = _run("simulate", "--n-links", "10", "--t-end", "1.0")
    assert "MAS =" in out.stdout and "N = 10" in out.stdout and "regime: f/f1 = " in out.stdout
    out = _run("simulate", "--taper", "1.5")
    assert out.returncode == 2 and "taper = 1.5 is out of range" in out.stderr
    out = _run("simulate", "--help")
    for option in ("--amplitude", "--n-links", "--youngs-modulus", "--taper", "--until-converged"):
        assert option in out.stdout


def test_bench_runs_and_prints_its_table():
    import io

    from anguilla.collection import bench

    stream = io.StringIO()
    rows = bench.run(sizes=(10, 40), t_end=1.0, repeats=1, baseline_time=0.005, stream=stream)
    text = stream.getvalue()
    assert "speed-up vs baseline" in text and "first call in a fresh process" in text
    assert [r["n_links"] for r in rows] == [10, 40] and rows[1]["speedup"] > 1


def test_work_precision_bench_prints_and_plots(tmp_path):
    import io

    from anguilla.collection import bench

    stream = io.StringIO()
    rows = bench.work_precision(cases=((0.025, "base"),), t_end=1.0, repeats=1, stream=stream,
                                figure=str(tmp_path / "wp.png"),
                                setups=[("tolerance", {"tolerance": 1e-3}), ("fixed dt", {"dt": 5e-4})],
                                scipy_setups=[("BDF", 1e-5)])
    text = stream.getvalue()
    assert "work-precision, base" in text and "scipy BDF rtol 1e-05" in text
    assert {r["family"] for r in rows} == {"tolerance", "fixed dt", "scipy BDF"}
    assert "simulate's default (tolerance 1e-3)" in text
    assert all(np.isfinite(r["error"]) for r in rows)
    assert (tmp_path / "wp.png").stat().st_size > 1000


def test_every_module_is_reachable_from_the_package():
    import pkgutil

    names = {m.name for m in pkgutil.iter_modules(anguilla.__path__) if not m.name.startswith("_")}
    names -= {"cli"}  # the command line is python -m anguilla
    for name in sorted(names):
        assert getattr(anguilla, name).__name__ == f"anguilla.{name}"
    assert anguilla.AccuracyWarning.__name__ == "AccuracyWarning"


def test_simulate_command_takes_the_fluid_model():
    import json

    from anguilla import cli
    from anguilla.simulator import simulation

    assert cli.HYDRODYNAMICS is simulation.HYDRODYNAMICS  # one list, anguilla.common.choices
    out = _run("simulate", "--n-links", "10", "--t-end", "1.0", "--json", "--hydrodynamics", "resistive+reactive")
    assert out.returncode == 0, out.stderr
    summary = json.loads(out.stdout)
    assert summary["parameters"]["hydrodynamics"] == "resistive+reactive" and 0 < summary["mas"] < 1
    out = _run("simulate", "--hydrodynamics", "potential")
    assert out.returncode == 2 and "invalid choice" in out.stderr


def test_simulate_command_refuses_a_crumpling_rod_in_one_line_and_names_the_fluid():
    # the new user's case: B = 4.9 cm turns by 10.5 rad per link at N = 40 (the rod crumples)
    out = _run("simulate", "--amplitude", "0.049", "--t-end", "1")
    assert out.returncode == 1 and out.stdout == ""
    lines = out.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: the preferred curvature turns by up to 10.50 rad")
    assert "--allow-unreliable" in lines[0] and "cli.py" not in out.stderr
    # asked for, it runs, with the warning as one line that does not quote the CLI's source
    out = _run("simulate", "--amplitude", "0.049", "--t-end", "0.05", "--n-links", "10", "--allow-unreliable")
    assert "warning (DiscretisationWarning): the preferred curvature turns" in out.stderr
    assert "cli.py" not in out.stderr and "res = simulation.simulate(" not in out.stderr
    out = _run("simulate", "--n-links", "10", "--t-end", "0.5", "--no-fluid")
    assert out.returncode == 0 and "fluid: none" in out.stdout
    out = _run("simulate", "--n-links", "10", "--t-end", "0.5", "--hydrodynamics", "resistive+reactive")
    assert "fluid: Taylor's drag + Lighthill's reactive forces" in out.stdout


def test_the_choices_the_command_line_offers_need_no_numpy():
    code = "import sys, anguilla.common.choices, anguilla.cli; assert 'numpy' not in sys.modules, 'numpy imported'"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert out.returncode == 0, out.stderr


def test_simulate_command_takes_the_muscle_and_cpg_drives():
    # --actuation: the command line gives the same run as the library's muscle drives
    import json

    import anguilla
    from anguilla import cli
    from anguilla.drives import muscles as md

    assert cli.FEEDBACK_KINDS == md.FEEDBACK_KINDS and cli.FEEDBACK_INPUTS == md.FEEDBACK_INPUTS
    common = ["--n-links", "10", "--t-end", "1.0", "--youngs-modulus", "2e5", "--scheme", "extrapolated", "--json"]
    out = _run("simulate", "--actuation", "cpg", "--feedback", "magnitude", "--gain", "50", "--duty", "0.3", *common)
    assert out.returncode == 0, out.stderr
    summary = json.loads(out.stdout)
    drive = md.PhaseChain(frequency=2.0, wavelength=0.2, duty=0.3, feedback="magnitude", gain=50.0)
    res = anguilla.simulate(activation=md.WilliamsMuscles(drive), n_links=10, t_end=1.0, youngs_modulus=2e5,
                            scheme="extrapolated")
    assert summary["mas"] == res.mas and summary["parameters"]["activation"] == "<WilliamsMuscles>"
    out = _run("simulate", "--actuation", "lamprey-muscles", "--n-links", "10", "--t-end", "1.0")
    assert out.returncode == 0, out.stderr
    assert "drive: WilliamsMuscles (BurstDrive)" in out.stdout and "B = " not in out.stdout
    # recruitment feedback: the same run as the library's
    out = _run("simulate", "--actuation", "lamprey-muscles", "--hold-amplitude", "8", "--recruitment-gain", "3", *common)
    assert out.returncode == 0, out.stderr
    held = md.WilliamsMuscles(md.BurstDrive(frequency=2.0, wavelength=0.2), recruitment=md.Recruitment(8.0, gain=3.0))
    res = anguilla.simulate(activation=held, n_links=10, t_end=1.0, youngs_modulus=2e5, scheme="extrapolated")
    assert json.loads(out.stdout)["mas"] == res.mas


def test_kinematics_command_reads_a_midline_table_as_the_library_does(tmp_path):
    # fishmechr's lamprey trial as shipped (two untracked frames first): the command leaves them out,
    # says so, and prints what kinematics.analyse gives for the same midline
    import io
    from contextlib import redirect_stderr, redirect_stdout

    from anguilla import cli
    from anguilla.analysis import kinematics
    from anguilla.common import published

    path = str(Path(_bootstrap.ROOT) / "data" / "literature" / "fishmechr-lamprey-trial.csv")
    out, err = io.StringIO(), io.StringIO()
    with redirect_stdout(out), redirect_stderr(err):
        code = cli.main(["kinematics", path, "--posterior-from", "0.2"])
    assert code == 0, err.getvalue()
    assert "frames 0-1 of the table have no tracked point" in err.getvalue()
    trial = published.lamprey_trial()
    k = kinematics.analyse(trial.t, trial.x, trial.y, posterior_from=0.2)
    assert k.summary() in out.getvalue()
    assert out.getvalue().count("  cycle ") == len(k.cycles) == 4
    # a table in cm without a unit suffix, a missing point, and an unknown column are read too
    t, x, y, dropped = kinematics.read_midline_csv(path)
    rows = ["frame,t,point,x,y,score"] + [
        f"{i},{t[i]},{j + 1},{'' if (i, j) == (10, 5) else x[i, j] * 100},{y[i, j] * 100},0.9"
        for i in range(t.size) for j in range(x.shape[1])]
    table = tmp_path / "cm.csv"
    table.write_text("\n".join(rows))
    t2, x2, y2, dropped2 = kinematics.read_midline_csv(table, units="cm")
    assert dropped == [0, 1] and dropped2 == []
    assert np.isnan(x2[10, 5]) and np.allclose(np.nan_to_num(x2), np.nan_to_num(np.where(np.isnan(x2), np.nan, x)))
    with pytest.raises(ValueError, match="give the coordinates' unit"):
        kinematics.read_midline_csv(table)


def test_simulate_command_takes_a_named_body():
    import json

    from anguilla.rod import body
    from anguilla import cli

    assert tuple(body.NAMED_BODIES) == cli.NAMED_BODIES  # one list, anguilla.common.choices
    out = _run("simulate", "--n-links", "12", "--t-end", "1.0", "--json", "--body", "american-eel", "--fin-depth", "0.03",
               "--hydrodynamics", "resistive+reactive")
    assert out.returncode == 0, out.stderr
    summary = json.loads(out.stdout)
    assert summary["parameters"]["body"]["name"] == "american-eel"
    assert "fin_depth = 0.03" in summary["parameters"]["body"]["source"] and summary["parameters"]["body"]["n_links"] == 12
    assert "radius" not in summary["parameters"]
    # the juvenile lamprey of the viscosity experiment, muscle-driven in 10x water: its own length and E,
    # the burst wave one body long, and the regime number printed
    out = _run("simulate", "--n-links", "12", "--t-end", "1.0", "--json", "--body", "juvenile-sea-lamprey",
               "--viscosity", "0.01", "--actuation", "lamprey-muscles")
    assert out.returncode == 0, out.stderr
    summary = json.loads(out.stdout)
    assert summary["parameters"]["body"]["length"] == 0.14 and summary["parameters"]["viscosity"] == 0.01
    assert "Long et al. 2002" in summary["parameters"]["body"]["source"]
    assert 0 < summary["regime"]["frequency_ratio"] < 1 and summary["regime"]["moment_ratio"] > 0
