"""Section e: the rate/dwell trade-off (the paper's section 2, docs/theory.md §4).

For scheme (c), every (rate, dwell) of the grid, with the encoder aid off (the rule of every
verdict on the paper) and on:

* a Monte Carlo of ``sweep_runs`` runs of the paper's set with the turn-on spread of section c,
  the same seeds at every grid point (common random numbers): the RMS of the final heading
  error, its 95 % χ² interval and the filter's σ;
* one noise-free run: the deterministic part; sqrt(det² + σ²) is the prediction the RMS is
  checked against.

The optimum is the grid point of smallest RMS. Which points cannot be told apart from it is a
paired test on the shared seeds (``stats.paired_rms``, two-sided P >= 0.05), not overlapping
intervals. Whether the paper's 18 °/s, 1 s is beaten is the same paired test. The grid runs
on the sweep engine (``rotalign.sweep``, in-process threads), the one engine of every design
sweep.

API
---
run(ctx) -> Section
ALPHA
    Two-sided level of the paired tests (0.05).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from rotalign.align import Tuning
from rotalign.paper import stats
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

__all__ = ["ALPHA", "run"]

#: Two-sided level of the paired tests: P below it means "told apart".
ALPHA = 0.05
_MODE_COLORS = {"off": "C4", "heading": "C9"}


def _sweep(ctx: Context, rates: list[float], dwells: list[float], noisy: bool) -> Any:
    cfg = ctx.config
    modes = [mode for mode, _ in ENCODER_MODES]
    sens = paper_sensor(cfg)
    base: dict[str, Any] = {
        "scheme": "improved",
        "sensor": sens if noisy else noise_free(sens),
        "tune": Tuning.navigation_grade(),
        "duration_s": cfg.duration_s,
        "imu_rate_hz": cfg.imu_rate_hz,
        "lat_deg": cfg.lat_deg,
        "height_m": cfg.height_m,
    }
    if noisy:
        base["turn_on_gyro_dph"] = cfg.turn_on_gyro_dph
        base["turn_on_accel_ug"] = cfg.turn_on_accel_ug
    spec = SweepSpec(
        base=base,
        axes={"rate_dps": list(rates), "dwell_s": list(dwells), "align.encoder": modes},
        seeds=cfg.sweep_runs if noisy else 1,
        seed=cfg.seed,
        batch=max(1, cfg.sweep_runs) if noisy else 1,
        source="paper section e" + (" (Monte Carlo)" if noisy else " (deterministic part)"),
    )
    step = "e: rate/dwell Monte Carlo" if noisy else "e: rate/dwell deterministic part"
    result = run_sweep(
        spec, executor="threads", progress=lambda c: ctx.progress(step, c.done, c.total)
    )
    for e in result.summary["points"]:
        if e["ok"] != spec.seeds:
            i, j, k = e["index"]
            rows = result.rows.get(e["key"], {})
            raise RuntimeError(
                f"section e: a run at {rates[i]:g} deg/s, {dwells[j]:g} s, encoder "
                f"{modes[k]} failed: {(rows.get('error') or ['no result'])[0]}"
            )
    return result


def _errors_by_seed(rows: dict[str, list[Any]]) -> list[float]:
    """Return one point's final heading errors ordered by seed, so points pair run by run."""
    pairs = sorted(zip(rows["seed"], rows["heading_err_arcsec"], strict=True))
    return [float(e) for _, e in pairs]


