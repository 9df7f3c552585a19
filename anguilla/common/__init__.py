"""Foundations: input checks, units, the string options, midline tables and the published numbers (layer 0).

See anguilla/__init__.py for the layers. Modules are imported on use, not here.
"""
