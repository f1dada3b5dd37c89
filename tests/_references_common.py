"""Span, vehicle and comparison helpers shared by the tests of pviaduct_lite.references."""

import math

import numpy as np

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
# First frequency and critical speed by hand, not from the package: sqrt(EI/mu) =
# sqrt(6.75e10 / 24300) = 5000/3 m^2/s, so Blevins' f_1 = (pi/(2 L^2)) sqrt(EI/mu)
# = 625 pi / 768 Hz (2.5566 Hz) and Frýba's critical speed v_cr = 2 f_1 L = 625 pi / 12 m/s.
F1 = 625 * math.pi / 768                         # Hz
W1 = 2 * math.pi * F1                            # rad/s
V_CR = 625 * math.pi / 12                        # m/s, 163.62


def w_static_mid(F):
    """F L^3 / (48 EI): Frýba's v_0."""
    return F * L ** 3 / (48 * EI)


def rel(a, b):
    """max |a - b| / max |b|."""
    return np.max(np.abs(np.asarray(a) - b)) / np.max(np.abs(b))
