"""The rod: its body, its mechanics (App. B), their compiled kernels and the linearised rod (layer 2).

See anguilla/__init__.py for the layers. ``anguilla.rod`` was, before the subpackages, the module
now :mod:`anguilla.rod.mechanics`; its names are still reachable here (``anguilla.rod.accelerations``),
looked up in :mod:`anguilla.rod.mechanics` on first use.
"""
import importlib


def __getattr__(name):
    if name.startswith("__"):
        raise AttributeError(name)
    mechanics = importlib.import_module("anguilla.rod.mechanics")
    try:
        return getattr(mechanics, name)
    except AttributeError:
        raise AttributeError(f"module 'anguilla.rod' has no attribute {name!r}") from None
