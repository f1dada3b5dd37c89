"""The book's figures that more than a few lines draw (matplotlib).

:func:`complex_panels` is the paper's six-panel layout of Figures 2 and 3 (rows:
real part, imaginary part, modulus; columns: in-plane, out-of-plane), used by
chapters 4 and 7; :func:`example_panels` fills it with a run of the numerical
example.  :func:`draw_model` sketches three spans of the periodic viaduct with the cell
(pier n at x = nL and beam n), the three springs at a pier top (beam-beam,
left and right bearing), the pier bases following the Rayleigh wave, and the two
vehicle models (moving mass; MSS with M_v, k_II, eta_v, k_I, M_w) moving at v.
Symbols are those of the text.  Purely illustrative: lengths are not to scale.
"""

from __future__ import annotations

from typing import Any, Callable, Sequence

import numpy as np
from numpy.typing import NDArray

from ..model.planes import PLANE_LABELS

#: one curve of a panel figure: (label, complex values, matplotlib keyword arguments)
Curve = tuple[str, NDArray, dict[str, Any]]
PARTS: tuple[tuple[str, Callable], ...] = (("real part", np.real), ("imaginary part", np.imag),
                                           ("modulus", np.abs))


def complex_panels(x: NDArray, curves: dict[str, Sequence[Curve]], unit: str, scale: float,
                   xlabel: str, title: str | None = None, vlines: Sequence[float] = (),
                   quantity: dict[str, str] | None = None):
    """Real part, imaginary part and modulus (rows) of complex curves per plane (columns).

    ``curves[plane]`` lists (label, values, plot kwargs) over ``x``; values are
    multiplied by ``scale`` and shown in ``unit``; ``quantity[plane]`` names what
    is plotted in the axis labels; ``vlines`` marks positions (e.g. the joints).
    Returns the figure.
    """
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(3, 2, figsize=(10, 8.5), sharex=True)
    for col, plane in enumerate(("in", "out")):
        q = (quantity or {}).get(plane, "")
        for row, (part, fn) in enumerate(PARTS):
            ax = axes[row, col]
            for label, y, kw in curves[plane]:
                ax.plot(x, fn(np.asarray(y)) * scale, label=label, **kw)
            for xv in vlines:
                ax.axvline(xv, c="gray", lw=0.8, ls=":")
            ax.set_ylabel(f"{part} {q} [{unit}]".replace("  ", " "))
            ax.grid(alpha=0.3)
            ax.legend(fontsize=7)
            ax.set_title(f"({'abcdef'[2 * row + col]}) {part}, {PLANE_LABELS[plane]}", fontsize=9)
        axes[2, col].set_xlabel(xlabel)
    if title:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    return fig


def example_panels(ex, what: str, unit: str, scale: float, title: str | None = None):
    """Figure 2 (``what = 'force'``) or 3 (``'displacement'``) of a run of the example.

    Both vehicles per plane; the displacement panels add the seismic part alone.
    ``ex`` is an :class:`~pviaduct_lite.studies.example.Example`.
    """
    if what not in ("force", "displacement"):
        raise ValueError(f"what = {what!r}; use 'force' or 'displacement'")
    curves: dict[str, list[Curve]] = {}
    for plane, r in ex.planes.items():
        curves[plane] = [(lab, getattr(r.models[m], what), dict(ls=ls, marker=".", ms=3))
                         for m, ls, lab in (("mass", "-", "moving mass"), ("mss", "--", "MSS"))]
        if what == "displacement":
            curves[plane].append(("seismic only", r.seismic, dict(ls=":", color="gray")))
    q = {"in": "f" if what == "force" else "u_z", "out": "f" if what == "force" else "u_y"}
    return complex_panels(ex.x, curves, unit, scale, "vehicle position x = v tau [m]", title,
                          quantity=q)


def _spring(ax, x0, y0, x1, y1, n=6, width=0.12, **kw):
    """A zig-zag spring between two points."""
    t = np.linspace(0, 1, 2 * n + 3)
    dx, dy = x1 - x0, y1 - y0
    length = np.hypot(dx, dy)
    ux, uy = dx / length, dy / length
    px, py = -uy, ux
    off = np.zeros_like(t)
    off[2:-2] = width * np.where(np.arange(len(t) - 4) % 2 == 0, 1, -1)
    ax.plot(x0 + t * dx + off * px, y0 + t * dy + off * py, **kw)


