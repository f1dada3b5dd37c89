"""The frequency integral of eq. 3: unit moving load components in the time domain (chapter 5).

The j-th unit moving load component is G_j(x, t) = delta(x - xi(t)) e^{i psi' t} e^{i Omega_j t}
with xi = xi0 + v t, psi' = omega_s - k_s v, Omega_j = 2 pi j v / L.  Its space-time
transform is 2 pi e^{i k xi0} delta(omega - Omega_j - k v - psi'), so (eq. 3)

    chi_j(x, t) = 1/(2 pi v) int e^{i k_j xi0} h(x, k_j, omega) e^{i omega t} d omega,
    k_j = (omega - Omega_j - psi') / v = k_0 - 2 pi j / L,

The paper writes the components with the wave's phase at the vehicle, e^{i psi(t)},
psi(t) = omega_s t - k_s xi(t) = psi' t - k_s xi0, hence its phase e^{i(k_j - k_s) xi0}.
The two differ by the constant e^{-i k_s xi0}; here every series along the path
(seismic displacement, unit responses, force; :mod:`pviaduct_lite.periodic.sampling`) is
written in the one basis e^{i psi' t} e^{i Omega_k t}, so the components must be
too.  Mixing the two bases (as this module once did) is invisible at the paper's
xi0 = 0 and wrong otherwise; the time-domain solver (:mod:`pviaduct_lite.time_domain`) found it, and a
test now checks that starting the vehicle earlier is a pure shift of time.

h being the response to the distributed load e^{i(omega t - k x)}
(:mod:`pviaduct_lite.periodic.receptance`).  The integral is the paper's DFT on the grid
of :func:`pviaduct_lite.periodic.sampling.sampling`: n_freq points omega_m = m d_omega,
|m| <= (n_freq - 1)/2, d_omega = 2 pi / (n_freq dt), dt = dt_elements (L / n_beam) / v;
the time response is periodic with period 2 pi / d_omega (320 s on the paper's grid).

Optionally the integrand is evaluated on the line omega - i eps ("exponential
window"): the integral then gives chi e^{-eps t} and is multiplied back by
e^{eps t}; the periodic images are damped by e^{-eps 2 pi / d_omega}.

SI units: s, rad/s, m, and the response per unit load amplitude (m/N).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from .cell import Cell, build_cell
from ..model.material import Modulus
from ..model.parameters import Parameters
from ..model.planes import check_plane
from .joint_load import JointLoad
from .receptance import MovingLoadCell
from .sampling import sampling

#: the band of the deck acceleration, Hz: EN 1990/A1 A2.4.4.2.1 takes frequencies up to
#: max(30 Hz, 1.5 f_0, f_3); for the paper's spans f_3 is about 23 Hz, so 30 Hz.  The
#: band also keeps the result off the grid's top frequency pi/dt (94 Hz on the paper's
#: grid), up to which the force's step at every joint reaches.
ACCELERATION_BAND_HZ = 30.0


@dataclass
class ContactResponse:
    """chi_j at the moving contact point during the passage of the cell's span.

    ``chi[c, i]`` is the response (m/N) at beam node x[c] (m) at time t[c] =
    (x[c] - xi0)/v (s), to harmonic j[i]; psi_dot = psi' (rad/s).  ``chi_tt``
    (if computed) is the acceleration d^2 chi_j / dt^2 of that beam node, the node
    held fixed (m/s^2 per N): the deck acceleration under the vehicle.
    """

    x: NDArray
    t: NDArray
    j: NDArray
    chi: NDArray
    psi_dot: float | complex
    v: float
    L: float
    chi_tt: NDArray | None = None
    #: (C,) the response to the joint's sawtooth load e^{i psi' t} S(t - t_0), S = 1/2 -
    #: tau/T (:mod:`~pviaduct_lite.periodic.joint_load`), and its acceleration (C,)
    chi_jump: NDArray | None = None
    chi_jump_tt: NDArray | None = None

    @property
    def n_samples(self) -> int:
        return len(self.x)

    def select(self, j: NDArray) -> "ContactResponse":
        """The responses to a subset ``j`` of the computed harmonics (a study in N)."""
        pos = {int(jj): i for i, jj in enumerate(self.j)}
        missing = [int(jj) for jj in j if int(jj) not in pos]
        if missing:
            raise ValueError(f"the contact responses lack the harmonics {missing}")
        idx = [pos[int(jj)] for jj in j]
        return ContactResponse(x=self.x, t=self.t, j=np.asarray(j), chi=self.chi[:, idx],
                               psi_dot=self.psi_dot, v=self.v, L=self.L,
                               chi_tt=None if self.chi_tt is None else self.chi_tt[:, idx],
                               chi_jump=self.chi_jump, chi_jump_tt=self.chi_jump_tt)

    def samples(self, n: int) -> "ContactResponse":
        """The first ``n`` contact samples (e.g. without the span's end sample)."""
        def cut(a):
            return None if a is None else a[:n]
        return ContactResponse(x=self.x[:n], t=self.t[:n], j=self.j, chi=self.chi[:n],
                               psi_dot=self.psi_dot, v=self.v, L=self.L,
                               chi_tt=cut(self.chi_tt), chi_jump=cut(self.chi_jump),
                               chi_jump_tt=cut(self.chi_jump_tt))


#: frequencies per vectorised block of a frequency integral (memory ~ BATCH * 50 kB)
BATCH = 4000


def contact_response(p: Parameters, plane: str, harmonics: NDArray, psi_dot: float,
                     modulus: Modulus | None = None, eps: float = 0.0,
                     batch: int = BATCH, cell_solver: MovingLoadCell | None = None,
                     cell: Cell | None = None, with_end: bool = False,
                     acceleration: bool = False) -> ContactResponse:
    """chi_j(xi(t), t) of eq. 3 while the vehicle crosses the cell's beam.

    Parameters
    ----------
    p : Parameters
        Model inputs (v, xi0, n_freq, dt_elements, mesh, material).
    plane : {'in', 'out'}
    harmonics : array of int
        The j of the load components.
    psi_dot : float or complex
        psi' = omega_s - k_s v, rad/s (0 for a constant or weight load).  A complex
        value sigma with Im sigma = -eps < 0 is a load growing as e^{eps t}, the free
        vibrations of :mod:`~pviaduct_lite.periodic.stability`: its integration line is
        the window's, so that the wavenumber k_0 = (omega - i eps - sigma)/v stays real.
    modulus : callable, optional
        E(omega) (default Cole-Cole); must accept complex omega if eps > 0.
    eps : float
        Exponential-window shift, 1/s (0 = the paper's plain DFT).
    batch : int
        Frequencies per vectorised block (memory ~ batch * 50 kB).
    cell_solver, cell : optional
        A receptance solver, or the assembled cell to build one on (built once per run).
    with_end : bool
        Add the sample at the end of the span (x = L, just before the next joint) to the
        60 of the paper (ignored if ``cell_solver`` is given: its contacts count).
    acceleration : bool
        Also integrate the fixed node's acceleration: the integrand times
        (i omega)^2 on the integration line, (i (omega - i eps))^2 with the window,
        over |omega| <= 2 pi ACCELERATION_BAND_HZ (the band of EN 1990 A2.4.4.2.1).
    """
    return contact_responses(p, plane, [(harmonics, psi_dot, acceleration)], modulus=modulus,
                             eps=eps, batch=batch, cell_solver=cell_solver, cell=cell,
                             with_end=with_end)[0]


def _exponent(psi_dot: complex, eps: float) -> float | complex:
    """psi' as given: a float, or a complex sigma on the integration line (Im sigma =
    -eps), a growing load whose wavenumbers stay real on that line."""
    z = complex(psi_dot)
    if z.imag == 0.0:
        return z.real
    if not np.isclose(-z.imag, eps, rtol=1e-12, atol=0.0):
        raise ValueError(f"psi_dot = {z:.6g} rad/s: a complex psi' needs the integration "
                         f"line eps = -Im psi' = {-z.imag:.6g} 1/s (got eps = {eps:g}); a "
                         "decaying load (Im psi' > 0) has no causal steady response here")
    return z


def contact_responses(p: Parameters, plane: str,
                      requests: list[tuple[NDArray, float, bool]],
                      modulus: Modulus | None = None, eps: float = 0.0, batch: int = BATCH,
                      cell_solver: MovingLoadCell | None = None, cell: Cell | None = None,
                      with_end: bool = False, jump: bool = False) -> list[ContactResponse]:
    """Several :func:`contact_response` integrals over one frequency grid.

    ``requests`` holds (harmonics, psi_dot, acceleration) per integral, e.g. the
    seismic family (psi') and the weight family (psi' = 0) of one plane; the part of
    the cell's receptance that depends on the frequency only is computed once per
    frequency block and shared.  Returns one ContactResponse per request.  ``jump``
    also integrates the response to the joint's sawtooth load (``chi_jump``, and
    ``chi_jump_tt`` where the acceleration is asked; :mod:`~pviaduct_lite.periodic.joint_load`).
    """
    check_plane(plane)
    if eps < 0:
        raise ValueError(f"eps = {eps} must be >= 0 (1/s)")
    grid = sampling(p)
    if cell_solver is None:
        cell = build_cell(p, plane, modulus) if cell is None else cell
        cell_solver = MovingLoadCell(cell, stride=p.dt_elements, with_end=with_end)
    mlc = cell_solver
    joint = JointLoad(mlc) if jump else None
    t = (mlc.x - p.xi0) / p.v
    omega = grid.omega
    scale = grid.d_omega / (2 * np.pi * p.v)
    jobs = []
    for harmonics, psi_dot, acceleration in requests:
        j = np.atleast_1d(np.asarray(harmonics, int))
        acc = np.zeros((len(t), len(j)), complex)
        jobs.append((j, _exponent(psi_dot, eps), acc,
                     np.zeros_like(acc) if acceleration else None,
                     np.zeros((len(t), 1 + bool(acceleration)), complex) if jump else None))
    for s0 in range(0, len(omega), batch):
        w = omega[s0:s0 + batch]
        we = w - 1j * eps if eps else w            # the integration line
        fp = mlc.frequency_part(we)
        W = scale * np.exp(1j * np.outer(w, t) + eps * t[None, :])
        for j, psi_dot, acc, acc_tt, acc_jump in jobs:
            k0 = (we - psi_dot) / p.v
            kj = k0[:, None] - 2 * np.pi * j[None, :] / p.L
            phase = np.exp(1j * kj * p.xi0) if p.xi0 else None
            try:
                if acc_tt is not None:
                    band = np.abs(w) <= 2 * np.pi * ACCELERATION_BAND_HZ
                    a0, a2 = mlc.accumulate(fp, k0, j, [W, -(band * we**2)[:, None] * W],
                                            phase)
                    acc += a0
                    acc_tt += a2
                else:
                    acc += mlc.accumulate(fp, k0, j, W, phase)
                if acc_jump is not None:
                    _add_jump(acc_jump, joint, fp, k0, W, we, w, p.xi0)
            except np.linalg.LinAlgError as err:
                raise np.linalg.LinAlgError(
                    f"the Floquet cell is singular at a frequency of [{w[0]:.6g}, {w[-1]:.6g}] "
                    f"rad/s for psi' = {psi_dot:.6g} rad/s and v = {p.v:g} m/s: an undamped "
                    "free wave of the viaduct moves with the load (a critical speed); use a "
                    f"lossy modulus, eps > 0, or change v or f_s ({err})") from None
    out = []
    for j, psi_dot, acc, acc_tt, acc_jump in jobs:
        if not (np.all(np.isfinite(acc)) and (acc_tt is None or np.all(np.isfinite(acc_tt)))
                and (acc_jump is None or np.all(np.isfinite(acc_jump)))):
            raise np.linalg.LinAlgError(
                f"the frequency integral of eq. 3 is not finite (v = {p.v:g} m/s, psi' = "
                f"{psi_dot:.6g} rad/s): a load harmonic meets an undamped resonance of the cell")
        cj = (None, None) if acc_jump is None else (
            acc_jump[:, 0], acc_jump[:, 1] if acc_tt is not None else None)
        out.append(ContactResponse(x=mlc.x, t=t, j=j, chi=acc, psi_dot=psi_dot, v=p.v, L=p.L,
                                   chi_tt=acc_tt, chi_jump=cj[0], chi_jump_tt=cj[1]))
    return out


def _add_jump(acc: NDArray, joint: JointLoad, fp: dict, k0: NDArray, W: NDArray,
              we: NDArray, w: NDArray, xi0: float) -> None:
    """Add the frequency block's part of the sawtooth load's response (and, with a
    second column, its acceleration) at the contact nodes: the load's phase is
    e^{i k_0 xi0}, common to all its harmonics."""
    hs = joint.sawtooth(fp, k0)                                    # (B, C)
    if xi0:
        hs = hs * np.exp(1j * k0 * xi0)[:, None]
    acc[:, 0] += np.einsum("bc,bc->c", W, hs)
    if acc.shape[1] > 1:
        band = np.abs(w) <= 2 * np.pi * ACCELERATION_BAND_HZ
        acc[:, 1] += np.einsum("bc,bc->c", -(band * we**2)[:, None] * W, hs)


def response_at(p: Parameters, plane: str, harmonic: int, psi_dot: float, x: float,
                t: NDArray, modulus: Modulus | None = None, batch: int = BATCH) -> NDArray:
    """chi_j(x, t) at a fixed beam node x (m, any span) for times t (s).

    The general form of eq. 3 (no moving observer): used to check the contact
    path and for time histories at fixed points.  x must be a beam node.
    """
    grid = sampling(p)
    mlc = MovingLoadCell(build_cell(p, plane, modulus), stride=1)
    h = p.L / p.n_beam
    n = int(np.floor(x / p.L + 1e-12))
    node = int(round((x - n * p.L) / h))
    if abs(x - n * p.L - node * h) > 1e-9 * p.L:
        raise ValueError(f"x = {x} m is not a beam node (spacing {h} m)")
    t = np.atleast_1d(np.asarray(t, float))
    acc = np.zeros(len(t), complex)
    omega = grid.omega
    scale = grid.d_omega / (2 * np.pi * p.v)
    for s0 in range(0, len(omega), batch):
        w = omega[s0:s0 + batch]
        fp = mlc.frequency_part(w)
        k0 = (w - psi_dot) / p.v
        kj = k0 - 2 * np.pi * harmonic / p.L
        H = mlc.receptance(fp, k0, np.array([harmonic]))[:, node, 0]   # (B,)
        H = H * np.exp(1j * kj * p.xi0) * np.exp(-1j * k0 * n * p.L)
        acc += scale * (np.exp(1j * np.outer(t, w)) @ H)
    return acc
