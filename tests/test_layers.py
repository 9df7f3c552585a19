"""The package's architecture (anguilla/__init__.py): every module in a subpackage named for its role,
no import cycles, no import from a higher layer, and the old flat module names kept.

Every ``import``/``from ... import`` of an anguilla module is found by parsing the source, inside
functions too, so that a deferred import cannot hide a cycle.
"""
import ast
import importlib
import subprocess
import sys
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parent.parent / "anguilla"

#: the subpackages by role, in the order of their layers (anguilla/__init__.py)
LAYERS = {"common": 0, "theory": 1, "shapes": 2, "rod": 2, "fluids": 3, "drives": 3, "analysis": 4,
          "simulator": 5, "collection": 6}
#: the modules that stay at the top: the package itself, its set-up and the command line
TOP = {"anguilla": 0, "anguilla._paths": 0, "anguilla._aliases": 0, "anguilla._bootstrap": 0,
       "anguilla.cli": 7, "anguilla.__main__": 7}


def _modules():
    """Every module of the package, by dotted name (a package by its own name)."""
    found = {}
    for path in PACKAGE.rglob("*.py"):
        parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
        name = ".".join(parts[:-1] if parts[-1] == "__init__" else parts)
        found[name] = path
    return found


MODULES = _modules()


def _resolve(name):
    """The module a dotted import name refers to: itself, or the package that holds the name."""
    while name not in MODULES and "." in name:
        name = name.rpartition(".")[0]
    return name


def _imports(path):
    """The anguilla modules (dotted) that ``path`` imports, anywhere in the file, and any old names used."""
    tree = ast.parse(path.read_text())
    found, old = set(), set()
    for node in ast.walk(tree):
        names = []
        if isinstance(node, ast.ImportFrom) and node.level == 0 and node.module \
                and node.module.split(".")[0] == "anguilla":
            names = [f"{node.module}.{a.name}" for a in node.names]
        elif isinstance(node, ast.Import):
            names = [a.name for a in node.names if a.name.split(".")[0] == "anguilla"]
        elif isinstance(node, ast.Call) and getattr(node.func, "attr", "") == "import_module" \
                and node.args and isinstance(node.args[0], ast.Constant) \
                and str(node.args[0].value).startswith("anguilla."):
            names = [str(node.args[0].value)]
        for name in names:
            if name.endswith(".__version__"):
                found.add("anguilla")
                continue
            if name not in MODULES and name.rpartition(".")[0] == "anguilla" and name not in MODULES:
                old.add(name)
            found.add(_resolve(name))
    return found, old


def _layer(module):
    if module in TOP:
        return TOP[module]
    return LAYERS[module.split(".")[1]]


GRAPH = {m: _imports(p)[0] - {m} for m, p in MODULES.items()}


def test_every_module_is_in_a_subpackage_named_for_its_role():
    stray = [m for m in MODULES if m not in TOP and m.split(".")[1] not in LAYERS]
    assert not stray, f"modules outside the subpackages by role: {stray}"
    assert set(LAYERS) == {m.split(".")[1] for m in MODULES if m.count(".") == 1 and m not in TOP}


def test_the_library_names_no_module_by_its_old_flat_name():
    # the old names (anguilla._aliases) are for users; inside the package each module is named where it is
    used = {m: _imports(p)[1] for m, p in MODULES.items() if m not in ("anguilla", "anguilla._aliases")}
    used = {m: names for m, names in used.items() if names}
    assert not used, f"old module names used inside the package: {used}"


def test_no_module_imports_from_a_higher_layer_or_a_peer_subpackage():
    upward = []
    for m, deps in GRAPH.items():
        if m == "anguilla":
            continue  # the package's lazy __getattr__ names every module
        for d in deps:
            if d == "anguilla":
                continue  # the package itself (__version__, the aliases), imported first by everyone
            same_package = m not in TOP and d not in TOP and m.split(".")[1] == d.split(".")[1]
            if _layer(d) > _layer(m) or (_layer(d) == _layer(m) and not same_package and m not in TOP and d not in TOP):
                upward.append((m, d))
    assert not upward, f"imports from a higher layer or a peer subpackage: {upward}"


def test_no_import_cycles():
    graph = {m: {d for d in deps if d != "anguilla"} for m, deps in GRAPH.items() if m != "anguilla"}
    state = {}

    def visit(m, path):
        state[m] = "open"
        for d in sorted(graph.get(m, ())):
            if state.get(d) == "open":
                raise AssertionError(f"import cycle: {' -> '.join(path + [m, d])}")
            if d not in state:
                visit(d, path + [m])
        state[m] = "done"

    for m in sorted(graph):
        if m not in state:
            visit(m, [])


def test_the_layer_test_sees_an_upward_import(tmp_path):
    # the parser finds imports inside functions, and an import of a module by a dotted name
    source = tmp_path / "m.py"
    source.write_text("def f():\n    from anguilla.collection import sweep\n    import anguilla.rod.body\n")
    assert _imports(source)[0] == {"anguilla.collection.sweep", "anguilla.rod.body"}
    source.write_text("from anguilla import stepper\n")
    assert _imports(source)[1] == {"anguilla.stepper"}


# --- the old flat module names (anguilla._aliases) -----------------------------------------------

OLD_NAMES = sorted(importlib.import_module("anguilla._aliases").MOVED)


@pytest.mark.parametrize("old", OLD_NAMES)
def test_an_old_module_path_is_the_new_module(old):
    from anguilla import _aliases

    targets = [importlib.import_module("anguilla." + t) for t in _aliases.MOVED[old]]
    module = importlib.import_module("anguilla." + old)
    if len(targets) == 1:
        assert module is targets[0]  # one object: monkeypatching and isinstance agree
        assert module.__spec__.name == targets[0].__name__  # its own spec, not the alias's
    else:
        for target in targets:  # a split module: every public name of each new place
            for name in getattr(target, "__all__", [n for n in vars(target) if not n.startswith("_")]):
                assert getattr(module, name) is getattr(target, name)
        with pytest.raises(AttributeError, match=f"anguilla.{old}' has no attribute 'no_such_name'"):
            getattr(module, "no_such_name")


