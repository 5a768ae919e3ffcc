"""Section c: Monte Carlo comparison of the five schemes (the paper's fig. 6).

Each scheme: ``runs`` seeded simulate + align runs of the paper's §3.1.5 set with a turn-on
spread equal to the filter's prior added to its constant biases, so the random part is the
quantity the filter's sigma describes and the mean is the set's deterministic part. Every
scheme uses the same base seed (common random numbers: run i draws the same noise and
turn-on biases in every scheme), once with the encoder aid off (the paper's configuration) and once
with it on. A noise-free run of the same set gives the deterministic part on its own.

Two more tables come from ``rotalign.paper.literal``: the paper's set as printed (10 runs,
fixed biases, no aid) with both readings of its 120"/30"/45", and the slow drifts (ramp,
warm-up) where rotation wins.

API
---
run(ctx) -> Section
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from rotalign import units as u
from rotalign.align import Tuning
from rotalign.montecarlo import McResult, chi_ratio_band, noise_bound_arcsec
from rotalign.paper import literal, stats
from rotalign.paper.common import (
    SCHEME_COLORS,
    SCHEMES,
    Context,
    FigureSpec,
    Section,
    Table,
    new_figure,
    noise_free,
    paper_monte_carlo,
    paper_sensor,
    save_figure,
    simulate_align,
    style,
    sub_seed,
)
from rotalign.paper.modulation import scheme_spec
from rotalign.paper.single_factor import ENCODER_MODES

__all__ = ["CONVERGED_WITHIN", "PAPER_VALUES", "TUNINGS", "run"]

#: "Converged": the RMS over the runs stays within this factor of its final value from then on.
CONVERGED_WITHIN = 1.1
#: The tunings every scheme comparison is shown with: the report's and the sensor-derived one
#: (the sweep study's), by name.
TUNINGS = ("navigation-grade", "from the sensor file")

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


def _settle_time(t: np.ndarray, rms: np.ndarray, level: float) -> float | None:
    """First time after which ``rms`` stays at or below ``level`` (None: it never does)."""
    above = np.nonzero(rms > level)[0]
    if above.size == 0:
        return float(t[0])
    k = int(above[-1]) + 1
    return float(t[k]) if k < len(t) else None


def _convergence(mcs: dict[tuple[str, str], McResult]) -> dict[str, Any]:
    """Per scheme (aid off): when the RMS settles within ``CONVERGED_WITHIN`` of its final value."""
    out: dict[str, Any] = {"rule_within": CONVERGED_WITHIN}
    for name, _ in SCHEMES:
        m = mcs[(name, "off")]
        rms = m.history_rms_arcsec()[:, 0]
        t = m.history_t_s
        out[name] = {
            "final_rms_arcsec": float(rms[-1]),
            "settle_s": _settle_time(t, rms, CONVERGED_WITHIN * float(rms[-1])),
        }
    return out


def _tuning_sensitivity(ctx: Context, seed: int) -> dict[str, Any]:
    """(c) and two-position without the aid under the sensor-derived tuning (same seeds)."""
    cfg = ctx.config
    sens = paper_sensor(cfg)
    tuning = Tuning.from_sensor(sens)
    out: dict[str, Any] = {"tuning": TUNINGS[1], "encoder": "off", "schemes": {}}
    errs = {}
    for k, name in enumerate(("two-position", "improved")):
        spec = scheme_spec(name, cfg)
        det = simulate_align(cfg, spec, noise_free(sens), encoder="off", tuning=tuning)
        m = paper_monte_carlo(
            cfg, spec, sens, runs=cfg.runs, seed=seed, tuning=tuning, encoder="off", turn_on=True
        )
        ctx.progress("c: the second tuning", k + 1, 2)
        st = _stats(m, det.final_error_arcsec)
        out["schemes"][name] = {k2: v for k2, v in st.items()}
        errs[name] = m.error_arcsec[:, 0]
    out["improved_vs_two_position"] = stats.paired_rms(errs["improved"], errs["two-position"])
    return out


def _paired(mcs: dict[tuple[str, str], McResult]) -> dict[str, Any]:
    """Paired tests of the comparisons the paper makes (same seeds in every scheme)."""
    out: dict[str, Any] = {}
    for a, b in (
        ("improved", "two-position"),
        ("typical", "two-position"),
        ("improved", "static"),
        ("improved", "typical"),
    ):
        for mode, _ in ENCODER_MODES:
            out[f"{a}_vs_{b}_{mode}"] = stats.paired_rms(
                mcs[(a, mode)].error_arcsec[:, 0], mcs[(b, mode)].error_arcsec[:, 0]
            )
    return out


def _bound_curve(t: np.ndarray, arw_dpsh: float, lat_deg: float) -> np.ndarray:
    """N / (Omega cos L sqrt(t)), arcsec (docs/theory.md §1.3)."""
    return np.asarray(noise_bound_arcsec(arw_dpsh, arw_dpsh, lat_deg, t))


def _fig_rms(mcs: dict[tuple[str, str], McResult], ctx: Context, arw: float) -> FigureSpec:
    cfg = ctx.config
    with style():
        fig = new_figure(7.0, 3.6)
        axes = fig.subplots(1, 2, sharey=True)
        for ax, (mode, mode_label) in zip(axes, ENCODER_MODES, strict=True):
            for name, label in SCHEMES:
                m = mcs[(name, mode)]
                col = SCHEME_COLORS[name]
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
        axes[0].set_ylabel("heading error: RMS and 1σ (arcsec)")
        axes[0].legend(loc="upper right", fontsize=7)
        save_figure(fig, "c_rms", ctx.figures_dir)
    return FigureSpec(
        "c_rms",
        f"Heading RMS over {cfg.runs} runs (solid) and the filter's σ (dashed) against time, "
        "per scheme, with the white-noise bound N/(Ω cos L √t) (dotted). Without the encoder "
        "aid the rotating schemes' RMS sits above σ by the asymmetry's deterministic part.",
    )


def _median_run(m: McResult) -> int:
    """Index of the run whose final heading error is the median of the runs."""
    err = m.error_arcsec[:, 0]
    return int(np.argsort(err)[(len(err) - 1) // 2])


def _fig_one_run(mcs: dict[tuple[str, str], McResult], ctx: Context) -> FigureSpec:
    shown = []
    with style():
        fig = new_figure(7.0, 3.5)
        ax = fig.add_subplot()
        for name, label in SCHEMES:
            m = mcs[(name, "off")]
            i = _median_run(m)
            shown.append(f"{label.split(' (')[0]} run {i}")
            ax.plot(
                m.history_t_s,
                m.history_error_arcsec[i, :, 0],
                color=SCHEME_COLORS[name],
                label=label,
            )
        ax.set_ylim(-800, 800)
        ax.set_xlabel("time (s)")
        ax.set_ylabel("heading error (arcsec, + = clockwise)")
        ax.set_title("The median run of each scheme (median final error), encoder aid off")
        handles, names = ax.get_legend_handles_labels()
        fig.legend(handles, names, loc="outside lower center", ncol=3)
        save_figure(fig, "c_one_run", ctx.figures_dir)
    return FigureSpec(
        "c_one_run",
        "One run per scheme, as the paper's fig. 6 shows one: for each scheme the run whose "
        "final heading error is the median of its runs (" + "; ".join(shown) + "), so the "
        "curve is typical, not an extreme draw.",
    )


def run(ctx: Context) -> Section:
    """Build section c."""
    cfg = ctx.config
    sens = paper_sensor(cfg)
    det_sensor = noise_free(sens)
    tuning = Tuning.navigation_grade()
    seed = sub_seed(cfg.seed, 3)
    mcs: dict[tuple[str, str], McResult] = {}
    by_scheme: dict[str, dict[str, Any]] = {}
    rows = []
    total = cfg.runs * len(SCHEMES) * len(ENCODER_MODES)
    done = 0
    step = "c: Monte Carlo of the five schemes"
    for name, label in SCHEMES:
        spec = scheme_spec(name, cfg)
        by_scheme[name] = {}
        for mode, mode_label in ENCODER_MODES:
            det = simulate_align(cfg, spec, det_sensor, encoder=mode, tuning=tuning)
            base = done

            def report_progress(d: int, _n: int, b: int = base) -> None:
                ctx.progress(step, b + d, total)

            m = paper_monte_carlo(
                cfg,
                spec,
                sens,
                runs=cfg.runs,
                seed=seed,
                tuning=tuning,
                encoder=mode,
                turn_on=True,
                progress=report_progress,
            )
            done += cfg.runs
            mcs[(name, mode)] = m
            st = _stats(m, det.final_error_arcsec)
            st["final_errors_arcsec"] = m.error_arcsec[:, 0]
            st["history"] = {
                "t_s": m.history_t_s,
                "rms_arcsec": m.history_rms_arcsec()[:, 0],
                "sigma_arcsec": m.history_sigma_mean_arcsec()[:, 0],
            }
            by_scheme[name][mode] = st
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
    paired = _paired(mcs)
    convergence = _convergence(mcs)
    pv_tp, pv_tp_on = (
        paired["improved_vs_two-position_off"],
        paired["improved_vs_two-position_heading"],
    )
    pv_cb = paired["improved_vs_typical_off"]
    second_tuning = _tuning_sensitivity(ctx, seed)
    lit = literal.run_literal(ctx)
    slow = literal.run_slow_drift(ctx)
    imp_off, imp_on = by_scheme["improved"]["off"], by_scheme["improved"]["heading"]
    typ_off, tp_off = by_scheme["typical"]["off"], by_scheme["two-position"]["off"]
    rot_rms = min(imp_off["rms_arcsec"], typ_off["rms_arcsec"])
    warm = slow["cases"]["warmup"]["heading_arcsec"]
    ramp = slow["cases"]["ramp"]["heading_arcsec"]
    st = by_scheme["static"]["off"]
    # docs/theory.md §1.2: the east drift's share of the heading, -eps_E / (Omega cos L).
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
            "The paper describes no filter and no encoder aid: the first row of each scheme runs "
            "rotalign's filter (navigation-grade tuning) "
            "without it; the second row switches it on.\n\n"
            "The second table runs the paper's set as printed instead: fixed biases, no "
            'turn-on spread, 10 runs, no aid. The paper does not say whether its 120", 30" '
            'and 45" are 10-run standard deviations or RMS values, so each is read both ways '
            "against the sampling distribution of 10 runs (appendix, statistics). The third "
            "table holds the slow drifts for which rotation is the remedy."
        ),
        figures=figs,
        tables=[table, literal.literal_table(lit), literal.slow_drift_table(slow)],
        summary={
            "config": {
                "runs": cfg.runs,
                "seed": seed,
                "turn_on_gyro_dph": cfg.turn_on_gyro_dph,
                "turn_on_accel_ug": cfg.turn_on_accel_ug,
                "tuning": "Tuning.navigation_grade() (docs/theory.md §7)",
                "common_random_numbers": True,
            },
            "arw_eff_dpsh": arw,
            "schemes": by_scheme,
            "paired": paired,
            "convergence": convergence,
            "tuning_sensitivity": second_tuning,
            "paper_literal": lit,
            "slow_drift": slow,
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
            "Filter σ without the aid: (a) "
            f'{by_scheme["continuous"]["off"]["sigma_arcsec"]:.1f}", (b) '
            f'{typ_off["sigma_arcsec"]:.1f}", (c) {imp_off["sigma_arcsec"]:.1f}", two-position '
            f'{tp_off["sigma_arcsec"]:.1f}", static {st["sigma_arcsec"]:.0f}".',
            "Rotation against two-position, with rotalign's filter without the aid: "
            f"two-position's RMS {tp_off['rms_arcsec']:.0f}\" against (b)'s "
            f'{typ_off["rms_arcsec"]:.0f}" and (c)\'s {imp_off["rms_arcsec"]:.0f}" (ratio '
            f"{tp_off['rms_arcsec'] / rot_rms:.2f} to the better of them); paired on the shared "
            f"seeds, (c) over two-position: ratio {pv_tp['ratio']:.2f} "
            f"[{pv_tp['ratio_ci'][0]:.2f}, {pv_tp['ratio_ci'][1]:.2f}], P = "
            f"{pv_tp['p_two_sided']:.2g}. With the aid: RMS "
            f'{imp_on["rms_arcsec"]:.0f}" against '
            f'{by_scheme["two-position"]["heading"]["rms_arcsec"]:.0f}", paired ratio '
            f"{pv_tp_on['ratio']:.2f}, P = {pv_tp_on['p_two_sided']:.2g}.",
            "Where rotation does win: the slow drifts of the last table. Warm-up: static "
            f'{warm["static"]:+.0f}", two-position {warm["two-position"]:+.0f}", (b) '
            f'{warm["typical"]:+.1f}", (c) {warm["improved"]:+.1f}"; ramp: static '
            f'{ramp["static"]:+.0f}", two-position {ramp["two-position"]:+.1f}", (b) '
            f'{ramp["typical"]:+.1f}", (c) {ramp["improved"]:+.1f}".',
            "Improved (c) against typical (b), paired on the shared seeds without the aid: ratio "
            f"{pv_cb['ratio']:.2f} [{pv_cb['ratio_ci'][0]:.2f}, {pv_cb['ratio_ci'][1]:.2f}], P = "
            f"{pv_cb['p_two_sided']:.2g}. Under the filter the "
            f'horizontal ramp leaves {ramp["typical"]:+.1f}" (b) and {ramp["improved"]:+.1f}" '
            "(c); the modulation analysis (section a) puts (b) slightly ahead on slow drift, "
            "since only (c) leaks a ramp in quadrature through its first moment. Without the "
            "aid the "
            f'deterministic parts are {typ_off["deterministic_arcsec"]:+.0f}" (b) and '
            f'{imp_off["deterministic_arcsec"]:+.0f}" (c), with the aid '
            f'{by_scheme["typical"]["heading"]["deterministic_arcsec"]:+.1f}" and '
            f'{imp_on["deterministic_arcsec"]:+.1f}", under a σ of '
            f'{imp_on["sigma_arcsec"]:.0f}".',
        ],
    )
