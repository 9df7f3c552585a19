"""Preferred curvatures and shapes: intrinsic shapes, curvature waveforms, calcium activation, prescribed profiles, Fig. 7's families (layer 2).

See anguilla/__init__.py for the layers. Modules are imported on use, not here.
"""
