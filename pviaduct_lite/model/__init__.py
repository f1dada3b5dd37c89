"""The model: parameters, the Cole-Cole material, sections, elements, members and planes.

Nothing is re-exported here; import the modules by name, e.g.
``from pviaduct_lite.model import parameters``.
"""
