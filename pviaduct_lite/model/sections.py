"""Cross-section constants of the beam (rectangle) and the pier (circle).

SI units: m, m^2, m^4.  "The model" page, members.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from scipy.special import zeta


@dataclass(frozen=True)
class Section:
    """Constants of one member's cross-section.

    A: area; I_bend_in: second moment for in-plane bending; I_bend_out: for
    out-of-plane bending; J: Saint-Venant torsion constant; I_p: polar second
    moment used for the rotary inertia of torsion (rho I_p per unit length).
    """

    A: float
    I_bend_in: float
    I_bend_out: float
    J: float
    I_p: float


def rectangle_torsion_constant(a: float, b: float) -> float:
    r"""Saint-Venant torsion constant of a solid a x b rectangle, m^4.

    Series solution of the Prandtl stress function (Timoshenko & Goodier 1970,
    Sec. 109), with a the longer and b the shorter side:

    .. math:: J = \frac{a b^3}{3}\left[1 - \frac{192}{\pi^5}\frac{b}{a}
              \sum_{n=1,3,5,\dots} \frac{1}{n^5}\tanh\frac{n\pi a}{2b}\right]

    The sum is evaluated as sum 1/n^5 - sum (1 - tanh)/n^5: the first is exactly
    (31/32) zeta(5) over odd n, the second decays like e^{-n pi a/b} and is
    summed until its terms underflow, so J is exact to round-off.
    """
    if a <= 0 or b <= 0:
        raise ValueError("rectangle sides must be > 0")
    a, b = max(a, b), min(a, b)
    tail, n = 0.0, 1
    while True:
        arg = n * math.pi * a / b
        # 1 - tanh(arg/2) = 2 e^{-arg} / (1 + e^{-arg}), with arg/2 = n pi a / (2 b)
        term = 2.0 * math.exp(-arg) / (1.0 + math.exp(-arg)) / n**5
        tail += term
        if term <= 1e-18 * tail or n > 10001:
            break
        n += 2
    s = 31.0 / 32.0 * float(zeta(5.0)) - tail
    return a * b**3 / 3.0 * (1.0 - 192.0 / math.pi**5 * (b / a) * s)


def rectangle_torsion_roark(a: float, b: float) -> float:
    """Roark's approximation of the same constant (Young & Budynas 2002, Table 10.7).

    J = a b^3 [1/3 - 0.21 (b/a) (1 - (b/a)^4 / 12)], a >= b; error < 0.5 %.
    Used only as an independent check of :func:`rectangle_torsion_constant`.
    """
    a, b = max(a, b), min(a, b)
    r = b / a
    return a * b**3 * (1.0 / 3.0 - 0.21 * r * (1.0 - r**4 / 12.0))


def beam_section(w: float, h: float) -> Section:
    """Rectangular beam w (lateral) x h (vertical).

    In-plane bending about y uses I_y = w h^3 / 12, out-of-plane bending about z
    uses I_z = h w^3 / 12; the torsional rotary inertia is rho (I_y + I_z).
    """
    Iy = w * h**3 / 12.0
    Iz = h * w**3 / 12.0
    return Section(A=w * h, I_bend_in=Iy, I_bend_out=Iz,
                   J=rectangle_torsion_constant(w, h), I_p=Iy + Iz)


def circle_section(R: float) -> Section:
    """Solid circular pier of radius R: A = pi R^2, I = pi R^4 / 4, J = pi R^4 / 2."""
    I = math.pi * R**4 / 4.0
    return Section(A=math.pi * R**2, I_bend_in=I, I_bend_out=I, J=2 * I, I_p=2 * I)
