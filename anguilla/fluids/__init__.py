"""The forces of the fluid on the rod's links: the forcing protocol, Taylor's resistive drag, Lighthill's reactive forces (layer 3).

See anguilla/__init__.py for the layers. Modules are imported on use, not here.
"""
