"""Matplotlib helpers for drawing piles, rays and stress profiles."""

from __future__ import annotations

import numpy as np

from .geometry.polygons import polygons_of

__all__ = [
    "draw_pile",
    "draw_rays",
    "plot_base_stress",
    "draw_centreline",
    "draw_cone",
    "plot_base_map",
    "plot_fit",
]


def draw_pile(ax, pile, *, facecolor="#e8d9a8", edgecolor="#7a6a3a", outline=True, **kw):
    """Fill the pile's material; dash the parent outline it was carved from."""
    for poly in polygons_of(pile.polygon):
        x, y = poly.exterior.xy
        ax.fill(x, y, facecolor=facecolor, edgecolor=edgecolor, lw=1.2, zorder=1, **kw)
        for hole in poly.interiors:
            hx, hy = hole.xy
            ax.fill(hx, hy, facecolor="white", edgecolor=edgecolor, lw=1.0, zorder=1)
    if outline and pile.outline is not pile.polygon:
        for poly in polygons_of(pile.outline):
            x, y = poly.exterior.xy
            ax.plot(x, y, ls=":", color="0.5", lw=1.0, zorder=0)
    ax.axhline(0.0, color="k", lw=1.5, zorder=2)
    ax.set_aspect("equal")
    return ax


def draw_centreline(ax, pile, **kw):
    for xc in pile.history.interfaces:
        ax.axvline(
            xc, color=kw.pop("color", "0.4"), ls=kw.pop("ls", "-."), lw=kw.pop("lw", 0.8), **kw
        )
    return ax


def draw_rays(ax, rays, *, label_amplitudes=True, colors=None, lw_scale=3.0, fmt="{:.3g}"):
    """Draw a :class:`~raypile.Rays` bundle, line width proportional to |amplitude|."""
    colors = colors or {
        "outward": "C3",
        "inward": "C0",
        "reflected": "C2",
        "transmitted": "C1",
        "plus": "C3",
        "minus": "C0",
    }
    for i in range(len(rays)):
        k = rays.kind[i]
        a = rays.amplitude[i]
        ax.plot(
            [rays.x_start[i], rays.x_end[i]],
            [rays.y_start[i], rays.y_end[i]],
            color=colors.get(k, "k"),
            lw=0.8 + lw_scale * abs(a),
            ls="-" if a >= 0 else "--",
            label=f"{k}: {fmt.format(a)}",
            zorder=3,
        )
        if label_amplitudes:
            xm = 0.5 * (rays.x_start[i] + rays.x_end[i])
            ym = 0.5 * (rays.y_start[i] + rays.y_end[i])
            ax.annotate(
                fmt.format(a),
                (xm, ym),
                color=colors.get(k, "k"),
                fontsize=9,
                xytext=(4, 2),
                textcoords="offset points",
                zorder=4,
            )
    return ax


def plot_base_stress(ax, pile, x=None, components=("szz", "sxz"), n=2001, **kw):
    """Plot base stress components against x (exact breakpoints included)."""
    if x is None:
        minx, _, maxx, _ = pile.polygon.bounds
        pad = 0.05 * (maxx - minx)
        x = np.linspace(minx - pad, maxx + pad, n)
        if not getattr(pile, "nonlinear", False):  # the march has no exact breakpoints
            b = pile.base_breakpoints()
            x = np.sort(np.concatenate([x, b - 1e-9 * (maxx - minx), b + 1e-9 * (maxx - minx)]))
    st = pile.base_stress(x)
    names = {"szz": r"$\sigma_{zz}$", "sxz": r"$\sigma_{xz}$", "sxx": r"$\sigma_{xx}$"}
    for comp in components:
        ax.plot(x, getattr(st, comp), label=names.get(comp, comp), **kw)
    ax.set_xlabel("x")
    ax.axhline(0, color="0.7", lw=0.5)
    return ax