def _compute_grid(ctx: Context, rates: list[float], dwells: list[float]) -> dict[str, Any]:
    """Every grid point's Monte Carlo statistics and deterministic part, per encoder mode."""
    modes = [mode for mode, _ in ENCODER_MODES]
    shape = (len(rates), len(dwells))
    grid: dict[str, Any] = {
        mode: {
            k: np.zeros(shape)
            for k in (
                "rms_arcsec",
                "rms_lo_arcsec",
                "rms_hi_arcsec",
                "mean_arcsec",
                "sigma_arcsec",
                "deterministic_arcsec",
            )
        }
        | {"errors": [[[] for _ in dwells] for _ in rates]}
        for mode in modes
    }
    det = _sweep(ctx, rates, dwells, noisy=False)
    for e in det.summary["points"]:
        i, j, k = e["index"]
        grid[modes[k]]["deterministic_arcsec"][i, j] = e["heading_mean_arcsec"]
    mc = _sweep(ctx, rates, dwells, noisy=True)
    for e in mc.summary["points"]:
        i, j, k = e["index"]
        g = grid[modes[k]]
        g["rms_arcsec"][i, j] = e["heading_rms_arcsec"]
        g["rms_lo_arcsec"][i, j] = e["heading_rms_lo_arcsec"]
        g["rms_hi_arcsec"][i, j] = e["heading_rms_hi_arcsec"]
        g["mean_arcsec"][i, j] = e["heading_mean_arcsec"]
        g["sigma_arcsec"][i, j] = e["heading_sigma_arcsec"]
        g["errors"][i][j] = _errors_by_seed(mc.rows[e["key"]])
    return grid


def _point(g: dict[str, Any], rates: list[float], dwells: list[float], i: int, j: int) -> dict:
    return {
        "rate_dps": rates[i],
        "dwell_s": dwells[j],
        "rms_arcsec": float(g["rms_arcsec"][i, j]),
        "rms_interval_95_arcsec": [
            float(g["rms_lo_arcsec"][i, j]),
            float(g["rms_hi_arcsec"][i, j]),
        ],
        "mean_arcsec": float(g["mean_arcsec"][i, j]),
        "sigma_arcsec": float(g["sigma_arcsec"][i, j]),
        "deterministic_arcsec": float(g["deterministic_arcsec"][i, j]),
        "predicted_rms_arcsec": float(
            math.hypot(g["deterministic_arcsec"][i, j], g["sigma_arcsec"][i, j])
        ),
    }


def _analyse(g: dict[str, Any], rates: list[float], dwells: list[float]) -> dict[str, Any]:
    """Return the optimum, its paired ties, whether it is on the edge, and the paper's point."""
    rms = g["rms_arcsec"]
    bi, bj = (int(x) for x in np.unravel_index(int(np.argmin(rms)), rms.shape))
    best_err = g["errors"][bi][bj]
    tied = []
    p_vs_best = np.ones(rms.shape)
    for i in range(len(rates)):
        for j in range(len(dwells)):
            if (i, j) == (bi, bj):
                continue
            t = stats.paired_rms(g["errors"][i][j], best_err)
            p_vs_best[i, j] = t["p_two_sided"]
            if t["p_two_sided"] >= ALPHA:
                tied.append([i, j])
    out: dict[str, Any] = {
        "optimum_index": [bi, bj],
        "optimum": _point(g, rates, dwells, bi, bj),
        "on_rate_edge": bi in (0, len(rates) - 1),
        "on_dwell_edge": bj in (0, len(dwells) - 1),
        "edge_side": [
            s
            for s, on in (
                ("lowest rate", bi == 0),
                ("highest rate", bi == len(rates) - 1),
                ("shortest dwell", bj == 0),
                ("longest dwell", bj == len(dwells) - 1),
            )
            if on
        ],
        "indistinguishable_from_optimum": tied,
        "indistinguishable_count": len(tied) + 1,
        "points": int(rms.size),
        "p_vs_optimum": p_vs_best,
        "rms_range_arcsec": [float(rms.min()), float(rms.max())],
        "paired_alpha": ALPHA,
    }
    if 18.0 in rates and 1.0 in dwells:
        i18, j1 = rates.index(18.0), dwells.index(1.0)
        out["paper_point"] = _point(g, rates, dwells, i18, j1)
        if (i18, j1) == (bi, bj):
            out["paper_vs_optimum"] = None
        else:
            out["paper_vs_optimum"] = stats.paired_rms(g["errors"][i18][j1], best_err)
    return out


