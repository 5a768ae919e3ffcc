"""Section b: single-factor studies as the paper's figs. 2-5 (heading error vs time).

The improved scheme (c), 480 s, 39.9 deg N, heading 0; each of the paper's error terms alone
(§3.1.1-3.1.4, in the code frame), run with the encoder aid off (the paper's configuration) and on.
The deterministic cases use a noise-free sensor and the section 7 filter tuning, so the curve
is the deterministic response and the band the filter's 1-sigma. The random-walk case is one
seeded run plus a Monte Carlo of ``runs`` runs for its statistics.

API
---
CASES
    (key, label, gyro terms in datasheet units, the paper's reported value).
run(ctx) -> Section
"""

from __future__ import annotations

from typing import Any

import numpy as np

from rotalign.align import Tuning
from rotalign.montecarlo import chi_ratio_band
from rotalign.paper import stats
from rotalign.paper.common import (
    AlignRun,
    Context,
    FigureSpec,
    Section,
    Table,
    factor_sensor,
    new_figure,
    paper_monte_carlo,
    save_figure,
    simulate_align,
    style,
    sub_seed,
)
from rotalign.paper.modulation import scheme_spec

__all__ = ["CASES", "ENCODER_MODES", "run"]

#: The paper's single factors. Code frame: x right, y front, z up (the rotation axis), so the
#: paper's (N, U, E) = (x front, y up, z right) values (1, 1.5, 2)e-5 become [20, 10, 15] ppm
#: and (5, 7, 10)e-6 become [10, 5, 7] ppm.
CASES: tuple[tuple[str, str, dict[str, Any], str], ...] = (
    ("ideal", "ideal IMU", {}, '1"'),
    ("constant", "constant drift 0.05 °/h, all axes", {"bias_dph": 0.05}, '1"'),
    (
        "ramp",
        "time-varying drift: ramp 0 → 0.01 °/h over 200 s, all axes",
        {"ramp": {"delta_dph": 0.01, "duration_s": 200.0}},
        '10"',
    ),
    (
        "scale",
        "symmetric scale factor [20, 10, 15] ppm",
        {"scale_factor_ppm": [20.0, 10.0, 15.0]},
        '~10" (oscillating)',
    ),
    (
        "asymmetry",
        "scale-factor asymmetry k_a [10, 5, 7] ppm",
        {"asymmetry_ppm": [10.0, 5.0, 7.0]},
        '1"',
    ),
    ("misalignment", 'misalignment 10" (all six)', {"misalignment_arcsec": 10.0}, '3"'),
    ("arw", "angle random walk 0.0005 °/√h", {"arw_dpsh": 0.0005}, '10"'),
)

ENCODER_MODES = (("off", "encoder aid off"), ("heading", "encoder aid on"))

# Which cases each of the paper's figures shows (the ideal curve is in all of them).
_FIGURES = (
    ("b_fig2_drift", "Fig. 2: gyro drift", ("ideal", "constant", "ramp")),
    ("b_fig3_scale", "Fig. 3: scale factor", ("ideal", "scale", "asymmetry")),
    ("b_fig4_misalignment", "Fig. 4: misalignment", ("ideal", "misalignment")),
    ("b_fig5_arw", "Fig. 5: random walk", ("ideal", "arw")),
)

_ARW_TUNED = 0.0005


def _tuning(key: str) -> Tuning:
    base = Tuning.navigation_grade()
    # The random-walk case's band should be its own sigma: tune the filter to the gyro.
    return base.with_overrides(arw_dpsh=_ARW_TUNED) if key == "arw" else base


def _case_summary(r: AlignRun, duration_s: float) -> dict[str, Any]:
    late = r.t_s >= duration_s / 2.0
    c = r.result.carrier
    return {
        "final_error_arcsec": r.final_error_arcsec,
        "final_sigma_arcsec": r.final_sigma_arcsec,
        "max_abs_error_second_half_arcsec": float(np.max(np.abs(r.heading_error_arcsec[late]))),
        "carrier_pitch_error_arcsec": c.pitch_deg * 3600.0,
        "carrier_roll_error_arcsec": c.roll_deg * 3600.0,
    }


#: The y-range of a panel is set by the curves after this time, s (the coarse start and the
#: first filter transient reach hundreds of arcsec and would squash the steady part).
_ZOOM_FROM_S = 150.0


def _span(r: AlignRun) -> float:
    return float(np.max(np.abs(r.heading_error_arcsec[r.t_s >= _ZOOM_FROM_S])))


