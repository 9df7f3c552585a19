"""The rod: its body, its mechanics (App. B), their compiled kernels and the linearised rod (layer 2).

See anguilla/__init__.py for the layers. ``anguilla.rod`` was, before the subpackages, the module
now :mod:`anguilla.rod.mechanics`; its names are still reachable here (``anguilla.rod.accelerations``),
looked up in :mod:`anguilla.rod.mechanics` on first use.
"""
import importlib


def _public(module):
    return getattr(module, "__all__", None) or [n for n in vars(module) if not n.startswith("_")]


def __getattr__(name):
    if name == "__all__":  # from anguilla.rod import *: the old module's names
        return _public(importlib.import_module("anguilla.rod.mechanics"))
    if name.startswith("__"):
        raise AttributeError(name)
    mechanics = importlib.import_module("anguilla.rod.mechanics")
    try:
        return getattr(mechanics, name)
    except AttributeError:
        raise AttributeError(f"module 'anguilla.rod' has no attribute {name!r}") from None


def __dir__():
    return sorted(set(globals()) | set(_public(importlib.import_module("anguilla.rod.mechanics"))))
