"""Section e: the rate/dwell trade-off (the paper's section 2, docs/theory.md §4).

For scheme (c), every (rate, dwell) of the grid: the deterministic final heading error of the
paper's set (noise-free sensor, section 7 tuning), the filter's 1-sigma (the covariance does
not depend on the data, so the same run gives it) and their combination sqrt(det^2 +
sigma^2), with the encoder aid off and on. The grid runs on the sweep engine
(``rotalign.sweep``, in-process threads), the one engine of every design sweep.

API
---
run(ctx) -> Section
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from rotalign.align import Tuning
from rotalign.paper.common import (
    Context,
    FigureSpec,
    Section,
    Table,
    new_figure,
    noise_free,
    paper_sensor,
    save_figure,
    style,
)
from rotalign.paper.single_factor import ENCODER_MODES
from rotalign.sweep import SweepSpec, run_sweep

__all__ = ["run"]


def _fig_maps(grid: dict[str, Any], rates: list[float], dwells: list[float], ctx: Context) -> None:
    with style():
        fig = new_figure(7.0, 3.4)
        axes = fig.subplots(1, 2)
        for ax, (mode, mode_label) in zip(axes, ENCODER_MODES, strict=True):
            z = np.asarray(grid[mode]["combined_arcsec"])
            im = ax.imshow(
                np.log10(z.T),
                origin="lower",
                aspect="auto",
                cmap="viridis",
                vmin=math.log10(40.0),
                vmax=math.log10(400.0),
            )
            for i in range(len(rates)):
                for j in range(len(dwells)):
                    ax.text(
                        i, j, f"{z[i, j]:.0f}", ha="center", va="center", fontsize=6.5, color="w"
                    )
            bi, bj = grid[mode]["optimum_index"]
            ax.add_patch(
                _rect(bi - 0.5, bj - 0.5, ec="r")  # the optimum
            )
            if 18.0 in rates and 1.0 in dwells:
                ax.add_patch(_rect(rates.index(18.0) - 0.5, dwells.index(1.0) - 0.5, ec="w"))
            ax.set_xticks(range(len(rates)), [f"{r:g}" for r in rates])
            ax.set_yticks(range(len(dwells)), [f"{d:g}" for d in dwells])
            ax.set_xlabel("rotation rate (deg/s)")
            ax.set_ylabel("dwell T_s (s)")
            ax.set_title(f"{mode_label}: √(det² + σ²) (arcsec)")
            ax.grid(False)
        cb = fig.colorbar(im, ax=axes, shrink=0.9)
        ticks = [40, 60, 100, 200, 400]
        cb.set_ticks([math.log10(t) for t in ticks], labels=[str(t) for t in ticks])
        cb.set_label("combined heading error (arcsec)")
        save_figure(fig, "e_maps", ctx.figures_dir)


def _flatness(g: dict[str, Any], rates: list[float], dwells: list[float]) -> dict[str, Any]:
    """How sharp the grid's optimum is: on the grid's edge, and its margin over the neighbours.

    Reads only the grid's data (``combined_arcsec``, ``optimum_index``).
    """
    comb = np.asarray(g["combined_arcsec"])
    bi, bj = g["optimum_index"]
    best = float(comb[bi, bj])
    neigh = [
        float(comb[i, j])
        for i, j in ((bi - 1, bj), (bi + 1, bj), (bi, bj - 1), (bi, bj + 1))
        if 0 <= i < len(rates) and 0 <= j < len(dwells)
    ]
    # Within this margin of the optimum, arcsec, a grid point is as good for practical purposes.
    margin = 1.0
    return {
        "on_rate_edge": bi in (0, len(rates) - 1),
        "on_dwell_edge": bj in (0, len(dwells) - 1),
        "margin_over_neighbours_arcsec": (min(neigh) - best) if neigh else 0.0,
        "points_within_1_arcsec": int(np.sum(comb <= best + margin)),
        "points": int(comb.size),
        "range_arcsec": [best, float(comb.max())],
    }


def _flat_text(mode_label: str, f: dict[str, Any], o: dict[str, Any]) -> str:
    where = []
    if f["on_rate_edge"]:
        where.append("on the edge of the rate grid")
    if f["on_dwell_edge"]:
        where.append("on the edge of the dwell grid")
    edge = (
        (" sits " + " and ".join(where) + ", so the true optimum may lie outside") if where else ""
    )
    return (
        f"{mode_label}: the grid's best point, {o['rate_dps']:g} °/s and {o['dwell_s']:g} s "
        f'({o["combined_arcsec"]:.1f}"),{edge}; it beats its nearest neighbours by '
        f'{f["margin_over_neighbours_arcsec"]:.1f}", and {f["points_within_1_arcsec"]} of '
        f'{f["points"]} grid points are within 1" of it. No sharp optimum: the choice is flat.'
    )


def _rect(x: float, y: float, ec: str) -> Any:
    from matplotlib.patches import Rectangle

    return Rectangle((x + 0.04, y + 0.04), 0.92, 0.92, fill=False, ec=ec, lw=2.0)


def _fig_lines(grid: dict[str, Any], rates: list[float], dwells: list[float], ctx: Context) -> None:
    j = dwells.index(1.0) if 1.0 in dwells else 0
    with style():
        fig = new_figure(7.0, 3.3)
        ax = fig.add_subplot()
        for k, (mode, mode_label) in enumerate(ENCODER_MODES):
            g = grid[mode]
            det = np.abs(np.asarray(g["deterministic_arcsec"])[:, j])
            sig = np.asarray(g["sigma_arcsec"])[:, j]
            comb = np.asarray(g["combined_arcsec"])[:, j]
            c = f"C{k}"
            ax.plot(rates, comb, "o-", color=c, label=f"{mode_label}: √(det² + σ²)")
            ax.plot(rates, det, "s--", color=c, ms=3, lw=1.0, label=f"{mode_label}: |det|")
            ax.plot(rates, sig, ":", color=c, lw=1.0, label=f"{mode_label}: σ")
            best = int(np.argmin(comb))
            ax.plot(rates[best], comb[best], "*", color=c, ms=13, mec="k", zorder=5)
        ax.axvline(18.0, color="k", lw=0.8, ls="--")
        ax.text(18.5, 1.2, "18 °/s (paper)", fontsize=7.5)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xticks(rates, [f"{r:g}" for r in rates])
        ax.set_xticks([], minor=True)
        ax.set_xlabel(f"rotation rate (deg/s), T_s = {dwells[j]:g} s")
        ax.set_ylabel("final heading error (arcsec)")
        ax.set_title("Scheme (c): final heading error against rotation rate")
        ax.legend(loc="upper left", fontsize=6.5, ncol=2)
        save_figure(fig, "e_rate", ctx.figures_dir)


def _compute_grid(ctx: Context, rates: list[float], dwells: list[float]) -> dict[str, Any]:
    """Compute the deterministic final heading error and the 1-sigma over the grid, per mode.

    One run per (rate, dwell, encoder mode) on the sweep engine (in-process threads): the
    sensor is noise-free, so the seed does not matter and one run is the deterministic part.
    """
    cfg = ctx.config
    modes = [mode for mode, _ in ENCODER_MODES]
    spec = SweepSpec(
        base={
            "scheme": "improved",
            "sensor": noise_free(paper_sensor(cfg)),
            "tune": Tuning.navigation_grade(),
            "duration_s": cfg.duration_s,
            "imu_rate_hz": cfg.imu_rate_hz,
            "lat_deg": cfg.lat_deg,
            "height_m": cfg.height_m,
        },
        axes={"rate_dps": list(rates), "dwell_s": list(dwells), "align.encoder": modes},
        seeds=1,
        seed=cfg.seed,
        batch=1,
        source="paper section e",
    )
    result = run_sweep(
        spec,
        executor="threads",
        progress=lambda c: ctx.progress("e: rate/dwell sweep", c.done, c.total),
    )
    shape = (len(rates), len(dwells))
    grid: dict[str, Any] = {
        mode: {"deterministic_arcsec": np.zeros(shape), "sigma_arcsec": np.zeros(shape)}
        for mode in modes
    }
    for e in result.summary["points"]:
        i, j, k = e["index"]
        if e["ok"] != 1:
            rows = result.rows.get(e["key"], {})
            raise RuntimeError(
                f"section e: the run at {rates[i]:g} deg/s, {dwells[j]:g} s, encoder "
                f"{modes[k]} failed: {(rows.get('error') or ['no result'])[0]}"
            )
        grid[modes[k]]["deterministic_arcsec"][i, j] = e["heading_mean_arcsec"]
        grid[modes[k]]["sigma_arcsec"][i, j] = e["heading_sigma_arcsec"]
    return grid


def run(ctx: Context) -> Section:
    """Build section e."""
    cfg = ctx.config
    rates, dwells = list(cfg.sweep_rates_dps), list(cfg.sweep_dwells_s)
    grid = _compute_grid(ctx, rates, dwells)
    shape = (len(rates), len(dwells))
    rows = []
    for mode, mode_label in ENCODER_MODES:
        g = grid[mode]
        comb = np.hypot(g["deterministic_arcsec"], g["sigma_arcsec"])
        g["combined_arcsec"] = comb
        bi, bj = (int(x) for x in np.unravel_index(int(np.argmin(comb)), shape))
        g["optimum_index"] = [bi, bj]
        g["optimum"] = {
            "rate_dps": rates[bi],
            "dwell_s": dwells[bj],
            "combined_arcsec": float(comb[bi, bj]),
            "deterministic_arcsec": float(g["deterministic_arcsec"][bi, bj]),
            "sigma_arcsec": float(g["sigma_arcsec"][bi, bj]),
        }
        if 18.0 in rates and 1.0 in dwells:
            i18, j1 = rates.index(18.0), dwells.index(1.0)
            g["paper_point"] = {
                "rate_dps": 18.0,
                "dwell_s": 1.0,
                "combined_arcsec": float(comb[i18, j1]),
                "deterministic_arcsec": float(g["deterministic_arcsec"][i18, j1]),
                "sigma_arcsec": float(g["sigma_arcsec"][i18, j1]),
            }
        pp = g.get("paper_point")
        o = g["optimum"]
        rows.append(
            [
                mode_label,
                "–" if pp is None else f"{pp['deterministic_arcsec']:+.1f}",
                "–" if pp is None else f"{pp['sigma_arcsec']:.1f}",
                "–" if pp is None else f"{pp['combined_arcsec']:.1f}",
                f"{o['rate_dps']:g} °/s, {o['dwell_s']:g} s",
                f"{o['deterministic_arcsec']:+.1f}",
                f"{o['sigma_arcsec']:.1f}",
                f"{o['combined_arcsec']:.1f}",
            ]
        )
        for k in ("deterministic_arcsec", "sigma_arcsec", "combined_arcsec"):
            g[k] = g[k].tolist()
    table = Table(
        "The paper's 18 °/s, T_s = 1 s against the optimum of the grid (scheme (c), 480 s)",
        [
            "filter",
            'det. at 18 °/s, 1 s (")',
            'σ at 18 °/s, 1 s (")',
            'combined at 18 °/s, 1 s (")',
            "optimum (rate, dwell)",
            'det. at optimum (")',
            'σ at optimum (")',
            'combined at optimum (")',
        ],
        rows,
        note=(
            f"Grid: rates {', '.join(f'{r:g}' for r in rates)} °/s × dwells "
            f"{', '.join(f'{d:g}' for d in dwells)} s; the paper's full error set without "
            "noise (deterministic part) and the §7 filter's σ (noise part)."
        ),
    )
    full_rows = []
    for i, rate in enumerate(rates):
        for j, dwell in enumerate(dwells):
            cells = [f"{rate:g}", f"{dwell:g}"]
            for mode, _ in ENCODER_MODES:
                g = grid[mode]
                cells += [
                    f"{g['deterministic_arcsec'][i][j]:+.1f}",
                    f"{g['sigma_arcsec'][i][j]:.1f}",
                    f"{g['combined_arcsec'][i][j]:.1f}",
                ]
            full_rows.append(cells)
    full = Table(
        "Every grid point (the full table; the 18 °/s, 1 s row and the optima are above)",
        [
            "rate (°/s)",
            "dwell (s)",
            'aid off: det. (")',
            'aid off: σ (")',
            'aid off: combined (")',
            'aid on: det. (")',
            'aid on: σ (")',
            'aid on: combined (")',
        ],
        full_rows,
        collapsed=True,
    )
    _fig_maps(grid, rates, dwells, ctx)
    _fig_lines(grid, rates, dwells, ctx)
    off, on = grid["off"]["optimum"], grid["heading"]["optimum"]
    flat = {mode: _flatness(grid[mode], rates, dwells) for mode, _ in ENCODER_MODES}
    return Section(
        key="e",
        title="The rate/dwell trade-off (the paper's §2)",
        lead=(
            "The paper chooses 18 °/s and T_s = 1 s as a compromise between a short period "
            "(fast rotation, short dwells) and the heading error the rotation-axis scale factor "
            "accumulates with every move; it gives no numbers to reconstruct. Here the "
            "deterministic final heading error of the paper's set and the filter's σ are "
            "computed over a grid of rates and dwells for scheme (c), and combined."
        ),
        figures=[
            FigureSpec(
                "e_maps",
                "Combined heading error √(det² + σ²) over the rate/dwell grid, without (left) "
                "and with (right) the encoder aid. Red box: the optimum; white box: the "
                "paper's 18 °/s, 1 s.",
            ),
            FigureSpec(
                "e_rate",
                "Deterministic part, σ and combined error against rate at T_s = 1 s (stars: "
                "the best rate of each curve). Without "
                "the aid the asymmetry's error grows with the number of moves (∝ rate); with "
                "it the deterministic part stays small and σ sets the floor.",
            ),
        ],
        tables=[table, full],
        summary={"rates_dps": rates, "dwells_s": dwells, "grid": grid, "flatness": flat},
        notes=[
            _flat_text("Without the aid", flat["off"], off),
            _flat_text("With the aid", flat["heading"], on),
            "Without the aid fewer moves mean less asymmetry error, so the slowest rate and "
            "the longest dwell of the grid do best; with it the white-noise σ is the floor at "
            "any rate and dwell. Either way the paper's 18 °/s, 1 s is not an optimum of this "
            "error set, and with the aid nothing distinguishes it from its neighbours.",
        ],
    )
