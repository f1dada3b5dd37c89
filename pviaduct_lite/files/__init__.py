"""Files: where data and outputs live, JSON writing, the numerics' content hash.

Nothing is re-exported here; import the modules by name, e.g.
``from pviaduct_lite.files import paths``.
"""
