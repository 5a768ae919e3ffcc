"""The report's front and back matter: schemes figure, assumptions, encoder aid, appendix.

The appendix states what a reader needs; the derivations are in docs/theory.md.

API
---
scheme_figure(ctx) -> tuple[FigureSpec, dict]
    θ(t) and θ̇(t) of the compared schemes (the paper's fig. 1), with the two-position timing.
ASSUMPTIONS
    (topic, what we assumed, why) for every input the paper does not state.
ENCODER_AID
    The encoder aid defined: what it is, when it is valid, that it is not in the paper.
appendix(sections) -> tuple
    (title, text) paragraphs, numbers from the run: bound, statistics, period averages,
    filter, asymmetry, tilt,
    misalignment, each pointing to its docs/theory.md section.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from rotalign.paper.common import (
    SCHEME_COLORS,
    Context,
    FigureSpec,
    new_figure,
    save_figure,
    style,
)
from rotalign.paper.modulation import scheme_spec
from rotalign.schemes import build_scheme

__all__ = ["ASSUMPTIONS", "ENCODER_AID", "appendix", "scheme_figure"]

_SHOWN = (
    ("continuous", "(a) continuous"),
    ("typical", "(b) typical"),
    ("improved", "(c) improved"),
    ("two-position", "two-position"),
)


def scheme_figure(ctx: Context) -> tuple[FigureSpec, dict[str, Any]]:
    """Draw θ(t) and θ̇(t) of the rotating schemes over two periods and two-position over T."""
    cfg = ctx.config
    timing: dict[str, Any] = {}
    with style():
        fig = new_figure(7.0, 5.0)
        (a1, a2), (b1, b2) = fig.subplots(2, 2, sharex="row")
        per = float(build_scheme(scheme_spec("improved", cfg)).period or 0.0)
        t = np.linspace(0.0, 2.0 * per, 4001)
        for name, label in _SHOWN[:3]:
            sch = build_scheme(scheme_spec(name, cfg), duration_s=cfg.duration_s)
            th = np.degrees(sch.theta(t))
            if name == "continuous":
                th = (th + 180.0) % 360.0 - 180.0  # wrapped, or it leaves the axis
                th[1:][np.abs(np.diff(th)) > 180.0] = np.nan  # no line across the wrap
            col = SCHEME_COLORS[name]
            a1.plot(t, th, color=col, label=label, lw=1.1)
            a2.plot(t, np.degrees(sch.rate(t)), color=col, label=label, lw=1.1)
        for k in (1, 2):
            for ax in (a1, a2):
                ax.axvline(k * per, color="0.6", lw=0.7, ls=":")
        a1.set_ylabel("θ (deg)")
        a1.set_yticks([-180, -90, 0, 90, 180, 270, 360])
        a2.set_ylabel("θ̇ (deg/s)")
        a1.set_xlabel("time (s)")
        a2.set_xlabel(f"time (s); dotted: period boundaries ({per:.2f} s)")
        a1.set_title(f"rotating schemes, {cfg.rate_dps:g} °/s, T_s = {cfg.dwell_s:g} s")
        tp = build_scheme(scheme_spec("two-position", cfg), duration_s=cfg.duration_s)
        tt = np.linspace(0.0, cfg.duration_s, 9601)
        th = np.degrees(tp.theta(tt))
        moving = np.nonzero(np.abs(np.diff(th)) > 1e-9)[0]
        start, end = float(tt[moving[0]]), float(tt[moving[-1] + 1])
        timing = {
            "move_start_s": start,
            "move_end_s": end,
            "second_azimuth_deg": float(th[-1]),
            "rotating_period_s": per,
        }
        tp_col = SCHEME_COLORS["two-position"]
        b1.plot(tt, th, color=tp_col, lw=1.2, label="two-position")
        b2.plot(tt, np.degrees(tp.rate(tt)), color=tp_col, lw=1.2)
        for ax in (b1, b2):
            ax.axvspan(start, end, color=tp_col, alpha=0.15)
        b1.set_title(
            f"two-position: 0° for {start:.1f} s, move {end - start:.1f} s, 180° to "
            f"{cfg.duration_s:g} s",
            fontsize=8.5,
        )
        b1.set_yticks([0, 90, 180])
        b1.set_ylabel("θ (deg)")
        b2.set_ylabel("θ̇ (deg/s)")
        b1.set_xlabel("time (s)")
        b2.set_xlabel("time (s); shaded: the move")
        handles, names = a1.get_legend_handles_labels()
        h2, n2 = b1.get_legend_handles_labels()
        handles, names = handles + h2, names + n2
        fig.legend(handles, names, loc="outside lower center", ncol=4)
        save_figure(fig, "schemes", ctx.figures_dir)
    return (
        FigureSpec(
            "schemes",
            "The compared schemes (the paper's fig. 1 describes them in words): encoder angle "
            "θ (counter-clockwise +) and rate θ̇ against time. (b) turns 0 → 180 → 360 one way "
            "and back the other way; (c) goes out and back on each half-circle; both dwell T_s "
            "at 0° and 180° only. Two-position holds 0°, makes one 180° move centred in the "
            f"{cfg.duration_s:g} s window and holds 180°. Single-position (static) does not "
            "move. Every move accelerates at the drive's limit τ/J (J = 1.4043 kg·m², "
            "τ = 1.4 N·m).",
        ),
        timing,
    )


ASSUMPTIONS: tuple[tuple[str, str, str], ...] = (
    (
        "latitude",
        "39.9°N (Beijing), 50 m",
        "The paper's institute is in Beijing; the simulations' latitude is not stated. Every "
        "heading number scales with 1/cos L: at 34°N the white-noise bound is "
        f"{100.0 * (1.0 - math.cos(math.radians(39.9)) / math.cos(math.radians(34.0))):.1f} % "
        "lower.",
    ),
    (
        "asymmetry convention",
        "the paper's k′ is the model coefficient: ω_out = (1 + k + k′ sign ω)ω",
        "If k′ were the datasheet (K⁺ − K⁻)/K̄, the coefficient is half and so is the "
        "rotation-axis error (section a's eq. 12 row gives it for the model coefficient).",
    ),
    (
        "time-varying drift",
        "a ramp from 0 to the stated value over 200 s, then held (§3.1.5's wording)",
        "§3.1.1 says only 'drift over time 0.01 °/h'; we read it the same way.",
    ),
    (
        "accelerometers",
        "bias 50 µg, VRW 10 µg/√Hz per axis",
        "The paper gives no accelerometer values; these are typical of quartz-flexure "
        "instruments of this gyro class and matter only for static level and its tan L term.",
    ),
    (
        "turn-on spread (sections c, d)",
        "0.02 °/h and 50 µg 1σ per axis, fresh per run",
        "Equal to the filter's prior, so its σ is the right yardstick. The paper-literal "
        "Monte Carlo of section c has none, as in the paper.",
    ),
    (
        "turntable test (section d)",
        'mounting 3" pitch/roll, 5" heading; table tilt 3" (1σ per installation)',
        "The paper states none; these were chosen to make the level scatter comparable.",
    ),
    (
        "filter",
        "12-state Kalman filter (attitude, velocity, gyro and accelerometer biases)",
        "The paper does not describe its filter; ours is the standard PSINS-style model "
        "(docs/theory.md §2.1).",
    ),
)

ENCODER_AID = (
    "What it is. The turntable's encoder reports θ, the angle of the IMU on its axis. With it "
    "the filter computes the carrier's attitude Ĉ_b^n = Ĉ_p^n Rz(θ)ᵀ at every update. On a "
    "carrier that does not move, Ĉ_b^n must not change, so its change since the start of the "
    "window (mostly in heading) is a measurement of the filter's own attitude drift, with "
    "σ = 2\" for the encoder. It makes the rotation-axis gyro's bias, scale factor and "
    "asymmetry observable, which rotation about that axis alone cannot do.\n\n"
    "When it is valid: the carrier must not yaw during alignment (a turntable or a parked "
    "vehicle, not a moored ship); the IMU's mounting on the axis must be calibrated; encoder "
    "errors enter the measurement directly.\n\n"
    "It is not in the paper. Every 'aid off' result is rotalign's filter in the paper's "
    "configuration; 'aid on' rows show "
    "what rotalign adds (docs/theory.md §2.4)."
)


def appendix(sections: dict[str, Any]) -> tuple[tuple[str, str], ...]:
    """Return the appendix paragraphs, every number taken from the built sections' summaries."""
    from rotalign.paper import stats

    a, c = sections["a"].summary, sections["c"].summary
    cfg_bound = c["schemes"]["improved"]["off"]["noise_bound_arcsec"]
    arw = c["arw_eff_dpsh"]
    n = c["paper_literal"]["runs"]
    lo = (stats.chi2_quantile(0.05, n - 1) / (n - 1)) ** 0.5
    hi = (stats.chi2_quantile(0.95, n - 1) / (n - 1)) ** 0.5
    eq = a["equations"]
    c2 = eq["eq15"]["earth_rate_block"]["mean_cos2"]
    drift = eq["eq12"]["equivalent_vertical_drift_dph"]
    speed = eq["eq12"]["mean_abs_rate_period_dps"]
    return _appendix(cfg_bound, arw, n, lo, hi, c2, drift, speed)


