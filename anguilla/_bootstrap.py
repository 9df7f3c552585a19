"""Set up the project's local virtual environment and re-run a command inside it.

This module is imported by ``python3 -m anguilla`` *before* anything else, with whatever
``python3`` the user has. It therefore uses only the standard library and syntax that old
interpreters can parse (no f-strings), so that a too-old Python gets a clear message rather
than a ``SyntaxError``.

The README's two commands are ``python3 -m anguilla reproduce`` and ``python3 -m anguilla test``.
Run from a source checkout with a Python that is not the checkout's ``.venv``, both first make
sure ``.venv`` exists and holds exactly ``environment.txt`` plus this package (editable) and the
``python3`` Jupyter kernel, then run themselves again with ``.venv``'s Python. A stamp file
(hash of ``environment.txt`` and ``pyproject.toml``) makes this idempotent: a second run
installs nothing.
"""
import hashlib
import os
import subprocess
import sys

from anguilla import _paths  # standard library only

MIN_PYTHON = (3, 10)
ROOT = str(_paths.ROOT)
VENV = os.path.join(ROOT, ".venv")
STAMP = os.path.join(VENV, "anguilla-environment.sha256")
#: the kernel's display name: the one stored in every notebook's metadata, so that JupyterLab,
#: opening a notebook, finds its kernel as stored and does not rewrite the kernelspec
KERNEL_DISPLAY_NAME = "Python 3 (ipykernel)"
_ENV_FLAG = "ANGUILLA_IN_PROJECT_VENV"


class BootstrapError(Exception):
    """Setting up the local environment failed; the message says what to do."""


def _say(message):
    sys.stderr.write("[anguilla] %s\n" % message)
    sys.stderr.flush()


def check_python():
    """Exit with a clear message if this interpreter is older than :data:`MIN_PYTHON`."""
    if tuple(sys.version_info[:2]) < MIN_PYTHON:
        _say(
            "anguilla needs Python >= %d.%d, but this is Python %d.%d.%d (%s).\n"
            "[anguilla] Install a newer Python 3 and run the command again with it, e.g. "
            "'python3.11 -m anguilla test'."
            % (MIN_PYTHON + tuple(sys.version_info[:3]) + (sys.executable,))
        )
        sys.exit(2)


def in_checkout():
    """True if the package is being run from a source checkout (not an installed copy)."""
    return os.path.isfile(os.path.join(ROOT, "pyproject.toml")) and os.path.isfile(
        os.path.join(ROOT, "environment.txt")
    )


def venv_python():
    if os.name == "nt":
        return os.path.join(VENV, "Scripts", "python.exe")
    return os.path.join(VENV, "bin", "python")


def running_in_project_venv():
    return os.path.realpath(sys.prefix) == os.path.realpath(VENV)


def _environment_hash():
    digest = hashlib.sha256()
    for name in ("environment.txt", "pyproject.toml"):
        with open(os.path.join(ROOT, name), "rb") as handle:
            digest.update(handle.read())
    digest.update(("%d.%d" % tuple(sys.version_info[:2])).encode())
    # what the set-up installs besides the packages: a new kernel name means a new set-up
    digest.update(KERNEL_DISPLAY_NAME.encode())
    return digest.hexdigest()


def _run(command, what):
    _say(what)
    try:
        code = subprocess.call(command, cwd=ROOT)
    except OSError as error:
        raise BootstrapError("%s failed: %s" % (what, error))
    if code != 0:
        raise BootstrapError(
            "%s failed (exit code %d) while running:\n    %s"
            % (what, code, " ".join(command))
        )


def ensure_environment():
    """Create or update ``.venv`` so that it matches ``environment.txt``; idempotent."""
    python = venv_python()
    if not os.path.exists(python):
        try:
            import venv  # noqa: F401  (only to give a clear message if it is missing)
        except ImportError:
            raise BootstrapError(
                "this Python has no 'venv' module; on Debian/Ubuntu install python3-venv"
            )
        _run([sys.executable, "-m", "venv", VENV], "creating the virtual environment .venv")
    wanted = _environment_hash()
    try:
        with open(STAMP) as handle:
            if handle.read().strip() == wanted:
                return python
    except (IOError, OSError):
        pass
    _run(
        [python, "-m", "pip", "install", "--disable-pip-version-check", "-q", "-r",
         os.path.join(ROOT, "environment.txt")],
        "installing the pinned packages of environment.txt into .venv (takes a minute once)",
    )
    _run(
        [python, "-m", "pip", "install", "--disable-pip-version-check", "-q", "--no-deps",
         "-e", ROOT],
        "installing the anguilla package (editable) into .venv",
    )
    _run(
        [python, "-m", "ipykernel", "install", "--sys-prefix", "--name", "python3",
         "--display-name", KERNEL_DISPLAY_NAME],
        "registering the 'python3' Jupyter kernel of .venv",
    )
    _run(
        [python, "-c", "from anguilla import simulation; simulation.warm_up()"],
        "compiling the simulator's kernels into numba's cache (once, about 10 s)",
    )
    with open(STAMP, "w") as handle:
        handle.write(wanted + "\n")
    return python


def reexec_in_venv(argv):
    """Set up ``.venv`` if needed and run ``python -m anguilla argv`` with it; never returns.

    Returns without doing anything when already inside ``.venv`` (or when not run from a
    checkout, where the current environment is used as it is).
    """
    if running_in_project_venv() or os.environ.get(_ENV_FLAG) or not in_checkout():
        return
    try:
        python = ensure_environment()
    except BootstrapError as error:
        _say("setting up the environment failed: %s" % error)
        sys.exit(3)
    env = dict(os.environ)
    env[_ENV_FLAG] = "1"
    sys.exit(subprocess.call([python, "-m", "anguilla"] + list(argv), cwd=ROOT, env=env))
