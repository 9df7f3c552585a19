"""anguilla.simulate: its set-up, its routes (the time-stepping drivers), the prescribed-shape route and its result (layer 5).

See anguilla/__init__.py for the layers. Modules are imported on use, not here.
"""
