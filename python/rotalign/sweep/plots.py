"""Figures of a sweep: heading RMS and sigma against each axis, and a heat map over two axes.

Each curve goes through the best design: along one axis, every other axis is held at the best
point's value, so the curvature of the optimum is seen directly. Error bars are the 95 %
intervals of the RMS; the dashed line is the white-noise heading bound.

API
---
plot_axes(summary, path), plot_heatmap(summary, axes, path), load_plotting()
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["load_plotting", "plot_axes", "plot_heatmap"]


def load_plotting() -> None:
    """Import what the figures need (matplotlib's Figure and its Agg canvas), nothing more."""
    import matplotlib.backends.backend_agg  # noqa: F401
    import matplotlib.figure  # noqa: F401


def _figure(width: float, height: float) -> Any:
    from matplotlib.figure import Figure

    return Figure(figsize=(width, height), dpi=110, layout="constrained")


def _line_through_best(summary: dict[str, Any], axis: int) -> list[dict[str, Any]]:
    bi = summary["best"]["index"]
    line = [
        e
        for e in summary["points"]
        if all(x == y for k, (x, y) in enumerate(zip(e["index"], bi, strict=True)) if k != axis)
    ]
    return sorted(line, key=lambda e: e["index"][axis])


def _save(fig: Any, path: Path) -> None:
    tmp = path.with_name(f".{path.name}.tmp")
    fig.savefig(tmp, format="png")
    tmp.replace(path)


def plot_axes(summary: dict[str, Any], path: Path) -> None:
    """Plot heading RMS (95 % interval), RMS of sigma and the noise bound along each axis."""
    names = list(summary["axes"])
    if summary["best"] is None or not names:
        return
    n = len(names)
    cols = min(n, 3)
    rows = math.ceil(n / cols)
    fig = _figure(3.4 * cols, 2.8 * rows)
    axs = np.atleast_1d(fig.subplots(rows, cols)).ravel()
    for k, name in enumerate(names):
        ax = axs[k]
        line = _line_through_best(summary, k)
        x = np.arange(len(line))
        rms = np.array([e["heading_rms_arcsec"] for e in line], dtype=float)
        lo = np.array([e["heading_rms_lo_arcsec"] for e in line], dtype=float)
        hi = np.array([e["heading_rms_hi_arcsec"] for e in line], dtype=float)
        ax.errorbar(x, rms, yerr=[rms - lo, hi - rms], fmt="o-", capsize=3, label="RMS heading")
        ax.plot(x, [e["heading_sigma_arcsec"] for e in line], "s--", ms=4, label="filter σ")
        ax.plot(x, [e["noise_bound_arcsec"] for e in line], "k:", lw=1, label="noise bound")
        b = [i for i, e in enumerate(line) if e["key"] == summary["best"]["key"]]
        if b:
            ax.plot(b[0], rms[b[0]], "*", ms=13, mec="k", color="C3", zorder=5, label="best")
        ax.set_xticks(x, [_label(e["params"][name]) for e in line], fontsize=7)
        ax.set_xlabel(name)
        ax.set_ylabel("final heading (arcsec)")
        ax.grid(alpha=0.3)
        if k == 0:
            ax.legend(fontsize=6.5)
    for ax in axs[n:]:
        ax.set_visible(False)
    fig.suptitle("Heading RMS against each axis (others at the best design)", fontsize=9)
    _save(fig, path)


def _label(v: Any) -> str:
    return f"{v:g}" if isinstance(v, float) else str(v)


def plot_heatmap(summary: dict[str, Any], axes: tuple[str, str], path: Path) -> None:
    """Plot the criterion over two axes (others at the best design); box the best point."""
    if summary["best"] is None:
        return
    names = list(summary["axes"])
    ia, ib = names.index(axes[0]), names.index(axes[1])
    bi = summary["best"]["index"]
    va, vb = summary["axes"][axes[0]], summary["axes"][axes[1]]
    z = np.full((len(va), len(vb)), np.nan)
    for e in summary["points"]:
        idx = e["index"]
        if all(idx[k] == bi[k] for k in range(len(names)) if k not in (ia, ib)):
            z[idx[ia], idx[ib]] = e["criterion"]
    kind = summary["criterion"]["kind"]
    unit = "RMS heading (arcsec)" if kind == "rms_heading" else "time to target (s)"
    fig = _figure(1.2 + 0.9 * len(va), 1.2 + 0.6 * len(vb))
    ax = fig.add_subplot()
    im = ax.imshow(z.T, origin="lower", aspect="auto", cmap="viridis")
    for i in range(len(va)):
        for j in range(len(vb)):
            if math.isfinite(z[i, j]):
                ax.text(i, j, f"{z[i, j]:.3g}", ha="center", va="center", fontsize=7, color="w")
    from matplotlib.patches import Rectangle

    ax.add_patch(Rectangle((bi[ia] - 0.46, bi[ib] - 0.46), 0.92, 0.92, fill=False, ec="r", lw=2.0))
    ax.set_xticks(range(len(va)), [_label(v) for v in va], fontsize=7)
    ax.set_yticks(range(len(vb)), [_label(v) for v in vb], fontsize=7)
    ax.set_xlabel(axes[0])
    ax.set_ylabel(axes[1])
    fixed = ", ".join(
        f"{n} = {_label(summary['best']['params'][n])}" for n in names if n not in axes
    )
    ax.set_title(f"{unit}; red: best" + (f"\n({fixed})" if fixed else ""), fontsize=8)
    fig.colorbar(im, ax=ax, shrink=0.9)
    _save(fig, path)