def _appendix(
    bound: float,
    arw: float,
    n: int,
    lo: float,
    hi: float,
    c2: float,
    drift: float,
    speed: float,
) -> tuple[tuple[str, str], ...]:
    return (
        (
            "White-noise heading bound (docs/theory.md §1.3)",
            "The horizontal gyros see the Earth rate Ω cos L resolved on the turning IMU plus "
            "white "
            "noise of density N. Once the horizontal biases are modulated (whole periods), the "
            "only information about heading is the Earth-rate signal against that noise, and no "
            f'estimator does better than σ_ψ = N / (Ω cos L √T): {bound:.1f}" for N = {arw:g} °/√h '
            "at the report's latitude and window. Rotation does not lower it; it only removes the "
            "bias limit.",
        ),
        (
            "Statistics of the runs (docs/theory.md §7.2)",
            "For n runs N(μ, σ²): the sample std s obeys (n − 1)s²/σ² ~ χ²(n − 1) and does not see "
            "μ; the RMS about zero obeys n·RMS²/σ² ~ noncentral χ²(n, nμ²/σ²). A "
            f"{n}-run std lies in [{lo:.2f}, {hi:.2f}]σ with 90 % probability. Where σ is itself "
            "the std of runs, a std against it is a ratio of sample variances, F(n − 1, m − 1). "
            "One run has |e| ≤ x with probability erf(x/(σ√2)); two designs on the same seeds are "
            "compared by the paired t-test of their squared errors.",
        ),
        (
            "Period averages (docs/theory.md §3)",
            "A p-frame error E turns into the carrier frame as Rz(θ)E. Over whole periods of a "
            "scheme whose moves are symmetric, ⟨cos θ⟩ = ⟨sin θ⟩ = 0, so constant horizontal "
            "errors vanish; ⟨cos 2θ⟩ does not (dwells at 0°/180° add 4T_s/T and the slow "
            f"acceleration phases more: {c2:.3f} here), which is what eqs. 9, 15 and 22 "
            "carry. A ramp "
            "leaks through the first moment (1/T)∫Rz(θ)(t − t₀)dt.",
        ),
        (
            "Eq. 15 (docs/theory.md §3.6)",
            "Split M = [[0, δ₁], [δ₂, 0]] into a symmetric part (δ₁ + δ₂)/2·[[0, 1], [1, 0]] "
            "and an "
            "antisymmetric part (δ₁ − δ₂)/2·[[0, 1], [−1, 0]]. The antisymmetric part is a "
            "rotation generator and commutes with Rz(θ): it stays. The symmetric part turns at 2θ: "
            "Rz[[0, 1], [1, 0]]Rzᵀ = [[−sin 2θ, cos 2θ], [cos 2θ, sin 2θ]]. So the average is "
            "±(δ₁ − δ₂)/2 + (δ₁ + δ₂)/2·⟨cos 2θ⟩ off the diagonal.",
        ),
        (
            "Asymmetry and the rotation axis (docs/theory.md §3.5, §4)",
            "The asymmetry error k′|θ̇| has the sign of nothing: reversing the direction does not "
            "reverse it. On the rotation axis it is an unmodulated vertical drift k′⟨|θ̇|⟩ "
            f"({drift:.2f} °/h at {speed:.1f} °/s mean speed), which the filter cannot tell from a "
            "heading error without the encoder aid.",
        ),
        (
            "Filter model (docs/theory.md §2.1)",
            "States: attitude error φ (3), velocity error (3), gyro bias (3), accelerometer bias "
            "(3) in the IMU frame; measurement: zero velocity. The IMU's rotation enters only "
            "through C_p^n(t), which is what modulates the bias columns.",
        ),
        (
            "Tilt coupling (docs/theory.md §4)",
            "If the rotation axis is tilted by β from vertical, any error of the "
            "rotation-axis gyro "
            "has a horizontal part ε·sin β fixed in the carrier: rotation does not modulate it, "
            "and its east part moves the heading by ε·sin β_E/(Ω cos L).",
        ),
        (
            "Misalignment and level (docs/theory.md §3.6)",
            "The two angles that couple the turntable rate into the horizontal gyros integrate to "
            "an attitude error that depends on θ only; the filter takes its IMU-fixed part for an "
            "accelerometer bias and leaves a level error about equal to the angle.",
        ),
    )
