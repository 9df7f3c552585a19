"""What is measured on a run: kinematics, energetics, the muscles' work and phase lags (layer 4).

See anguilla/__init__.py for the layers. Modules are imported on use, not here.
"""