def _damper(ax, x0, y0, x1, y1, **kw):
    """A dashpot (vertical) between two points."""
    ym = 0.5 * (y0 + y1)
    ax.plot([x0, x0], [y0, ym - 0.12], **kw)
    ax.plot([x0 - 0.12, x0 + 0.12, x0 + 0.12, x0 - 0.12, x0 - 0.12],
            [ym + 0.1, ym + 0.1, ym - 0.18, ym - 0.18, ym + 0.1], **kw)
    ax.plot([x0 - 0.08, x0 + 0.08], [ym - 0.12, ym - 0.12], **kw)
    ax.plot([x0, x0], [ym - 0.12, y1], **kw)


def draw_model(ax=None):
    """Draw the viaduct cell, its springs, the seismic input and both vehicle models."""
    import matplotlib.pyplot as plt
    from matplotlib.patches import FancyArrowPatch, Rectangle

    if ax is None:
        _, ax = plt.subplots(figsize=(12, 5.2))
    L, Ld, gap = 4.0, 2.4, 0.16
    deck, ground = 3.0, 0.0
    kw = dict(color="k", lw=1.2)
    for n in (-1, 0, 1):
        x0 = n * L
        # beam n (the cell's in blue) and pier n
        col = "C0" if n == 0 else "0.55"
        ax.add_patch(Rectangle((x0 + gap, deck), L - 2 * gap, 0.35, color=col, alpha=0.85))
        ax.add_patch(Rectangle((x0 - 0.15, ground), 0.3, Ld, color=col, alpha=0.85))
        # bearings (left and right beam-pier springs) and the beam-beam spring
        _spring(ax, x0 - gap, deck, x0 - 0.05, Ld + 0.02, n=3, width=0.05, color="C3", lw=1)
        _spring(ax, x0 + gap, deck, x0 + 0.05, Ld + 0.02, n=3, width=0.05, color="C3", lw=1)
        _spring(ax, x0 - gap, deck + 0.2, x0 + gap, deck + 0.2, n=3, width=0.06, color="C2", lw=1)
        # the base follows the ground
        ax.plot([x0 - 0.4, x0 + 0.4], [ground, ground], color="0.3", lw=2)
    # ground: the Rayleigh wave
    xs = np.linspace(-1.5 * L, 2.1 * L, 400)
    ax.plot(xs, ground - 0.35 + 0.12 * np.cos(2.2 * xs), color="C1", lw=1.5)
    ax.annotate(r"Rayleigh wave $\Gamma_a e^{i(\omega_s t - k_s x)}$, azimuth $\theta_s$, speed $c_R$",
                (-1.45 * L, ground - 0.8), fontsize=9, color="C1")
    ax.annotate(r"pier base $n$: $(u_x,u_y,u_z) = (i\chi_R\Gamma_a\cos\theta_s,\ i\chi_R\Gamma_a\sin\theta_s,\ \Gamma_a)e^{-ik_snL}$",
                (0.2, ground - 1.25), fontsize=9)
    # labels of the cell
    ax.annotate("", (0, deck + 0.75), (L, deck + 0.75),
                arrowprops=dict(arrowstyle="<->", color="C0"))
    ax.text(L / 2, deck + 0.85, r"cell $n=0$: beam on $[0, L]$, $L$ = 32 m, 120 elements",
            ha="center", fontsize=9, color="C0")
    ax.text(0.25, 1.1, r"pier $n$ at $x=nL$" "\n" r"$L_d$ = 12 m, 16 elements", fontsize=8)
    ax.text(-0.05, deck - 0.55, r"$B_{n-1}$  $P_n$  $A_n$", fontsize=8, ha="center")
    ax.text(L + 0.1, deck + 0.45, "beam-beam spring\n" r"$B_{n-1}\leftrightarrow A_n$", fontsize=7, color="C2")
    ax.text(L + 0.35, Ld + 0.1, "bearings\n" r"$B_{n-1}\leftrightarrow P_n$, $A_n\leftrightarrow P_n$",
            fontsize=7, color="C3")
    # vehicle models
    def mass(x, y, w, h, label):
        ax.add_patch(Rectangle((x - w / 2, y), w, h, fc="w", ec="k", lw=1.2))
        ax.text(x, y + h / 2, label, ha="center", va="center", fontsize=9)

    # moving mass on span -1
    xm = -L / 2
    mass(xm, deck + 0.35, 0.9, 0.45, r"$M$")
    ax.text(xm, deck + 0.95, "moving mass", ha="center", fontsize=8)
    # MSS on span 1
    xv = L + L / 2
    mass(xv, deck + 0.35, 0.6, 0.3, r"$M_w$")
    _spring(ax, xv, deck + 0.65, xv, deck + 1.05, n=3, width=0.08, **kw)
    ax.text(xv + 0.15, deck + 0.8, r"$k_I$", fontsize=8)
    _spring(ax, xv - 0.18, deck + 1.05, xv - 0.18, deck + 1.5, n=3, width=0.07, **kw)
    _damper(ax, xv + 0.18, deck + 1.05, xv + 0.18, deck + 1.5, **kw)
    ax.plot([xv - 0.3, xv + 0.3], [deck + 1.05, deck + 1.05], **kw)
    ax.text(xv - 0.62, deck + 1.22, r"$k_{II}$", fontsize=8)
    ax.text(xv + 0.36, deck + 1.22, r"$\eta_v$", fontsize=8)
    mass(xv, deck + 1.5, 1.0, 0.45, r"$M_v$")
    ax.text(xv, deck + 2.05, "moving mass-spring system (MSS)", ha="center", fontsize=8)
    for x in (xm, xv):
        ax.add_patch(FancyArrowPatch((x + 0.7, deck + 0.6), (x + 1.4, deck + 0.6),
                                     arrowstyle="->", mutation_scale=12, color="k"))
        ax.text(x + 1.05, deck + 0.68, r"$v$", fontsize=9)
    # axes symbol
    ax.annotate("", (2.05 * L, 0.35), (1.8 * L, 0.35), arrowprops=dict(arrowstyle="->"))
    ax.annotate("", (1.8 * L, 0.85), (1.8 * L, 0.35), arrowprops=dict(arrowstyle="->"))
    ax.text(2.07 * L, 0.3, "$x$", fontsize=9)
    ax.text(1.78 * L, 0.9, "$z$", fontsize=9)
    ax.text(1.83 * L, 0.55, "$y$ out of the page", fontsize=7)
    ax.set_xlim(-1.55 * L, 2.3 * L)
    ax.set_ylim(-1.5, deck + 2.4)
    ax.set_aspect("equal")
    ax.axis("off")
    return ax