def _optimum_text(mode_label: str, a: dict[str, Any]) -> str:
    """Return the note on one mode's optimum: every clause follows from the numbers of ``a``."""
    o = a["optimum"]
    lo, hi = o["rms_interval_95_arcsec"]
    parts = [
        f"{mode_label}: the grid's best point is {o['rate_dps']:g} °/s, {o['dwell_s']:g} s, "
        f'RMS {o["rms_arcsec"]:.1f}" (95 % interval {lo:.1f}–{hi:.1f}")'
    ]
    if a["edge_side"]:
        parts.append(
            f"it sits on the grid's edge ({' and '.join(a['edge_side'])}), so the true optimum "
            "may lie outside the grid"
        )
    n_tie, n = a["indistinguishable_count"], a["points"]
    parts.append(
        f"{n_tie} of {n} grid points cannot be told apart from it (paired test on the shared "
        f"seeds, P ≥ {a['paired_alpha']:g}); the RMS ranges over "
        f'{a["rms_range_arcsec"][0]:.1f}–{a["rms_range_arcsec"][1]:.1f}"'
    )
    pv = a.get("paper_vs_optimum")
    if "paper_point" in a:
        pp = a["paper_point"]
        if pv is None:
            parts.append("the paper's 18 °/s, 1 s is this best point")
        elif pv["p_two_sided"] >= a["paired_alpha"]:
            parts.append(
                f"the paper's 18 °/s, 1 s ({pp['rms_arcsec']:.1f}\") cannot be told apart from "
                f"it (P = {pv['p_two_sided']:.2g})"
            )
        else:
            parts.append(
                f"the paper's 18 °/s, 1 s ({pp['rms_arcsec']:.1f}\") is worse by a factor "
                f"{pv['ratio']:.2f} (95 % interval {pv['ratio_ci'][0]:.2f}–"
                f"{pv['ratio_ci'][1]:.2f}, paired P = {pv['p_two_sided']:.2g})"
            )
    shape = "flat" if n_tie * 2 >= n else "a distinct optimum region"
    parts.append(f"by the rule 'flat when at least half the grid ties with the best': {shape}")
    return "; ".join(parts) + "."


def _rect(x: float, y: float, ec: str) -> Any:
    from matplotlib.patches import Rectangle

    return Rectangle((x + 0.04, y + 0.04), 0.92, 0.92, fill=False, ec=ec, lw=2.0)


def _fig_maps(
    grid: dict[str, Any], an: dict[str, Any], rates: list[float], dwells: list[float], ctx: Context
) -> None:
    with style():
        fig = new_figure(7.0, 3.4)
        axes = fig.subplots(1, 2)
        z_all = np.concatenate([np.ravel(grid[m]["rms_arcsec"]) for m, _ in ENCODER_MODES])
        vmin, vmax = math.log10(float(z_all.min())), math.log10(float(z_all.max()))
        for ax, (mode, mode_label) in zip(axes, ENCODER_MODES, strict=True):
            z = np.asarray(grid[mode]["rms_arcsec"])
            im = ax.imshow(
                np.log10(z.T), origin="lower", aspect="auto", cmap="viridis", vmin=vmin, vmax=vmax
            )
            tied = {tuple(t) for t in an[mode]["indistinguishable_from_optimum"]}
            for i in range(len(rates)):
                for j in range(len(dwells)):
                    mark = "=" if (i, j) in tied else ""
                    ax.text(
                        i,
                        j,
                        f"{z[i, j]:.0f}{mark}",
                        ha="center",
                        va="center",
                        fontsize=6.5,
                        color="w",
                    )
            bi, bj = an[mode]["optimum_index"]
            ax.add_patch(_rect(bi - 0.5, bj - 0.5, ec="r"))
            if 18.0 in rates and 1.0 in dwells:
                ax.add_patch(_rect(rates.index(18.0) - 0.5, dwells.index(1.0) - 0.5, ec="w"))
            ax.set_xticks(range(len(rates)), [f"{r:g}" for r in rates])
            ax.set_yticks(range(len(dwells)), [f"{d:g}" for d in dwells])
            ax.set_xlabel("rotation rate (deg/s)")
            ax.set_ylabel("dwell T_s (s)")
            ax.set_title(f"{mode_label}: RMS of {ctx.config.sweep_runs} runs (arcsec)")
            ax.grid(False)
        cb = fig.colorbar(im, ax=axes, shrink=0.9)
        ticks = [t for t in (20, 40, 60, 100, 200, 400, 1000) if vmin <= math.log10(t) <= vmax]
        cb.set_ticks([math.log10(t) for t in ticks], labels=[str(t) for t in ticks])
        cb.set_label("RMS final heading error (arcsec)")
        save_figure(fig, "e_maps", ctx.figures_dir)


