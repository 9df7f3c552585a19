"""The paper's analysis: Taylor's swimming, Jacobi elliptic functions, cnoidal waves and Melnikov's function (layer 1).

See anguilla/__init__.py for the layers. Modules are imported on use, not here.
"""
