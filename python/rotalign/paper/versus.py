"""Section f: each number the paper reports beside ours, with the reason for every difference.

Built only from the other sections' summaries (and closed forms of docs/theory.md §1.2, §1.3
and §4, evaluated here), so every "ours" value is one the report shows elsewhere.

API
---
run(ctx, sections) -> Section
with_verdicts(section, verdict_rows) -> None
    Add the verdict table's verdict to every row (the verdicts need section f first).
"""

from __future__ import annotations

import math
from typing import Any

from rotalign import units as u
from rotalign.align import Tuning
from rotalign.config import SensorSpec
from rotalign.paper.common import Context, Section, Table, paper_sensor, simulate_align
from rotalign.paper.modulation import scheme_spec

__all__ = ["ROW_CLAIMS", "run", "with_verdicts"]

#: The verdict-table claim each row of the comparison table belongs to, in row order.
ROW_CLAIMS = (
    "abstract",
    "fig6-static",
    "fig6-two-position",
    "fig6-improved",
    "concl-c-vs-b",
    "concl-two-position",
    "sec2-warmup",
    "fig2-ideal",
    "fig2-constant",
    "fig2-ramp",
    "fig3-scale",
    "fig3-asymmetry",
    "fig4",
    "fig5",
    "table1-std",
    "table1-std",
    "table1-std",
    "sec2-reversal",
    "sec2-rate",
)


def _tail(p: float) -> str:
    """Return the probability of the paper's value or further out on its side, for display."""
    t = min(p, 1.0 - p)
    return f"= {t:.2g}" if t >= 1e-4 else "< 1e-4"


def _static_filter_terms(ctx: Context) -> dict[str, float]:
    """Run static alignment with one deterministic term at a time through the filter (one pass).

    The decomposition of section a is the closed-form prediction (the modulation analysis);
    these are what a single noise-free filter run gives for each term alone.
    """
    cfg = ctx.config
    g = paper_sensor(cfg).gyro
    a = paper_sensor(cfg).accel
    terms: dict[str, dict[str, Any]] = {
        "gyro bias (constant)": {"gyro": {"bias_dph": list(g.bias_dph)}},
        "gyro ramp": {"gyro": {"ramp": g.ramp.model_dump() if g.ramp else None}},
        "accel bias": {"accel": {"bias_ug": list(a.bias_ug)}},
        "misalignment x Earth rate": {
            "gyro": {"misalignment_arcsec": g.misalignment_arcsec.model_dump()}
        },
    }
    out = {}
    spec = scheme_spec("static", cfg)
    for name, upd in terms.items():
        sens = SensorSpec.model_validate({"description": f"static, {name} only", **upd})
        r = simulate_align(cfg, spec, sens, encoder="off", tuning=Tuning.navigation_grade())
        out[name] = r.final_error_arcsec
    return out