def _fig_lines(grid: dict[str, Any], rates: list[float], dwells: list[float], ctx: Context) -> None:
    j = dwells.index(1.0) if 1.0 in dwells else 0
    with style():
        fig = new_figure(7.0, 3.4)
        axes = fig.subplots(1, 2, sharey=True)
        for ax, (mode, mode_label) in zip(axes, ENCODER_MODES, strict=True):
            g = grid[mode]
            c = _MODE_COLORS[mode]
            rms = np.asarray(g["rms_arcsec"])[:, j]
            lo = np.asarray(g["rms_lo_arcsec"])[:, j]
            hi = np.asarray(g["rms_hi_arcsec"])[:, j]
            det = np.abs(np.asarray(g["deterministic_arcsec"])[:, j])
            sig = np.asarray(g["sigma_arcsec"])[:, j]
            pred = np.hypot(det, sig)
            ax.errorbar(
                rates, rms, yerr=[rms - lo, hi - rms], fmt="o", color=c, ms=4, capsize=2,
                label=f"RMS of {ctx.config.sweep_runs} runs, 95 % interval",
            )  # fmt: skip
            ax.plot(rates, pred, "-", color=c, lw=1.2, label="√(det² + σ²), predicted")
            ax.plot(rates, det, "s--", color="0.35", ms=3, lw=1.0, label="|det|, noise-free run")
            # σ drawn last and in black so it stays visible where it equals the prediction.
            ax.plot(rates, sig, "^:", color="k", ms=4, lw=1.2, label="filter σ", zorder=6)
            ax.axvline(18.0, color="0.5", lw=0.8, ls="--")
            ax.set_xscale("log")
            ax.set_yscale("log")
            ax.set_xticks(rates, [f"{r:g}" for r in rates])
            ax.set_xticks([], minor=True)
            ax.set_xlabel(f"rotation rate (deg/s), T_s = {dwells[j]:g} s; dashed: 18 °/s")
            ax.set_title(mode_label)
        axes[0].set_ylabel("final heading error (arcsec)")
        handles, names = axes[0].get_legend_handles_labels()
        fig.legend(handles, names, loc="outside lower center", ncol=4, fontsize=7)
        fig.suptitle("Scheme (c): final heading error against rotation rate", fontsize=9.5)
        save_figure(fig, "e_rate", ctx.figures_dir)


