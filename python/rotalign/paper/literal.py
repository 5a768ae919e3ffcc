"""The paper's §3.1.5 comparison run as printed, and the slow-drift cases where rotation wins.

**Paper-literal Monte Carlo.** The paper's set has fixed biases (no turn-on spread) and it ran
10 runs per scheme with its filter (no encoder aid). So the deterministic part μ is the same in
every run and only the white noise scatters them, with the filter's σ. The paper prints one
number per scheme (120", 30", 45") without saying which statistic it is; both readings are
tested against the sampling distribution of 10 runs (``rotalign.paper.stats``):

* as a 10-run sample std: 9 s²/σ² ~ χ²(9), independent of μ;
* as a 10-run RMS: 10 RMS²/σ² ~ noncentral χ²(10, 10 μ²/σ²), with μ with the rotation-axis
  asymmetry and without it.

σ is the filter's 1σ for the two-position and rotating schemes (their biases are modulated, so
the filter's σ is the noise scatter: section c checks it). For static alignment the filter's σ
is the prior on the unobservable east drift, not the scatter of runs that share one fixed
drift, so σ there is estimated by the sample std s of the runs themselves, and the test allows
for that estimate's own uncertainty: the paper's std against ours is a ratio of two sample
variances, (value/s)² ~ F(n − 1, n − 1); the RMS reading takes σ at the upper end of its
97.5 % χ² confidence limit (the reading most favourable to the paper).

Two-position's printed "30.0′" is an unknown misprint: both readings, 30′ = 1800" and 30", are
tested, and neither is assumed.

**Slow drifts.** Deterministic runs (noise-free sensor, rotalign's filter without the aid) of
the two drift
shapes rotation is for: the paper's ramp (0 → 0.005 °/h over 200 s, held) and a warm-up
0.01·exp(-t/300 s) °/h, both on the horizontal gyros only.

API
---
LITERAL_RUNS
    10, the paper's count.
PAPER_NUMBERS
    scheme -> the paper's value, arcsec (two-position's "30.0′" read as 30"; ``ARCMIN_READING``
    is the other reading, 1800").
run_literal(ctx) -> dict
    The paper-literal Monte Carlo and both readings of each of the paper's numbers.
run_slow_drift(ctx) -> dict
    Final heading error of static, two-position, (b), (c) under the two slow drifts.
literal_table(lit), slow_drift_table(sd) -> Table
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from rotalign.align import Tuning
from rotalign.config import SensorSpec
from rotalign.montecarlo import chi_ratio_band
from rotalign.paper import stats
from rotalign.paper.common import (
    Context,
    Table,
    factor_sensor,
    noise_free,
    paper_monte_carlo,
    paper_sensor,
    simulate_align,
    sub_seed,
)
from rotalign.paper.modulation import scheme_spec

__all__ = [
    "ARCMIN_READING",
    "LITERAL_RUNS",
    "PAPER_NUMBERS",
    "literal_table",
    "run_literal",
    "run_slow_drift",
    "slow_drift_table",
]

LITERAL_RUNS = 10
PAPER_NUMBERS = {"static": 120.0, "two-position": 30.0, "improved": 45.0}
#: Two-position's "30.0′" as printed (arcmin), in arcsec.
ARCMIN_READING = 1800.0
_LABELS = {
    "static": "single-position",
    "two-position": "two-position",
    "typical": "(b) typical",
    "improved": "(c) improved",
}
# A reading is "consistent" when the value is not in the outer 2.5 % on its side (5 % two-sided).
_ALPHA = 0.025


def _no_axis_asymmetry(spec: SensorSpec) -> SensorSpec:
    k = list(spec.gyro.k_a_ppm)
    k[2] = 0.0
    g = spec.gyro.model_copy(update={"asymmetry_ppm": tuple(k), "asymmetry_datasheet_ppm": None})
    return spec.model_copy(update={"gyro": g})


def _verdict(p: float) -> str:
    return "consistent" if stats.tail(p) >= _ALPHA else "improbable"


def run_literal(ctx: Context) -> dict[str, Any]:
    """Run the paper-literal Monte Carlo (10 runs, fixed biases, aid off) and read its numbers.

    Returns
    -------
    dict
        Per scheme: the runs' mean, std and RMS, μ with and without the rotation-axis
        asymmetry, σ and its source, and for the paper's number P(std <= value) and
        P(RMS <= value) (with and without the asymmetry), each with a verdict.
    """
    cfg = ctx.config
    sens = paper_sensor(cfg)
    det_all, det_noasym = noise_free(sens), noise_free(_no_axis_asymmetry(sens))
    tuning = Tuning.navigation_grade()
    seed = sub_seed(cfg.seed, 7)
    n = LITERAL_RUNS
    out: dict[str, Any] = {
        "runs": n,
        "seed": seed,
        "turn_on_spread": 0.0,
        "encoder": "off",
        "consistency_tail": _ALPHA,
        "schemes": {},
    }
    for k, (name, value) in enumerate(PAPER_NUMBERS.items()):
        spec = scheme_spec(name, cfg)
        mu = simulate_align(cfg, spec, det_all, encoder="off", tuning=tuning).final_error_arcsec
        mu0 = simulate_align(cfg, spec, det_noasym, encoder="off", tuning=tuning).final_error_arcsec
        m = paper_monte_carlo(cfg, spec, sens, runs=n, seed=seed, tuning=tuning, encoder="off")
        ctx.progress("c: the paper's 10 runs", k + 1, len(PAPER_NUMBERS))
        err = m.error_arcsec[:, 0]
        std = float(np.std(err, ddof=1))
        filt = float(m.sigma_rms_arcsec()[0])
        if name == "static":
            sigma, source = std, "sample std of these runs (the filter's σ is the bias prior)"
            # The paper's 10-run std against ours: a ratio of two sample variances.
            p_std = stats.f_cdf((value / std) ** 2, n - 1, n - 1)
            std_test = f"F({n - 1}, {n - 1}) of the paper's std against ours"
            # σ at its upper 97.5 % limit, the RMS reading most favourable to the paper.
            sigma_rms = std * math.sqrt((n - 1) / stats.chi2_quantile(0.025, n - 1))
            rms_test = "noncentral χ² with σ at the upper 97.5 % limit of the runs' std"
        else:
            sigma, source = filt, "the filter's 1σ"
            p_std = stats.p_std_below(value, sigma, n)
            std_test = f"χ²({n - 1}) with the filter's σ"
            sigma_rms = sigma
            rms_test = "noncentral χ² with the filter's σ"
        p_rms = stats.p_rms_below(value, mu, sigma_rms, n)
        p_rms0 = stats.p_rms_below(value, mu0, sigma_rms, n)
        lo, hi = chi_ratio_band(n - 1, 0.99)
        extra: dict[str, Any] = {}
        if name == "two-position":
            p_std_m = stats.p_std_below(ARCMIN_READING, sigma, n)
            p_rms_m = stats.p_rms_below(ARCMIN_READING, mu, sigma_rms, n)
            extra["arcmin_reading"] = {
                "paper_arcsec": ARCMIN_READING,
                "p_std_below": p_std_m,
                "p_rms_below": p_rms_m,
                "as_std": _verdict(p_std_m),
                "as_rms": _verdict(p_rms_m),
            }
        out["schemes"][name] = {
            "paper_arcsec": value,
            "mean_arcsec": float(np.mean(err)),
            "std_arcsec": std,
            "rms_arcsec": float(np.sqrt(np.mean(err**2))),
            "filter_sigma_arcsec": filt,
            "sigma_arcsec": sigma,
            "sigma_source": source,
            "std_over_filter_sigma": std / filt,
            "std_ratio_band_99": [lo, hi],
            "mu_arcsec": mu,
            "mu_without_axis_asymmetry_arcsec": mu0,
            "expected_rms_arcsec": float(np.hypot(mu, sigma)),
            "expected_rms_without_axis_asymmetry_arcsec": float(np.hypot(mu0, sigma)),
            "p_std_below": p_std,
            "p_rms_below": p_rms,
            "p_rms_below_without_axis_asymmetry": p_rms0,
            "as_std": _verdict(p_std),
            "as_rms": _verdict(p_rms),
            "as_rms_without_axis_asymmetry": _verdict(p_rms0),
            "std_test": std_test,
            "rms_test": rms_test,
            "sigma_for_rms_arcsec": sigma_rms,
            **extra,
        }
    return out


def _pct(p: float) -> str:
    t = stats.tail(p)
    side = "≤" if p <= 0.5 else "≥"
    return f"P({side}) = {t:.2g}" if t >= 1e-4 else f"P({side}) < 1e-4"


def literal_table(lit: dict[str, Any]) -> Table:
    """Return the table of the paper-literal runs and both readings of the paper's numbers."""
    rows = []
    for name, s in lit["schemes"].items():
        rows.append(
            [
                _LABELS[name],
                f'{s["paper_arcsec"]:g}"',
                f"{s['mu_arcsec']:+.1f}",
                f"{s['mu_without_axis_asymmetry_arcsec']:+.1f}",
                f"{s['sigma_arcsec']:.1f}",
                f"{s['mean_arcsec']:+.1f}",
                f"{s['std_arcsec']:.1f}",
                f"{s['rms_arcsec']:.1f}",
                f"{s['as_std']}: {_pct(s['p_std_below'])}",
                f"{s['as_rms']}: {_pct(s['p_rms_below'])}",
                f"{s['as_rms_without_axis_asymmetry']}: "
                f"{_pct(s['p_rms_below_without_axis_asymmetry'])}",
            ]
        )
    return Table(
        f"The paper's set as printed: {lit['runs']} runs, fixed biases, no encoder aid — "
        "both readings of each number",
        [
            "scheme",
            "paper",
            'μ, deterministic (")',
            'μ without axis asymmetry (")',
            'σ (")',
            'runs: mean (")',
            'runs: std (")',
            'runs: RMS (")',
            "paper's number as a 10-run std",
            "as a 10-run RMS",
            "as a 10-run RMS, no axis asymmetry",
        ],
        rows,
        note=(
            "P(≤): the probability of a 10-run statistic at or below the paper's value (the "
            "lower tail); P(≥): at or above it (the upper tail), whichever side the value is "
            "on. Std: (n − 1)s²/σ² ~ χ²(n − 1) with the filter's σ; static: the paper's std "
            "against the std of our 10 runs, F(9, 9), since there σ is estimated from the same "
            "runs. RMS: nRMS²/σ² ~ noncentral χ²(n, nμ²/σ²); static with σ at the upper 97.5 % "
            "limit of its estimate. 'Consistent' means the tail P ≥ 2.5 %. Seed "
            f"{lit['seed']}. Two-position's printed '30.0′' is an unknown misprint: the row "
            'reads it as 30"; as 30′ = 1800" see the verdict table.'
        ),
    )