def test_old_names_import_as_before_in_a_fresh_interpreter():
    # what the notebooks and users' scripts do, with nothing imported beforehand
    code = ("import anguilla, anguilla.stepper\n"
            "from anguilla import activation, experiments, rod, prescribed, muscle_drive, linearised\n"
            "from anguilla.simulation import simulate\n"
            "assert anguilla.stepper is anguilla.simulator.routes\n"
            "assert activation.SineCurvature is anguilla.shapes.curvature.SineCurvature\n"
            "assert rod.accelerations is anguilla.rod.mechanics.accelerations\n"
            "assert prescribed.Profile is anguilla.shapes.profiles.Profile\n"
            "assert muscle_drive.muscle_work is anguilla.analysis.muscle_work.muscle_work\n"
            "assert linearised.measure_mode is anguilla.simulator.modes.measure_mode\n"
            "assert experiments.swim_point.point_id == 'anguilla.experiments:swim_point'\n")
    subprocess.run([sys.executable, "-c", code], check=True, cwd=PACKAGE.parent)


def test_a_name_that_never_existed_is_an_attribute_error():
    import anguilla

    with pytest.raises(AttributeError, match="has no attribute 'stepperx'"):
        anguilla.stepperx
    with pytest.raises(ModuleNotFoundError):
        importlib.import_module("anguilla.stepperx")


def test_the_checkout_paths_are_the_checkout():
    from anguilla import _paths

    assert _paths.ROOT == PACKAGE.parent
    assert (_paths.DATA / "README.md").is_file() and (_paths.NOTEBOOKS / "explore.ipynb").is_file()


# modules whose tests live in a file named after what they serve rather than after the module
TESTED_IN = {"reproduce": "test_notebooks.py", "catalogue": "test_notebooks.py",
             "bench": "test_cli.py", "_bootstrap": "test_cli.py", "__main__": "test_cli.py",
             "_kernels": "test_kernels.py", "anguilla": "test_cli.py",
             "_paths": "test_layers.py", "_aliases": "test_layers.py",
             "profiles": "test_prescribed.py", "modes": "test_linearised.py",
             "muscle_work": "test_muscles.py",
             # parts of anguilla.simulate, tested through it
             "choices": "test_cli.py", "result": "test_simulation.py", "setup": "test_bad_inputs.py"}


def test_every_module_has_its_test_file():
    tests = Path(__file__).resolve().parent
    stems = {m.rpartition(".")[2] for m in MODULES if m.count(".") != 1 or m in TOP}
    missing = [s for s in stems if not (tests / TESTED_IN.get(s, f"test_{s}.py")).is_file()]
    assert not missing, f"library modules without tests/test_<module>.py: {missing}"


def test_no_function_outside_the_kernels_is_longer_than_120_lines():
    # code lines, from the end of the docstring to the last line (a docstring documents, it does not branch)
    long = []
    for name, path in MODULES.items():
        if path.name == "_kernels.py":
            continue
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                first = node.body[0]
                has_doc = isinstance(first, ast.Expr) and isinstance(first.value, ast.Constant) \
                    and isinstance(first.value.value, str)
                start = first.end_lineno + 1 if has_doc else node.lineno
                if node.end_lineno - start + 1 > 120:
                    long.append(f"{name}.{node.name} ({node.end_lineno - start + 1} lines)")
    assert not long, f"functions over 120 lines: {long}"


def test_the_step_and_the_prescribed_route_take_records():
    # the compiled kernels' arguments come grouped in records (namedtuples), as the main loop's do
    tree = ast.parse((PACKAGE / "rod" / "_kernels.py").read_text())
    counts = {n.name: len(n.args.args) for n in tree.body if isinstance(n, ast.FunctionDef)}
    for name in ("run", "_sbdf_step", "run_prescribed", "_prescribed_accel"):
        assert counts[name] <= 12, (name, counts[name])


FLUID_MODELS = {"TaylorDrag", "TaylorDragForcing", "ReactiveForcing", "UniformCurrent", "LinkModel", "ForceLaw"}


@pytest.mark.parametrize("module", ["anguilla.rod.mechanics", "anguilla.simulator.routes", "anguilla.analysis.energetics"])
def test_the_rod_the_routes_and_the_energetics_name_no_fluid_model(module):
    # they know the fluid only through the forcing protocol (anguilla.fluids.forcing)
    path = MODULES[module]
    imported = _imports(path)[0]
    assert not imported & {"anguilla.fluids.resistive", "anguilla.fluids.reactive"}, imported
    names = {n.id for n in ast.walk(ast.parse(path.read_text())) if isinstance(n, ast.Name)} | \
        {n.attr for n in ast.walk(ast.parse(path.read_text())) if isinstance(n, ast.Attribute)}
    assert not names & FLUID_MODELS, names & FLUID_MODELS


def test_star_imports_of_old_names_give_the_old_modules_names():
    code = ("from anguilla.prescribed import *\nfrom anguilla.muscle_drive import *\nfrom anguilla.rod import *\n"
            "names = dir()\nassert all(n in names for n in ('Profile', 'simulate_prescribed', 'muscle_work',"
            " 'WilliamsMuscles', 'accelerations'))\nimport anguilla.rod\nassert 'positions' in dir(anguilla.rod)\n")
    subprocess.run([sys.executable, "-c", code], check=True, cwd=PACKAGE.parent)