def draw_cone(ax, cone, *, facecolor="#e8d9a8", edgecolor="#7a6a3a", parent=True, **kw):
    """Draw a cone's meridional section on both sides of the axis (``x = +-r``), with the
    normal cone it was carved from dotted and the axis dash-dotted."""
    for sgn in (1.0, -1.0):
        for poly in polygons_of(cone.polygon):
            x, y = poly.exterior.xy
            ax.fill(
                sgn * np.asarray(x),
                y,
                facecolor=facecolor,
                edgecolor=facecolor,
                lw=0.5,
                zorder=1,
                **kw,
            )
        p, q, _ = cone.free_faces()
        for a, b in zip(p, q):
            ax.plot([sgn * a[0], sgn * b[0]], [a[1], b[1]], color=edgecolor, lw=1.2, zorder=2)
    if parent:
        c, H = cone.material.c, cone.parent_height
        ax.plot([-c * H, 0, c * H], [0, H, 0], ls=":", color="0.5", lw=1.0, zorder=0)
    ax.axvline(0.0, color="0.4", ls="-.", lw=0.8)
    ax.axhline(0.0, color="k", lw=1.5, zorder=2)
    ax.set_aspect("equal")
    return ax


def plot_base_map(ax, cone, n=201, *, cmap="viridis", ring=True, **kw):
    """The base pressure ``sigma_zz`` over the plane ``(x, y)`` of a cone, with the ring of
    maximum pressure dashed (white). Returns the image (for a colour bar)."""
    X, Y, p = cone.base_map(n)
    R = float(cone.polygon.bounds[2])
    im = ax.imshow(p, origin="lower", extent=(-R, R, -R, R), cmap=cmap, **kw)
    if ring:
        r = np.linspace(0.0, R, 2001)
        b = cone.base_stress(r).szz
        r_max = float(r[int(np.argmax(b))])
        t = np.linspace(0.0, 2.0 * np.pi, 361)
        if r_max > 0:
            ax.plot(
                r_max * np.cos(t),
                r_max * np.sin(t),
                "w--",
                lw=1.2,
                label=f"maximum at r = {r_max:.3g}",
            )
        else:
            ax.plot([0], [0], "w+", ms=10, label="maximum on the axis")
    ax.set_aspect("equal")
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    return im


def plot_fit(res, axes=None, *, n=401, title=None):
    """Data, fitted profile and residuals of a :class:`~raypile.FitResult`.

    ``axes`` is a pair ``(ax_fit, ax_residuals)`` (made, sharing x, if not given). The
    fitted curve is labelled with its parameters and their standard errors; error bars show
    ``sigma`` when the fit was given one.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> import numpy as np, raypile as rp
    >>> x = np.linspace(0, 0.95, 12)
    >>> res = rp.fit_profile(x, rp.closed_form(rp.BCC(rp.Material(30)), x).szz,
    ...                      family="BCC", phi=30.0, sigma=0.01)
    >>> ax_fit, ax_res = rp.plotting.plot_fit(res)
    >>> ax_res.get_ylabel()
    'data - fit'
    """
    import matplotlib.pyplot as plt

    if axes is None:
        fig, axes = plt.subplots(
            2, 1, figsize=(7, 5.2), sharex=True, height_ratios=(3, 1), constrained_layout=True
        )
    ax, axr = axes
    lo = min(0.0, float(res.x.min()))
    hi = max(1.0, float(res.x.max()))
    xs = np.linspace(lo, hi, n)
    pars = ", ".join(
        f"{k} = {v:.4g}" + (f" ± {res.stderr[k]:.2g}" if np.isfinite(res.stderr[k]) else "")
        for k, v in res.params.items()
        if res.vary[k] or k == "eta"
    )
    if res.sigma is not None:
        ax.errorbar(res.x, res.pressure, yerr=res.sigma, fmt="o", ms=4, color="k", label="data")
        axr.errorbar(res.x, res.residuals, yerr=res.sigma, fmt="o", ms=4, color="k")
    else:
        ax.plot(res.x, res.pressure, "o", ms=4, color="k", label="data")
        axr.plot(res.x, res.residuals, "o", ms=4, color="k")
    ax.plot(xs, res.predict(xs), "-", color="C3", lw=1.8, label=f"{res.label}: {pars}")
    axr.axhline(0.0, color="C3", lw=1.0)
    ax.set_ylabel("base pressure")
    axr.set_ylabel("data - fit")
    axr.set_xlabel("x / R" if res.geometry == "plane" else "r / R")
    ax.set_ylim(bottom=0.0)
    ax.legend(fontsize=8, loc="lower center")
    ax.set_title(
        title
        or f"{res.label} fitted to {res.ndata} points ({res.geometry}): "
        f"reduced χ² = {res.redchi:.3g}",
        fontsize=10,
    )
    return ax, axr
