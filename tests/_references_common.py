"""Span, vehicle and comparison helpers shared by the tests of pviaduct_lite.references."""

import math

import numpy as np

from pviaduct_lite.references import moving_force as mf

# realistic span and vehicle (SI)
L, EI, MU = 32.0, 4e10 * 1.6875, 2700 * 9.0
C_KV, V, G = 1e-3, 100.0, 9.81
M_V = 1.5552e5
M_W = M_V / 8
K_I = K_II = 2e7
ETA_V = 1e5
BEAM = dict(L=L, EI=EI, mu=MU)
T = L / V                                        # crossing time, s
W = (M_V + M_W) * G                              # vehicle weight, N
W1 = mf.natural_frequencies(1, **BEAM)[0]        # rad/s
V_CR = W1 * L / math.pi                          # Frýba's critical speed 2 f_1 L


def w_static_mid(F):
    """F L^3 / (48 EI): Frýba's v_0."""
    return F * L ** 3 / (48 * EI)


def rel(a, b):
    """max |a - b| / max |b|."""
    return np.max(np.abs(np.asarray(a) - b)) / np.max(np.abs(b))