def run(ctx: Context, sections: dict[str, Section]) -> Section:
    """Build section f from sections a-e."""
    cfg = ctx.config
    sens = paper_sensor(cfg)
    a, b, c, d, e = (sections[k].summary for k in "abcde")
    ea = e["analysis"]
    om_cl = u.OMEGA_IE * math.cos(math.radians(cfg.lat_deg))
    eps = sens.gyro.bias_dph[0] * u.DEG_PER_HOUR
    ramp = sens.gyro.ramp.delta_dph[0] * u.DEG_PER_HOUR if sens.gyro.ramp else 0.0
    accel_e = sens.accel.bias_ug[0] * u.MICRO_G
    g = u.STANDARD_GRAVITY
    # docs/theory.md §1.2: delta psi = -eps_E / (Omega cos L) + tan L * grad_E / g.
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
    lit = c["paper_literal"]["schemes"]
    slow = c["slow_drift"]["cases"]
    # Section a's static terms: the filter-weighted share of every term; they sum to the total.
    st_terms = a["schemes"]["static"]["terms"]

    def term(label_part: str) -> float:
        return float(
            sum(v["heading_arcsec"] or 0.0 for k, v in st_terms.items() if label_part in k)
        )

    decomposition = {
        "gyro bias (constant)": term("gyro bias (constant)"),
        "gyro ramp": term("gyro ramp"),
        "accel bias": term("accel bias"),
        "misalignment x Earth rate": term("misalignment (x Earth rate)"),
        "other terms": 0.0,
    }
    decomposition["other terms"] = a["schemes"]["static"]["heading_arcsec"] - sum(
        decomposition.values()
    )
    filter_terms = _static_filter_terms(ctx)
    tp_m = lit["two-position"]["arcmin_reading"]
    tp_on, imp_on = cs["two-position"]["heading"], imp["heading"]

    def readings(name: str) -> str:
        r = lit[name]
        return (
            f"as a 10-run std {r['as_std']} (P {_tail(r['p_std_below'])}); as a 10-run RMS "
            f"{r['as_rms']} (P {_tail(r['p_rms_below'])})"
        )

    a_ramp = {
        n: float(
            sum(
                v["heading_arcsec"] or 0.0
                for k, v in a["schemes"][n]["terms"].items()
                if "ramp" in k
            )
        )
        for n in ("typical", "improved")
    }
    warm = slow["warmup"]["heading_arcsec"]
    ramp_kf = slow["ramp"]["heading_arcsec"]
    p_one = b["arw_paper_10_arcsec"]["p_one_run_abs_below"]

    def fin(key: str, mode: str = "off") -> float:
        return float(cases[key][mode]["final_error_arcsec"])

    rows: list[list[str]] = [
        [
            "abstract, §4",
            '30" (1σ) heading in 8 min (experiment)',
            f'(c) with the aid: RMS {imp["heading"]["rms_arcsec"]:.1f}" over {n_runs} runs, '
            f'σ {imp["heading"]["sigma_arcsec"]:.1f}"; turntable std '
            f'{tt["std_arcsec"]["heading"]:.1f}"; bound {bound:.1f}" for ARW 0.001 °/√h',
            "The experiment's gyro ARW is not stated; 0.001 °/√h is the simulations' value, "
            'for which 30" would be below the white-noise bound. So 30" says the real gyros '
            "are better than the simulated ones, or the statistic differs. The paper reports "
            'three figures for its accuracy (30", 45", 12.5").',
        ],
        [
            "§3.1.5, fig. 6",
            'single-position: "within 120""',
            f"the paper's 10 runs: mean {lit['static']['mean_arcsec']:+.0f}\", std "
            f'{lit["static"]["std_arcsec"]:.0f}", RMS {lit["static"]["rms_arcsec"]:.0f}"; '
            f'deterministic (filter, all terms) {st["deterministic_arcsec"]:+.0f}"; closed-form '
            "prediction (section a's modulation analysis): "
            + " + ".join(f'{v:+.1f}" ({k})' for k, v in decomposition.items())
            + "; one filter run per term alone: "
            + ", ".join(f'{v:+.1f}" ({k})' for k, v in filter_terms.items()),
            f"{readings('static')}. Bias-limited: the closed form −ε_E/(Ω cos L) is "
            f'{static_bias:+.1f}" for 0.02 °/h east; the prediction adds the vertical lag '
            f'({decomposition["gyro bias (constant)"]:+.1f}"), the single-pass filter run gives '
            f"{filter_terms['gyro bias (constant)']:+.1f}\" for the drift alone. The ramp's held "
            f'value would give {static_ramp:+.1f}" but the filter weights its history '
            f'(prediction {decomposition["gyro ramp"]:+.1f}", filter run '
            f'{filter_terms["gyro ramp"]:+.1f}"), tan L·∇_E/g {static_accel:+.1f}" '
            f"(docs/theory.md §1.2). 120\" needs ε_E ≈ {eps_for_120:.4f} °/h.'",
        ],
        [
            "§3.1.5, fig. 6",
            'two-position: "within 30.0′" (printed in arcmin)',
            f"the paper's 10 runs: std {lit['two-position']['std_arcsec']:.1f}\", RMS "
            f'{lit["two-position"]["rms_arcsec"]:.1f}"; σ {tp["sigma_arcsec"]:.1f}", '
            f'deterministic {lit["two-position"]["mu_arcsec"]:+.1f}"',
            'An unknown misprint (the printed unit is arcmin); both readings: as 30′ = 1800": '
            f"as a 10-run std P {_tail(tp_m['p_std_below'])} ({tp_m['as_std']}), as an RMS P "
            f'{_tail(tp_m["p_rms_below"])} ({tp_m["as_rms"]}); as 30": '
            f"{readings('two-position')}.",
        ],
        [
            "§3.1.5, fig. 6",
            'improved scheme: "within 45.0""',
            f"the paper's 10 runs: std {lit['improved']['std_arcsec']:.1f}\", RMS "
            f'{lit["improved"]["rms_arcsec"]:.1f}"; deterministic '
            f'{lit["improved"]["mu_arcsec"]:+.1f}" ('
            f'{lit["improved"]["mu_without_axis_asymmetry_arcsec"]:+.1f}" without the '
            f'rotation-axis asymmetry), σ {lit["improved"]["sigma_arcsec"]:.1f}"',
            f"{readings('improved')}; as an RMS without the axis asymmetry "
            f"{lit['improved']['as_rms_without_axis_asymmetry']} (P "
            f'{_tail(lit["improved"]["p_rms_below_without_axis_asymmetry"])}). So "45" needs '
            'the asymmetry absent" holds only if 45" is an RMS; as a 10-run std it is '
            f"consistent with the asymmetry present. It also equals the bound at 34°N "
            f'({bound_34:.1f}").',
        ],
        [
            "§2, §3.1.5",
            "the improved scheme (c) is better than the typical (b) for time-varying drift",
            f'ramp term (section a): (b) {a_ramp["typical"]:+.1f}", (c) '
            f'{a_ramp["improved"]:+.1f}"; filter runs, horizontal ramp: (b) '
            f'{slow["ramp"]["heading_arcsec"]["typical"]:+.1f}", (c) '
            f'{slow["ramp"]["heading_arcsec"]["improved"]:+.1f}"; full set with the aid: (b) '
            f'{cs["typical"]["heading"]["deterministic_arcsec"]:+.1f}", (c) '
            f'{imp["heading"]["deterministic_arcsec"]:+.1f}"',
            "(c) leaks a ramp in quadrature through its first moment (≈ 2/ω · slope), (b) "
            "does not, so on slow drift (b) is if anything slightly better; every difference "
            f'is a few arcsec against σ {imp["heading"]["sigma_arcsec"]:.1f}" (the paired '
            "test of the runs is in the summary table).",
        ],
        [
            "§3.1.5, §4",
            "rotation beats single- and two-position alignment",
            f"rotalign's filter without the aid, RMS over {n_runs} runs: two-position "
            f'{tp["rms_arcsec"]:.0f}", (b) {cs["typical"]["off"]["rms_arcsec"]:.0f}", (c) '
            f'{imp["off"]["rms_arcsec"]:.0f}"; with the aid: two-position '
            f'{cs["two-position"]["heading"]["rms_arcsec"]:.0f}", (c) '
            f'{imp["heading"]["rms_arcsec"]:.0f}"',
            "Against two-position, without the aid, the rotation-axis asymmetry decides: with "
            "the paper's set and rotalign's filter (navigation-grade tuning) two-position's "
            f"RMS is {tp['rms_arcsec'] / imp['off']['rms_arcsec']:.2f} of (c)'s, because the "
            "rotation-axis asymmetry is not modulated; the paired tests and the second tuning "
            "are in the verdict table. With the encoder aid: σ "
            f'{imp_on["sigma_arcsec"]:.1f}" for (c) against {tp_on["sigma_arcsec"]:.1f}" for '
            "two-position (white noise only).",
        ],
        [
            "§2",
            "rotation copes with the warm-up drift of a FOG after turn-on",
            f'warm-up 0.01·e^(−t/300 s) °/h: static {warm["static"]:+.0f}", two-position '
            f'{warm["two-position"]:+.0f}", (b) {warm["typical"]:+.1f}", (c) '
            f'{warm["improved"]:+.1f}"; ramp: static {ramp_kf["static"]:+.0f}", two-position '
            f'{ramp_kf["two-position"]:+.1f}", (c) {ramp_kf["improved"]:+.1f}"',
            "A drift the filter does not model looks "
            "like a heading error to static and two-position alignment; rotation modulates it.",
        ],
        [
            "§3.1.1, fig. 2",
            'ideal IMU: within 1"',
            f'{fin("ideal"):+.1f}"',
            "No error term: only round-off and the coarse start.",
        ],
        [
            "§3.1.1, fig. 2",
            'constant drift 0.05 °/h: within 1"',
            f'aid off {fin("constant"):+.1f}", aid on {fin("constant", "heading"):+.1f}"',
            "The vertical gyro's drift is not modulated by rotation about the vertical: the "
            'heading lags by about ε_U·T/2 (docs/theory.md §2.2). 1" needs ε_U observed '
            "(encoder aid) or absent.",
        ],
        [
            "§3.1.1, fig. 2",
            'time-varying drift "0.01 °/h": 10"',
            f'aid off {fin("ramp"):+.1f}", aid on {fin("ramp", "heading"):+.1f}"',
            "Read as a ramp to 0.01 °/h in 200 s (as §3.1.5; an assumption). Reciprocating "
            'rotation leaks a ramp only through the first moment M1 (docs/theory.md §3.3); 10" '
            "needs a larger or faster drift.",
        ],
        [
            "§3.1.2, fig. 3",
            'symmetric scale factor: "oscillating within 10""',
            f'final {fin("scale"):+.1f}", max |err| over the second half '
            f'{cases["scale"]["off"]["max_abs_error_second_half_arcsec"]:.1f}"',
            "k_z·θ̇ is bounded under reversal, peak 180°·k_z = "
            f'{math.pi * sens.gyro.scale_factor_ppm[2] * 1e-6 / u.ARCSEC:.1f}" '
            "(docs/theory.md §4).",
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
            "error ≈ m (docs/theory.md §3.6), which the paper does not plot.",
        ],
        [
            "§3.1.4, fig. 5",
            'ARW 0.0005 °/√h: about 10" (one run shown)',
            f'RMS {arw_mc["rms_arcsec"]:.1f}" over {arw_mc["runs"]} runs, σ '
            f'{arw_mc["sigma_arcsec"]:.1f}", bound {arw_mc["noise_bound_arcsec"]:.1f}"',
            f'One run at |e| ≤ 10" has P = {p_one:.2f} (σ {arw_mc["sigma_arcsec"]:.1f}"): '
            'not below the bound, an unremarkable draw. As a 1σ accuracy 10" would need ARW '
            f"≤ {arw_needed_10:.5f} °/√h or T ≈ {t_for_10 / 60:.0f} min.",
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
            f"Below the {tt['noise_bound_arcsec']:.1f}\" bound of the simulations' ARW 0.001 "
            "°/√h; the experiment's ARW is not stated. 12.5\" as a 1σ scatter implies ARW ≲ "
            f"{tt['arw_for_paper_heading_dpsh']:.5f} °/√h "
            f"({tt['arw_for_paper_heading_interval_95_dpsh'][0]:.5f}–"
            f"{tt['arw_for_paper_heading_interval_95_dpsh'][1]:.5f} °/√h, 95 %). The printed std "
            f'is the plain std of its 24 rows ({tt["paper_std_recomputed_arcsec"][2]:.1f}"); a '
            "constant offset common to all rows would not enter it (section d).",
        ],
        [
            "§2",
            "0.35 s from forward to reverse at 18 °/s",
            f"{accel_time:.4f} s to reach 18 °/s; {2 * accel_time:.3f} s for a full reversal",
            f"With J = 1.4043 kg·m², τ = 1.4 N·m: 0.35 s is the time to {rate_for_035:.1f} °/s "
            "(docs/theory.md §3.1).",
        ],
        [
            "§2",
            "18 °/s, T_s = 1 s chosen as the compromise",
            f'Monte Carlo RMS at 18 °/s, 1 s: {ea["off"]["paper_point"]["rms_arcsec"]:.1f}" '
            f'(aid off), {ea["heading"]["paper_point"]["rms_arcsec"]:.1f}" (aid on); best '
            f"{ea['off']['optimum']['rate_dps']:g} °/s, {ea['off']['optimum']['dwell_s']:g} s "
            f'({ea["off"]["optimum"]["rms_arcsec"]:.1f}") / '
            f"{ea['heading']['optimum']['rate_dps']:g} °/s, "
            f"{ea['heading']['optimum']['dwell_s']:g} s "
            f'({ea["heading"]["optimum"]["rms_arcsec"]:.1f}")',
            "Without the aid, fewer moves mean less asymmetry error, so slower rotation or "
            "longer dwells do better; with it, the white-noise σ is the floor and most of the "
            "grid ties with its best (section e: paired tests on shared seeds).",
        ]
        if "paper_point" in ea["off"]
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
        "static_decomposition_arcsec": decomposition,
        "static_decomposition_is": "closed-form prediction (section a's modulation analysis)",
        "static_filter_run_per_term_arcsec": filter_terms,
        "rows": [{"where": r[0], "paper": r[1], "ours": r[2], "reason": r[3]} for r in rows],
    }
    return Section(
        key="f",
        title="Paper vs rotalign",
        lead=(
            "Every number the paper reports beside ours, with the reason for each difference "
            "and the verdict of the summary table. Each number of ours says what it is: a "
            "filter run (rotalign's 12-state filter, noise-free or Monte Carlo) or a "
            "closed-form prediction (section a's modulation analysis, or a formula of "
            "docs/theory.md); where both exist both are given. "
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


def with_verdicts(section: Section, verdict_rows: list[dict[str, Any]]) -> None:
    """Add a verdict column to the comparison table from the verdict table's rows."""
    by_id = {r["id"]: r["verdict"] for r in verdict_rows}
    t = section.tables[0]
    if len(t.rows) != len(ROW_CLAIMS):
        raise RuntimeError("section f: the comparison rows and ROW_CLAIMS disagree")
    section.tables[0] = Table(
        t.title,
        [*t.columns, "verdict (summary table)"],
        [[*row, by_id[k]] for row, k in zip(t.rows, ROW_CLAIMS, strict=True)],
        note=t.note,
    )
    for row, k in zip(section.summary["rows"], ROW_CLAIMS, strict=True):
        row["claim_id"], row["verdict"] = k, by_id[k]
