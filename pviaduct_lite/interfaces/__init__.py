"""Interfaces: the command line (``python -m pviaduct_lite``) and the benchmark.

Nothing is re-exported here; import the modules by name, e.g.
``from pviaduct_lite.interfaces import cli``.
"""