def _figure(
    stem: str,
    title: str,
    keys: tuple[str, ...],
    runs: dict[tuple[str, str], AlignRun],
    ctx: Context,
) -> FigureSpec:
    labels = {k: lab for k, lab, _, _ in CASES}
    insets = []
    with style():
        fig = new_figure(7.0, 4.1)
        axes = fig.subplots(1, 2)
        for ax, (mode, mode_label) in zip(axes, ENCODER_MODES, strict=True):
            band_key = "arw" if "arw" in keys else keys[-1]
            band = runs[(band_key, mode)]
            for sign in (-1.0, 1.0):
                ax.plot(
                    band.t_s,
                    sign * band.heading_sigma_arcsec,
                    color="0.55",
                    ls="--",
                    lw=0.9,
                    label="filter ±1σ" if sign > 0 else None,
                )
            spans = {}
            for k in keys:
                r = runs[(k, mode)]
                ax.plot(r.t_s, r.heading_error_arcsec, label=labels[k])
                spans[k] = _span(r)
            lim = max(5.0, 1.3 * max(spans.values()))
            ax.set_ylim(-lim, lim)
            ax.set_title(f"{mode_label}", fontsize=8.5)
            ax.set_xlabel("time (s)")
            # A curve much larger than the others hides them: zoom on the small ones.
            small = [k for k in keys if k != "ideal" and spans[k] < lim / 8.0]
            if small:
                # The inset goes in the half the large curves leave free after the zoom time.
                late = [
                    float(
                        np.mean(
                            runs[(k, mode)].heading_error_arcsec[
                                runs[(k, mode)].t_s >= _ZOOM_FROM_S
                            ]
                        )
                    )
                    for k in keys
                    if k not in small and k != "ideal"
                ]
                low = bool(late) and min(late) < -lim / 4.0
                ins = ax.inset_axes((0.45, 0.58 if low else 0.06, 0.52, 0.36))
                zl = max(2.0, 1.3 * max(spans[k] for k in small))
                for i, k in enumerate(keys):
                    if k in small:
                        r = runs[(k, mode)]
                        ins.plot(r.t_s, r.heading_error_arcsec, color=f"C{i}", lw=1.0)
                ins.set_xlim(_ZOOM_FROM_S, float(band.t_s[-1]))
                ins.set_ylim(-zl, zl)
                ins.tick_params(labelsize=6)
                ins.set_title(f'zoom ±{zl:.0f}"', fontsize=6.5, pad=2)
                insets.append(mode_label)
        axes[0].set_ylabel("heading error (arcsec, + = clockwise)")
        fig.suptitle(title, fontsize=9.5)
        handles, names = axes[0].get_legend_handles_labels()
        fig.legend(handles, names, loc="outside lower center", ncol=2)
        save_figure(fig, stem, ctx.figures_dir)
    zoom = " Insets zoom on the small curves (" + ", ".join(insets) + ")." if insets else ""
    return FigureSpec(
        stem,
        f"{title} of the paper, reproduced: heading error vs time, scheme (c), 480 s. Each "
        f"panel's scale is set by the curves after {_ZOOM_FROM_S:g} s, so the coarse start and "
        "the first transient run off-scale; the dashed lines are the filter's ±1σ. Left: the "
        "paper's configuration (rotalign's filter, no encoder aid); right: with the encoder "
        "heading-constancy "
        "measurement." + zoom,
    )


