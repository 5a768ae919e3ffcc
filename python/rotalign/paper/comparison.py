"""Section c: Monte Carlo comparison of the five schemes (the paper's fig. 6).

Each scheme: ``runs`` seeded simulate + align runs of the paper's §3.1.5 set with a turn-on
spread equal to the filter's prior added to its constant biases, so the random part is the
quantity the filter's sigma describes and the mean is the set's deterministic part. Every
scheme uses the same base seed (common random numbers: run i draws the same noise and
turn-on biases in every scheme), once with the encoder aid off (the paper's filter) and once
with it on. A noise-free run of the same set gives the deterministic part on its own.

API
---
run(ctx) -> Section
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from rotalign import units as u
from rotalign.align import AlignOptions, Tuning
from rotalign.montecarlo import McResult, chi_ratio_band, monte_carlo
from rotalign.paper.common import (
    SCHEMES,
    Context,
    FigureSpec,
    Section,
    Table,
    new_figure,
    noise_free,
    paper_sensor,
    save_figure,
    simulate_align,
    style,
    sub_seed,
)
from rotalign.paper.modulation import scheme_spec
from rotalign.paper.single_factor import ENCODER_MODES

__all__ = ["PAPER_VALUES", "run"]

#: What the paper reports for the schemes it compared (§3.1.5), as printed.
PAPER_VALUES = {"static": '120"', "two-position": "30.0′ (sic)", "improved": '45"'}


def _stats(m: McResult, deterministic: float) -> dict[str, Any]:
    s = m.summary(0.99)
    h = s["heading"]
    lo, hi = chi_ratio_band(m.runs, 0.99)
    # The spread about the mean has n - 1 degrees of freedom.
    lo1, hi1 = chi_ratio_band(max(m.runs - 1, 1), 0.99)
    std_ratio = h["std_arcsec"] / h["sigma_arcsec"]
    return {
        "runs": m.runs,
        "deterministic_arcsec": deterministic,
        "mean_arcsec": h["mean_arcsec"],
        "std_arcsec": h["std_arcsec"],
        "rms_arcsec": h["rms_arcsec"],
        "sigma_arcsec": h["sigma_arcsec"],
        "rms_over_sigma": h["rms_over_sigma"],
        "std_over_sigma": std_ratio,
        "ratio_band_99": [lo, hi],
        "std_ratio_band_99": [lo1, hi1],
        "rms_consistent": bool(lo <= h["rms_over_sigma"] <= hi),
        "std_consistent": bool(lo1 <= std_ratio <= hi1),
        # The mean against the deterministic part: a z-score with the sample's own spread.
        "mean_minus_deterministic_z": (h["mean_arcsec"] - deterministic)
        / (h["std_arcsec"] / math.sqrt(m.runs)),
        "pitch_rms_arcsec": s["pitch"]["rms_arcsec"],
        "roll_rms_arcsec": s["roll"]["rms_arcsec"],
        "noise_bound_arcsec": s["noise_bound_arcsec"],
        "expected_rms_arcsec": math.hypot(deterministic, h["sigma_arcsec"]),
    }


def _bound_curve(t: np.ndarray, arw_dpsh: float, lat_deg: float) -> np.ndarray:
    """N / (Omega cos L sqrt(t)), arcsec (theory.md 1.3)."""
    n = arw_dpsh * u.DEG_PER_SQRT_HOUR
    return n / (u.OMEGA_IE * math.cos(math.radians(lat_deg)) * np.sqrt(t)) / u.ARCSEC


def _fig_rms(mcs: dict[tuple[str, str], McResult], ctx: Context, arw: float) -> FigureSpec:
    cfg = ctx.config
    with style():
        fig = new_figure(7.0, 3.6)
        axes = fig.subplots(1, 2, sharey=True)
        for ax, (mode, mode_label) in zip(axes, ENCODER_MODES, strict=True):
            for i, (name, label) in enumerate(SCHEMES):
                m = mcs[(name, mode)]
                col = f"C{i}"
                ax.semilogy(m.history_t_s, m.history_rms_arcsec()[:, 0], color=col, label=label)
                ax.semilogy(
                    m.history_t_s, m.history_sigma_mean_arcsec()[:, 0], color=col, ls="--", lw=1.0
                )
            t = m.history_t_s
            ax.semilogy(
                t, _bound_curve(t, arw, cfg.lat_deg), color="k", lw=1.6, ls=":", label="noise bound"
            )
            ax.set_title(f"{mode_label}: RMS (solid) and σ (dashed)")
            ax.set_xlabel("time (s)")
            ax.set_ylim(10.0, 1e4)
        axes[0].set_ylabel("heading error RMS / 1σ (arcsec)")
        axes[0].legend(loc="upper right", fontsize=7)
        save_figure(fig, "c_rms", ctx.figures_dir)
    return FigureSpec(
        "c_rms",
        f"Heading RMS over {cfg.runs} runs (solid) and the filter's σ (dashed) against time, "
        "per scheme, with the white-noise bound N/(Ω cos L √t) (dotted). Without the encoder "
        "aid the rotating schemes' RMS sits above σ by the asymmetry's deterministic part.",
    )


def _fig_one_run(mcs: dict[tuple[str, str], McResult], ctx: Context) -> FigureSpec:
    with style():
        fig = new_figure(7.0, 3.3)
        ax = fig.add_subplot()
        for name, label in SCHEMES:
            m = mcs[(name, "off")]
            ax.plot(m.history_t_s, m.history_error_arcsec[0, :, 0], label=label)
        ax.set_ylim(-800, 800)
        ax.set_xlabel("time (s)")
        ax.set_ylabel("heading error (arcsec, + = clockwise)")
        ax.set_title("One run per scheme (run 0, the same draws), encoder aid off — as fig. 6")
        ax.legend(loc="lower right", ncol=2)
        save_figure(fig, "c_one_run", ctx.figures_dir)
    return FigureSpec(
        "c_one_run",
        "One run of each scheme with the same noise and turn-on draws, as the paper's fig. 6 "
        "shows one run per scheme.",
    )


def run(ctx: Context) -> Section:
    """Build section c."""
    cfg = ctx.config
    sens = paper_sensor(cfg)
    det_sensor = noise_free(sens)
    tuning = Tuning.navigation_grade()
    seed = sub_seed(cfg.seed, 3)
    mcs: dict[tuple[str, str], McResult] = {}
    stats: dict[str, dict[str, Any]] = {}
    rows = []
    total = cfg.runs * len(SCHEMES) * len(ENCODER_MODES)
    done = 0
    step = "c: Monte Carlo of the five schemes"
    for name, label in SCHEMES:
        spec = scheme_spec(name, cfg)
        stats[name] = {}
        for mode, mode_label in ENCODER_MODES:
            det = simulate_align(cfg, spec, det_sensor, encoder=mode, tuning=tuning)
            base = done

            def report_progress(d: int, _n: int, b: int = base) -> None:
                ctx.progress(step, b + d, total)

            m = monte_carlo(
                spec,
                runs=cfg.runs,
                seed=seed,
                lat_deg=cfg.lat_deg,
                height_m=cfg.height_m,
                rate_hz=cfg.imu_rate_hz,
                duration_s=cfg.duration_s,
                sensor=sens,
                tuning=tuning,
                options=AlignOptions(encoder=mode),
                turn_on_gyro_dph=cfg.turn_on_gyro_dph,
                turn_on_accel_ug=cfg.turn_on_accel_ug,
                progress=report_progress,
            )
            done += cfg.runs
            mcs[(name, mode)] = m
            st = _stats(m, det.final_error_arcsec)
            st["history"] = {
                "t_s": m.history_t_s,
                "rms_arcsec": m.history_rms_arcsec()[:, 0],
                "sigma_arcsec": m.history_sigma_mean_arcsec()[:, 0],
            }
            stats[name][mode] = st
            rows.append(
                [
                    label,
                    mode_label.replace("encoder aid ", ""),
                    f"{st['deterministic_arcsec']:+.1f}",
                    f"{st['mean_arcsec']:+.1f}",
                    f"{st['std_arcsec']:.1f}",
                    f"{st['rms_arcsec']:.1f}",
                    f"{st['sigma_arcsec']:.1f}",
                    f"{st['std_over_sigma']:.2f} "
                    f"[{st['std_ratio_band_99'][0]:.2f}, {st['std_ratio_band_99'][1]:.2f}]"
                    + ("" if st["std_consistent"] else " ✗"),
                    f"{st['rms_over_sigma']:.2f}" + ("" if st["rms_consistent"] else " ✗"),
                    f"{st['noise_bound_arcsec']:.1f}",
                    PAPER_VALUES.get(name, "–") if mode == "off" else "",
                ]
            )
    arw = float(math.sqrt((sens.gyro.arw_dpsh[0] ** 2 + sens.gyro.arw_dpsh[1] ** 2) / 2.0))
    table = Table(
        f"Final heading statistics over {cfg.runs} runs per scheme (480 s, 39.9°N)",
        [
            "scheme",
            "encoder aid",
            'deterministic part (")',
            'mean (")',
            'std (")',
            'RMS (")',
            'filter σ (")',
            "std/σ [99 % χ² band]",
            "RMS/σ",
            'noise bound (")',
            "paper",
        ],
        rows,
        note=(
            "Simulated: the paper's §3.1.5 set (0.02 °/h, ramp 0.005 °/h over 200 s, SF, "
            'asymmetry, 10" misalignment, ARW 0.001 °/√h; accelerometers 50 µg, 10 µg/√Hz) '
            f"plus a turn-on spread of {cfg.turn_on_gyro_dph:g} °/h and "
            f"{cfg.turn_on_accel_ug:g} µg (1σ, every axis, fresh per run). Filter: §7 tuning. "
            "The deterministic part is a noise-free run of the same set; the mean should sit on "
            "it and the std on σ. ✗ marks a ratio outside its band."
        ),
    )
    figs = [_fig_rms(mcs, ctx, arw), _fig_one_run(mcs, ctx)]
    imp_off, imp_on = stats["improved"]["off"], stats["improved"]["heading"]
    st = stats["static"]["off"]
    # theory.md 1.2: the east drift's share of the heading, -eps_E / (Omega cos L).
    eps_e = sens.gyro.bias_dph[0]
    om_cl = u.OMEGA_IE * math.cos(math.radians(cfg.lat_deg))
    bias_limit = -eps_e * u.DEG_PER_HOUR / om_cl / u.ARCSEC
    return Section(
        key="c",
        title="Scheme comparison (the paper's fig. 6): Monte Carlo",
        lead=(
            f"{cfg.runs} seeded runs of each of the five schemes with the paper's §3.1.5 error "
            "set (the paper ran 10; `--runs 10` matches it). The paper's set has constant "
            "biases, so a turn-on spread equal to the filter's prior is added to them: the "
            "static case is then the bias-limited random quantity the filter's σ describes. "
            "The paper's filter has no encoder aid, so the first row of each scheme runs "
            "without it; the second row switches it on."
        ),
        figures=figs,
        tables=[table],
        summary={
            "config": {
                "runs": cfg.runs,
                "seed": seed,
                "turn_on_gyro_dph": cfg.turn_on_gyro_dph,
                "turn_on_accel_ug": cfg.turn_on_accel_ug,
                "tuning": "Tuning.navigation_grade() (theory.md section 7)",
                "common_random_numbers": True,
            },
            "arw_eff_dpsh": arw,
            "schemes": stats,
        },
        notes=[
            f'Static: deterministic {st["deterministic_arcsec"]:+.0f}", spread '
            f'{st["std_arcsec"]:.0f}" against σ {st["sigma_arcsec"]:.0f}": bias-limited, '
            f'−ε_E/(Ω cos L) = {bias_limit:+.1f}" for {eps_e:g} °/h east (plus the ramp and '
            "tan L·∇_E/g, section f).",
            f'Improved (c) without the aid: RMS {imp_off["rms_arcsec"]:.1f}" = the '
            f'asymmetry-dominated deterministic {imp_off["deterministic_arcsec"]:+.1f}" '
            f'combined with σ {imp_off["sigma_arcsec"]:.1f}"; with the aid: RMS '
            f'{imp_on["rms_arcsec"]:.1f}" against σ {imp_on["sigma_arcsec"]:.1f}".',
            "The rotating schemes (a), (b), (c) share one white-noise σ; two-position is a "
            "little worse, static is bias-limited.",
        ],
    )
