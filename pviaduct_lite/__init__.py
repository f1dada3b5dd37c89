"""pviaduct_lite: vehicles on an infinite periodic viaduct under a Rayleigh wave.

Reproduces "Influence of different vehicle models on the dynamic response of
periodic viaducts subjected to seismic waves" with finite elements of one span,
the Floquet transform and Fourier series of the interaction force.  SI units
(m, kg, s, N, Pa, rad) everywhere; frequencies in Hz only where named ``f``.
"""

__version__ = "0.1.0"

from .model.parameters import Parameters, ParameterError  # noqa: F401
