"""The collection's machinery: experiments, sweeps, the data/ cache, reproduce, the catalogue, bench, the style (layer 6).

See anguilla/__init__.py for the layers. Modules are imported on use, not here.
"""