def comparison_panels(runs: dict[str, Sequence[tuple[str, Any, str, dict[str, Any]]]],
                      model: str, what: str, title: str | None = None):
    """The time domain against the periodic method in the six-panel layout.

    ``runs[plane]`` lists (label, Comparison, side, plot kwargs) with side 'td' or
    'periodic' (:class:`~pviaduct_lite.time_domain.comparison.Comparison`); the last compared
    span of each is drawn over the span, for ``model`` ('mass' or 'mss') and ``what``
    ('force', MN, or 'contact', the displacement under the vehicle, mm).
    """
    if what not in ("force", "contact"):
        raise ValueError(f"what = {what!r}; use 'force' or 'contact'")
    unit, scale = ("MN", 1e-6) if what == "force" else ("mm", 1e3)
    curves: dict[str, list[Curve]] = {}
    x = None
    for plane, rows in runs.items():
        curves[plane] = []
        for label, cmp, side, kw in rows:
            data = cmp.td if side == "td" else cmp.periodic
            curves[plane].append((label, data[model][what][-1], kw))
            x = cmp.x
    q = {"in": "f" if what == "force" else "u_z", "out": "f" if what == "force" else "u_y"}
    return complex_panels(x, curves, unit, scale, "vehicle position in the span x [m]",
                          title, quantity=q)