def run_slow_drift(ctx: Context) -> dict[str, Any]:
    """Deterministic heading error of four schemes under the ramp and a warm-up (aid off)."""
    cfg = ctx.config
    tuning = Tuning.navigation_grade()
    cases = {
        "ramp": (
            "ramp 0 → 0.005 °/h over 200 s, then held (horizontal gyros)",
            {"ramp": {"delta_dph": [0.005, 0.005, 0.0], "duration_s": 200.0}},
        ),
        "warmup": (
            "warm-up 0.01·exp(−t/300 s) °/h (horizontal gyros)",
            {"warmup": {"delta_dph": [0.01, 0.01, 0.0], "tau_s": 300.0}},
        ),
    }
    out: dict[str, Any] = {"encoder": "off", "cases": {}}
    for key, (label, gyro) in cases.items():
        sens = factor_sensor(label, gyro)
        vals = {}
        for name in _LABELS:
            r = simulate_align(cfg, scheme_spec(name, cfg), sens, encoder="off", tuning=tuning)
            vals[name] = r.final_error_arcsec
        out["cases"][key] = {"label": label, "heading_arcsec": vals}
    return out


def slow_drift_table(sd: dict[str, Any]) -> Table:
    """Return the table of the final heading error per scheme under the two slow drifts."""
    rows = [
        [c["label"]] + [f"{c['heading_arcsec'][n]:+.1f}" for n in _LABELS]
        for c in sd["cases"].values()
    ]
    return Table(
        "Where rotation wins: slow drifts the filter does not model (noise-free, no encoder aid)",
        ["unmodelled drift"] + [f'{lab} (")' for lab in _LABELS.values()],
        rows,
        note="Final heading error after 480 s, 12-state filter without drift states. A slow "
        "drift looks like a heading error to a static or two-position alignment; rotation "
        "modulates it.",
    )
