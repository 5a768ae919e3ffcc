"""Section f: each number the paper reports beside ours, with the reason for every difference.

Built only from the other sections' summaries (and closed forms of theory.md sections 1.2,
1.3 and 4, evaluated here), so every "ours" value is one the report shows elsewhere.

API
---
run(ctx, sections) -> Section
"""

from __future__ import annotations

import math
from typing import Any

from rotalign import units as u
from rotalign.paper.common import Context, Section, Table, paper_sensor

__all__ = ["run"]


def run(ctx: Context, sections: dict[str, Section]) -> Section:
    """Build section f from sections a-e."""
    cfg = ctx.config
    sens = paper_sensor(cfg)
    a, b, c, d, e = (sections[k].summary for k in "abcde")
    om_cl = u.OMEGA_IE * math.cos(math.radians(cfg.lat_deg))
    eps = sens.gyro.bias_dph[0] * u.DEG_PER_HOUR
    ramp = sens.gyro.ramp.delta_dph[0] * u.DEG_PER_HOUR if sens.gyro.ramp else 0.0
    accel_e = sens.accel.bias_ug[0] * u.MICRO_G
    g = u.STANDARD_GRAVITY
    # theory.md 1.2: delta psi = -eps_E / (Omega cos L) + tan L * grad_E / g.
    static_bias = -eps / om_cl / u.ARCSEC
    static_ramp = -ramp / om_cl / u.ARCSEC
    static_accel = math.tan(math.radians(cfg.lat_deg)) * accel_e / g / u.ARCSEC
    eps_for_120 = 120.0 * u.ARCSEC * om_cl / u.DEG_PER_HOUR
    cs = c["schemes"]
    st, tp, imp = cs["static"]["off"], cs["two-position"]["off"], cs["improved"]
    bound = imp["off"]["noise_bound_arcsec"]
    bound_34 = bound * math.cos(math.radians(cfg.lat_deg)) / math.cos(math.radians(34.0))
    cases = b["cases"]
    arw_mc = b["arw_monte_carlo"]["off"]
    arw_needed_10 = 0.0005 * 10.0 / arw_mc["noise_bound_arcsec"]
    t_for_10 = cfg.duration_s * (arw_mc["noise_bound_arcsec"] / 10.0) ** 2
    sched = a["schemes"]["improved"]["schedule"]
    accel_time = sched["accel_time_s"]
    accel_rad = sched["accel_dps2"] * u.DEG_PER_S2
    rate_for_035 = 0.35 * accel_rad / u.DEG_PER_S
    tt = d
    demeaned = d["std_installation_means_removed_arcsec"]
    eq12 = a["equations"]["eq12"]
    n_runs = imp["off"]["runs"]

    def ci10(sigma: float) -> str:
        return f'[{0.61 * sigma:.0f}, {1.37 * sigma:.0f}]"'

    def fin(key: str, mode: str = "off") -> float:
        return float(cases[key][mode]["final_error_arcsec"])

    rows: list[list[str]] = [
        [
            "abstract, §4",
            '30" (1σ) heading in 8 min (experiment)',
            f'(c) with the aid: RMS {imp["heading"]["rms_arcsec"]:.1f}" over {n_runs} runs, '
            f'σ {imp["heading"]["sigma_arcsec"]:.1f}"; turntable std '
            f'{tt["std_arcsec"]["heading"]:.1f}"; bound {bound:.1f}"',
            "Below the white-noise bound of the stated gyro (ARW 0.001 °/√h, 480 s, 39.9°N). The "
            'paper itself reports three different figures for it (30", 45", 12.5").',
        ],
        [
            "§3.1.5, fig. 6",
            'single-position: "within 120""',
            f'deterministic {st["deterministic_arcsec"]:+.0f}"; {n_runs} runs: mean '
            f'{st["mean_arcsec"]:+.0f}", std {st["std_arcsec"]:.0f}", σ '
            f'{st["sigma_arcsec"]:.0f}"',
            f'Bias-limited: −ε_E/(Ω cos L) = {static_bias:+.1f}" for 0.02 °/h east, the ramp '
            f'{static_ramp:+.1f}", tan L·∇_E/g {static_accel:+.1f}" (theory §1.2). 120" needs '
            f"ε_E ≈ {eps_for_120:.4f} °/h, or a statistic other than the error.",
        ],
        [
            "§3.1.5, fig. 6",
            'two-position: "within 30.0′" (printed in arcmin)',
            f'RMS {tp["rms_arcsec"]:.1f}" (σ {tp["sigma_arcsec"]:.1f}", deterministic '
            f'{tp["deterministic_arcsec"]:+.1f}")',
            '30′ = 1800" is far above any plausible value; read as 30" it is below the '
            f'two-position noise level (σ ≈ {tp["sigma_arcsec"]:.0f}") and below the '
            f'{bound:.0f}" bound. A misprint either way.',
        ],
        [
            "§3.1.5, fig. 6",
            'improved scheme: "within 45.0""',
            f'aid off: RMS {imp["off"]["rms_arcsec"]:.1f}" (deterministic '
            f'{imp["off"]["deterministic_arcsec"]:+.1f}", σ {imp["off"]["sigma_arcsec"]:.1f}"); '
            f'aid on: RMS {imp["heading"]["rms_arcsec"]:.1f}"',
            "With the rotation-axis asymmetry k′|θ̇| (7 ppm) the paper's own set carries a "
            f'deterministic {imp["off"]["deterministic_arcsec"]:+.0f}" (eq. 12 is wrong). 45" '
            "is reproducible only with the asymmetry absent or compensated: then a 10-run std "
            f'has a 90 % interval of {ci10(imp["heading"]["sigma_arcsec"])}, which holds 45". '
            f'It also equals the bound at 34°N ({bound_34:.1f}").',
        ],
        [
            "§3.1.1, fig. 2",
            'ideal IMU: within 1"',
            f'{fin("ideal"):+.1f}"',
            "Agrees.",
        ],
        [
            "§3.1.1, fig. 2",
            'constant drift 0.05 °/h: within 1"',
            f'aid off {fin("constant"):+.1f}", aid on {fin("constant", "heading"):+.1f}"',
            "The vertical gyro's drift is not modulated by rotation about the vertical: the "
            'heading lags by about ε_U·T/2 (theory §2.2). 1" needs ε_U observed (encoder aid) '
            "or absent.",
        ],
        [
            "§3.1.1, fig. 2",
            'time-varying drift "0.01 °/h": 10"',
            f'aid off {fin("ramp"):+.1f}", aid on {fin("ramp", "heading"):+.1f}"',
            "Read as a ramp to 0.01 °/h in 200 s (as §3.1.5). Reciprocating rotation leaks a "
            'ramp only through the first moment M1 (TV5); 10" needs a larger or faster drift.',
        ],
        [
            "§3.1.2, fig. 3",
            'symmetric scale factor: "oscillating within 10""',
            f'final {fin("scale"):+.1f}", max |err| over the second half '
            f'{cases["scale"]["off"]["max_abs_error_second_half_arcsec"]:.1f}"',
            "Agrees: k_z·θ̇ is bounded under reversal, peak 180°·k_z = "
            f'{math.pi * sens.gyro.scale_factor_ppm[2] * 1e-6 / u.ARCSEC:.1f}" (theory §4).',
        ],
        [
            "§3.1.2, fig. 3",
            'scale-factor asymmetry: 1"',
            f'aid off {fin("asymmetry"):+.1f}", aid on {fin("asymmetry", "heading"):+.1f}"',
            "Eq. 12 is wrong: the rotation-axis asymmetry never cancels, ⟨|θ̇|⟩·k′ = "
            f"{eq12['equivalent_vertical_drift_dph']:.3f} °/h of vertical drift. The encoder "
            "aid observes it.",
        ],
        [
            "§3.1.3, fig. 4",
            'misalignment 10": about 3"',
            f'heading {fin("misalignment"):+.1f}"; level (carrier pitch, roll) '
            f'{cases["misalignment"]["off"]["carrier_pitch_error_arcsec"]:+.1f}", '
            f'{cases["misalignment"]["off"]["carrier_roll_error_arcsec"]:+.1f}"',
            "Heading is barely touched; the turntable-rate misalignment shows up as a level "
            "error ≈ m (theory §3.6), which the paper does not plot.",
        ],
        [
            "§3.1.4, fig. 5",
            'ARW 0.0005 °/√h: about 10"',
            f'RMS {arw_mc["rms_arcsec"]:.1f}" over {arw_mc["runs"]} runs, σ '
            f'{arw_mc["sigma_arcsec"]:.1f}", bound {arw_mc["noise_bound_arcsec"]:.1f}"',
            '10" in 8 min is below the noise bound: it needs ARW ≤ '
            f"{arw_needed_10:.5f} °/√h, or T ≈ {t_for_10 / 60:.0f} min. As the mean of 10 runs "
            f'it would be consistent (σ/√10 = {arw_mc["sigma_arcsec"] / math.sqrt(10):.1f}").',
        ],
        [
            "§3.2, table 1",
            'pitch std 3.7"',
            f'{tt["std_arcsec"]["pitch"]:.1f}" ({demeaned["pitch"]:.1f}" '
            "with installation means removed)",
            "Set by the mounting and turntable-tilt spreads we assumed. The paper's column is "
            "zero-mean per installation and a once-per-revolution sinusoid: the turntable's "
            "level, not the alignment's (section d).",
        ],
        [
            "§3.2, table 1",
            'roll std 2.7"',
            f'{tt["std_arcsec"]["roll"]:.1f}" ({demeaned["roll"]:.1f}" '
            "with installation means removed)",
            "As pitch.",
        ],
        [
            "§3.2, table 1",
            'heading std 12.5"',
            f'{tt["std_arcsec"]["heading"]:.1f}" over 24 rows (expected '
            f'{tt["expected_heading_std_arcsec"]:.1f}")',
            f'Below the {tt["noise_bound_arcsec"]:.1f}" bound of the stated gyro: the real '
            f"gyros must have ARW ≲ {tt['arw_for_paper_heading_dpsh']:.5f} °/√h, or the "
            "statistic is not a 1σ scatter.",
        ],
        [
            "§2",
            "0.35 s from forward to reverse at 18 °/s",
            f"{accel_time:.4f} s to reach 18 °/s; {2 * accel_time:.3f} s for a full reversal",
            f"With J = 1.4043 kg·m², τ = 1.4 N·m: 0.35 s is the time to {rate_for_035:.1f} °/s "
            "(theory §3.1).",
        ],
        [
            "§2",
            "18 °/s, T_s = 1 s chosen as the compromise",
            f'at 18 °/s, 1 s: {e["grid"]["off"]["paper_point"]["combined_arcsec"]:.1f}" '
            f'(aid off), {e["grid"]["heading"]["paper_point"]["combined_arcsec"]:.1f}" (aid on); '
            f"optimum {e['grid']['off']['optimum']['rate_dps']:g} °/s, "
            f"{e['grid']['off']['optimum']['dwell_s']:g} s "
            f'({e["grid"]["off"]["optimum"]["combined_arcsec"]:.1f}") / '
            f"{e['grid']['heading']['optimum']['rate_dps']:g} °/s, "
            f"{e['grid']['heading']['optimum']['dwell_s']:g} s "
            f'({e["grid"]["heading"]["optimum"]["combined_arcsec"]:.1f}")',
            "Without the aid, fewer moves mean less asymmetry error, so slow rotation wins; "
            "with it, the white-noise σ is the floor at any rate above a few °/s (section e).",
        ]
        if "paper_point" in e["grid"]["off"]
        else [
            "§2",
            "18 °/s, T_s = 1 s chosen as the compromise",
            "–",
            "The sweep grid does not hold 18 °/s, 1 s.",
        ],
    ]
    summary: dict[str, Any] = {
        "closed_forms_arcsec": {
            "static_bias": static_bias,
            "static_ramp": static_ramp,
            "static_accel": static_accel,
            "noise_bound": bound,
            "noise_bound_34deg": bound_34,
        },
        "eps_east_for_120_arcsec_dph": eps_for_120,
        "arw_for_10_arcsec_dpsh": arw_needed_10,
        "duration_for_10_arcsec_s": t_for_10,
        "rate_for_0p35_s_dps": rate_for_035,
        "rows": [{"where": r[0], "paper": r[1], "ours": r[2], "reason": r[3]} for r in rows],
    }
    return Section(
        key="f",
        title="Paper vs rotalign",
        lead=(
            "Every number the paper reports beside ours, with the reason for each difference. "
            "The anchor is physics: the white-noise heading bound N/(Ω cos L √T) = "
            f'{bound:.1f}" for the stated ARW 0.001 °/√h at 39.9°N in 480 s; no alignment of '
            "that gyro can do better as a 1σ statistic."
        ),
        tables=[
            Table(
                "The paper's numbers and ours",
                ["where", "the paper", "rotalign", "reason"],
                rows,
                note=f"Monte Carlo values over {n_runs} runs per scheme (section c); single "
                "factors from section b; table 1 from section d.",
            )
        ],
        summary=summary,
    )