def run(ctx: Context) -> Section:
    """Build section b."""
    cfg = ctx.config
    spec = scheme_spec("improved", cfg)
    runs: dict[tuple[str, str], AlignRun] = {}
    total = len(CASES) * len(ENCODER_MODES) + len(ENCODER_MODES)
    step = "b: single-factor studies"
    done = 0
    for i, (key, label, gyro, _) in enumerate(CASES):
        sens = factor_sensor(label, gyro)
        for mode, _ in ENCODER_MODES:
            runs[(key, mode)] = simulate_align(
                cfg,
                spec,
                sens,
                encoder=mode,
                tuning=_tuning(key),
                seed=sub_seed(cfg.seed, 2, i),
            )
            done += 1
            ctx.progress(step, done, total)
    # The random-walk case is random: its statistics over `runs` seeded runs.
    arw_sensor = factor_sensor("ARW only", dict(CASES[-1][2]))
    mc: dict[str, Any] = {}
    for mode, _ in ENCODER_MODES:
        m = paper_monte_carlo(
            cfg,
            spec,
            arw_sensor,
            runs=cfg.runs,
            seed=sub_seed(cfg.seed, 2, 100),
            tuning=_tuning("arw"),
            encoder=mode,
        )
        s = m.summary()
        mc[mode] = {
            "runs": m.runs,
            "rms_arcsec": s["heading"]["rms_arcsec"],
            "sigma_arcsec": s["heading"]["sigma_arcsec"],
            "rms_over_sigma": s["heading"]["rms_over_sigma"],
            "ratio_band_99": list(chi_ratio_band(m.runs, 0.99)),
            "consistent": s["heading"]["consistent"],
            "noise_bound_arcsec": s["noise_bound_arcsec"],
            "mean_of_runs_arcsec": s["heading"]["mean_arcsec"],
        }
        done += 1
        ctx.progress(step, done, total)

    summary: dict[str, Any] = {
        "scheme": spec.to_dict(),
        "arw_tuning_dpsh": _ARW_TUNED,
        "cases": {},
        "arw_monte_carlo": mc,
    }
    rows = []
    for key, label, gyro, paper in CASES:
        entry: dict[str, Any] = {"label": label, "gyro": gyro, "paper": paper}
        cells = [label, paper]
        for mode, _ in ENCODER_MODES:
            cs = _case_summary(runs[(key, mode)], cfg.duration_s)
            entry[mode] = cs
            cells += [
                f"{cs['final_error_arcsec']:+.1f}",
                f"{cs['max_abs_error_second_half_arcsec']:.1f}",
                f"{cs['final_sigma_arcsec']:.1f}",
            ]
        summary["cases"][key] = entry
        rows.append(cells)
    a_off, a_on = mc["off"], mc["heading"]
    rows.append(
        [
            f"ARW 0.0005 °/√h: RMS over {a_off['runs']} runs",
            '10"',
            f"{a_off['rms_arcsec']:.1f} (RMS)",
            "–",
            f"{a_off['sigma_arcsec']:.1f}",
            f"{a_on['rms_arcsec']:.1f} (RMS)",
            "–",
            f"{a_on['sigma_arcsec']:.1f}",
        ]
    )
    table = Table(
        "Single factors, scheme (c), 480 s: final heading error beside the paper's figure values",
        [
            "error term",
            "paper (figs. 2–5)",
            'aid off: final (")',
            'aid off: max |err|, 240–480 s (")',
            'aid off: σ (")',
            'aid on: final (")',
            'aid on: max |err|, 240–480 s (")',
            'aid on: σ (")',
        ],
        rows,
        note=(
            "Deterministic cases: noise-free sensor, §7 filter tuning (ARW 0.001 °/√h, VRW 10 "
            "µg/√Hz, 0.02 °/h, 50 µg priors), so σ is the filter's and the error the "
            "deterministic response. Random walk: one seeded run (filter tuned to 0.0005 °/√h) "
            f"and the RMS of {a_off['runs']} runs; its white-noise bound is "
            f"{a_off['noise_bound_arcsec']:.1f}\". Reading of §3.1.1's 'drift over time "
            "0.01 °/h': a ramp reaching 0.01 °/h in 200 s, then held, as §3.1.5's."
        ),
    )
    figs = [_figure(stem, title, keys, runs, ctx) for stem, title, keys in _FIGURES]
    # The paper's fig. 5 is one run at about 10": its probability under N(0, sigma^2).
    p_one = stats.normal_abs_below(10.0, a_off["sigma_arcsec"])
    p_std10 = stats.p_std_below(10.0, a_off["sigma_arcsec"], 10)
    summary["arw_paper_10_arcsec"] = {"p_one_run_abs_below": p_one, "p_10run_std_below": p_std10}
    asym_off = summary["cases"]["asymmetry"]["off"]["final_error_arcsec"]
    asym_on = summary["cases"]["asymmetry"]["heading"]["final_error_arcsec"]
    return Section(
        key="b",
        title="Single-factor studies (the paper's figs. 2–5)",
        lead=(
            "Heading error against time for the ideal IMU and with each of the paper's error "
            "terms added alone, scheme (c) at 18 °/s and T_s = 1 s, 480 s at 39.9°N, carrier "
            "heading 0. Each case runs twice: without the encoder aid, as the paper's "
            "configuration, "
            "and with the encoder heading-constancy measurement (rotalign's default when the "
            "encoder angle is logged). The rotation-axis asymmetry is where it matters."
        ),
        figures=figs,
        tables=[table],
        summary=summary,
        notes=[
            f'Asymmetry: {asym_off:+.1f}" without the encoder aid, {asym_on:+.1f}" with it; '
            "the paper's 1\" (eq. 12) is reproducible only with the aid or without the "
            "rotation-axis asymmetry.",
            "Constant drift: the vertical gyro's 0.05 °/h is not modulated and lags the "
            "heading by about ε_U·T/2; the encoder aid observes it.",
            f"Random walk 0.0005 °/√h: the RMS over {a_off['runs']} runs is "
            f'{a_off["rms_arcsec"]:.1f}" (σ {a_off["sigma_arcsec"]:.1f}", bound '
            f'{a_off["noise_bound_arcsec"]:.1f}"). Fig. 5 shows one run: |e| ≤ 10" has '
            f"P = {p_one:.2f} for one run, so the figure is not below the bound; only as a "
            f'10-run std would 10" be improbable (P = {p_std10:.1e}).',
        ],
    )
