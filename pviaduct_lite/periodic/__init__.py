"""The periodic method: the cell, Floquet reduction, bands, the Rayleigh wave and the
seismic response, moving-load receptances, sampling, the frequency integral and the
vehicle-viaduct interaction (eqs. 3-11).

Nothing is re-exported here; import the modules by name, e.g.
``from pviaduct_lite.periodic import cell``.
"""