def run(ctx: Context) -> Section:
    """Build section e."""
    cfg = ctx.config
    rates, dwells = list(cfg.sweep_rates_dps), list(cfg.sweep_dwells_s)
    grid = _compute_grid(ctx, rates, dwells)
    an = {mode: _analyse(grid[mode], rates, dwells) for mode, _ in ENCODER_MODES}
    rows = []
    for mode, mode_label in ENCODER_MODES:
        a = an[mode]
        pp, o = a.get("paper_point"), a["optimum"]
        pv = a.get("paper_vs_optimum")
        rows.append(
            [
                mode_label,
                "–" if pp is None else f"{pp['rms_arcsec']:.1f}",
                "–" if pp is None else f"{pp['sigma_arcsec']:.1f}",
                "–" if pp is None else f"{pp['predicted_rms_arcsec']:.1f}",
                f"{o['rate_dps']:g} °/s, {o['dwell_s']:g} s"
                + (" (grid edge)" if a["edge_side"] else ""),
                f"{o['rms_arcsec']:.1f}",
                f"{o['rms_interval_95_arcsec'][0]:.1f}–{o['rms_interval_95_arcsec'][1]:.1f}",
                "–"
                if pv is None
                else f"{pv['ratio']:.2f} [{pv['ratio_ci'][0]:.2f}, "
                f"{pv['ratio_ci'][1]:.2f}], P = {pv['p_two_sided']:.2g}",
                f"{a['indistinguishable_count']} of {a['points']}",
            ]
        )
    table = Table(
        f"The paper's 18 °/s, T_s = 1 s against the grid's best (scheme (c), 480 s, "
        f"{cfg.sweep_runs} runs per point)",
        [
            "filter",
            'RMS at 18 °/s, 1 s (")',
            'σ at 18 °/s, 1 s (")',
            'predicted √(det² + σ²) (")',
            "best (rate, dwell)",
            'RMS at best (")',
            '95 % interval (")',
            "18 °/s, 1 s over best: RMS ratio [95 %], paired P",
            "points tied with the best",
        ],
        rows,
        note=(
            f"Grid: rates {', '.join(f'{r:g}' for r in rates)} °/s × dwells "
            f"{', '.join(f'{d:g}' for d in dwells)} s. Each point: {cfg.sweep_runs} runs of the "
            "paper's set with the turn-on spread of section c, rotalign's 12-state filter with "
            "the navigation-grade tuning, the same seeds at every point. Tied: two-sided "
            f"paired P ≥ {ALPHA:g} on the shared seeds (squared errors, Student's t)."
        ),
    )
    full_rows = []
    for i, rate in enumerate(rates):
        for j, dwell in enumerate(dwells):
            cells = [f"{rate:g}", f"{dwell:g}"]
            for mode, _ in ENCODER_MODES:
                g = grid[mode]
                cells += [
                    f"{g['rms_arcsec'][i, j]:.1f}",
                    f"{g['mean_arcsec'][i, j]:+.1f}",
                    f"{g['sigma_arcsec'][i, j]:.1f}",
                    f"{g['deterministic_arcsec'][i, j]:+.1f}",
                ]
            full_rows.append(cells)
    full = Table(
        "Every grid point (the full table)",
        [
            "rate (°/s)",
            "dwell (s)",
            'aid off: RMS (")',
            'aid off: mean (")',
            'aid off: σ (")',
            'aid off: det. (")',
            'aid on: RMS (")',
            'aid on: mean (")',
            'aid on: σ (")',
            'aid on: det. (")',
        ],
        full_rows,
        collapsed=True,
    )
    _fig_maps(grid, an, rates, dwells, ctx)
    _fig_lines(grid, rates, dwells, ctx)
    summary_grid = {
        mode: {k: np.asarray(v).tolist() for k, v in grid[mode].items() if k != "errors"}
        | {"errors_by_seed_arcsec": grid[mode]["errors"]}
        for mode, _ in ENCODER_MODES
    }
    return Section(
        key="e",
        title="The rate/dwell trade-off (the paper's §2)",
        lead=(
            "The paper chooses 18 °/s and T_s = 1 s as a compromise between a short period "
            "(fast rotation, short dwells) and the heading error the rotation-axis scale factor "
            "accumulates with every move; it gives no numbers to reconstruct. Here scheme (c) "
            f"is run over a grid of rates and dwells, {cfg.sweep_runs} Monte Carlo runs per "
            "point on shared seeds, with rotalign's filter (navigation-grade tuning) without "
            "and with the encoder aid. The verdict on the paper uses the runs without the aid. "
            "A noise-free run gives each point's deterministic part; √(det² + σ²) is the "
            "prediction the RMS is checked against."
        ),
        figures=[
            FigureSpec(
                "e_maps",
                f"RMS final heading error of {cfg.sweep_runs} runs over the rate/dwell grid, "
                "without (left) and with (right) the encoder aid. Red box: the best point; "
                "white box: the paper's 18 °/s, 1 s; '=': a point the paired test cannot tell "
                "apart from the best.",
            ),
            FigureSpec(
                "e_rate",
                "RMS of the runs with its 95 % χ² interval, the prediction √(det² + σ²), the "
                "noise-free run's |det| and the filter's σ against rate at T_s = 1 s; left "
                "without, right with the encoder aid.",
            ),
        ],
        tables=[table, full],
        summary={
            "rates_dps": rates,
            "dwells_s": dwells,
            "runs_per_point": cfg.sweep_runs,
            "seed": cfg.seed,
            "common_random_numbers": True,
            "tuning": "Tuning.navigation_grade()",
            "grid": summary_grid,
            "analysis": an,
        },
        notes=[
            _optimum_text("Without the aid", an["off"]),
            _optimum_text("With the aid", an["heading"]),
        ],
    )
