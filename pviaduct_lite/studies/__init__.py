"""Studies built on the periodic method: the paper's example, the claim map and its
sweeps, contact loss and the book's figures.

Nothing is re-exported here; import the modules by name, e.g.
``from pviaduct_lite.studies import example``.
"""