def claim_map(ax, da, x: str, y: str, threshold: float, label: str,
              unsettled=None, log_color: bool = True, cmap: str = "RdBu_r",
              limits: tuple[float, float] | None = None, fails=None):
    """One panel of the claim map: ``da`` (an xarray DataArray with dims x, y) as
    colours, the contour where it crosses ``threshold`` (the finding flips there) and,
    if ``unsettled`` (a boolean DataArray) is given, hatching where the verdict is
    not settled in N.  Ratios are coloured on a logarithmic scale centred on the
    threshold, other quantities linearly with the threshold at the colour map's centre
    (``limits`` fixes the ends, e.g. (0, 1) for a fraction); NaN (a plane the wave
    does not excite) is left blank.  ``fails`` (a boolean DataArray) marks with a cross
    the points where the finding does not hold (readable on a coarse grid, where the
    contour is short)."""
    from matplotlib.colors import LogNorm, Normalize, TwoSlopeNorm

    a = da.transpose(y, x)
    vals = np.ma.masked_invalid(np.asarray(a.values, float))
    xs, ys = np.asarray(a[x].values), np.asarray(a[y].values)
    finite = vals.compressed()
    if log_color:
        span = max(2.0, float(np.max(np.abs(np.log10(finite / threshold)))) if finite.size
                   else 1.0)
        norm = LogNorm(threshold / 10**span, threshold * 10**span)
    else:
        lo, hi = limits if limits is not None else (
            min(float(finite.min()) if finite.size else 0.0, threshold),
            max(float(finite.max()) if finite.size else 1.0, threshold))
        norm = (TwoSlopeNorm(threshold, lo, hi) if lo < threshold < hi
                else Normalize(lo, hi if hi > lo else lo + 1.0))
    m = ax.pcolormesh(xs, ys, vals, shading="nearest", cmap=cmap, norm=norm)
    if (finite.size and finite.min() < threshold < finite.max() and len(xs) > 1
            and len(ys) > 1):
        ax.contour(xs, ys, vals, levels=[threshold], colors="k", linewidths=1.2)
    if unsettled is not None:
        u = np.asarray(unsettled.transpose(y, x).values, bool)
        if u.any() and len(xs) > 1 and len(ys) > 1:
            ax.contourf(xs, ys, u.astype(float), levels=[0.5, 1.5], colors="none",
                        hatches=["xx"])
    if fails is not None:
        f = np.asarray(fails.transpose(y, x).values, bool) & ~np.ma.getmaskarray(vals)
        if f.any():
            yy, xx = np.nonzero(f)
            ax.plot(xs[xx], ys[yy], "kx", ms=7, mew=1.5, label="finding fails")
    cb = ax.figure.colorbar(m, ax=ax)
    cb.set_label(label)
    return m


def mark_stability(ax, ds, x: str, plane: str, y: str | None = None) -> None:
    """Mark on a claim-map panel the points whose crossing is not stable (chapter 10):
    per vehicle, an open triangle (moving mass: up, MSS: down) where it is unstable and
    the same triangle in grey where the verdict is undecided (``stable_{model}_{plane}`` of the grid
    ``ds``: 0 or NaN).  ``y`` None: a one-dimensional grid along ``x``, the marks at
    the bottom of the axes."""
    for m, marker, dx in (("mass", "^", -0.25), ("mss", "v", 0.25)):
        s = ds[f"stable_{m}_{plane}"]
        s = s.transpose(y, x) if y is not None else s
        vals = np.asarray(s.values, float)
        xs = np.asarray(ds[x].values, float)
        for what, sel, style in (("unstable", vals == 0, dict(color="m", mfc="none")),
                                 ("undecided", np.isnan(vals), dict(color="0.5"))):
            if not sel.any():
                continue
            lab = (f"{'moving mass' if m == 'mass' else 'MSS'} {what} "
                   f"({plane}-plane)")
            if y is None:
                ax.plot(xs[sel], np.zeros(int(sel.sum())), marker, ms=8, mew=1.5,
                        transform=ax.get_xaxis_transform(), clip_on=False, label=lab,
                        **style)
            else:
                yy, xx = np.nonzero(sel)
                ys = np.asarray(ds[y].values, float)
                step = (xs[1] - xs[0]) if len(xs) > 1 else 1.0
                ax.plot(xs[xx] + dx * step * 0.4, ys[yy], marker, ms=8, mew=1.5,
                        label=lab, **style)
