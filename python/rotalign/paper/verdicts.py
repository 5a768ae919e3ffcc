"""The executive summary: every claim of the paper, by its number, with a computed verdict.

Each row is built only from the sections' summaries, and each verdict follows from those
numbers by a rule the row states (``RULES``); no verdict is written in advance. Every number a
row prints is recorded in the row's ``values`` (and so in ``summary.json``). The filter (and
its tuning) or closed form each verdict rests on is named: where a filter is run it is
rotalign's 12-state filter — the paper describes none — and the verdicts on the paper's own
numbers run it without the encoder aid.

API
---
RULES
    rule key -> its statement.
verdict_rows(sections) -> list of dict
    One row per claim: ``id``, ``claim``, ``verdict``, ``evidence``, ``rule``, ``basis``,
    ``section``, ``values``.
verdict_table(sections) -> Table
    The same rows as the report's first table.
within(bound, ours), about(value, ours), by_tail(p_below), by_pair(paired) -> str
    The verdict rules themselves.
"""

from __future__ import annotations

from typing import Any

from rotalign.paper.common import Section, Table

__all__ = [
    "ALPHA_PAIRED",
    "ALPHA_TAIL",
    "RULES",
    "about",
    "by_pair",
    "by_tail",
    "verdict_rows",
    "verdict_table",
    "within",
]

#: One tail below this is "improbable" (5 % two-sided).
ALPHA_TAIL = 0.025
#: A paired comparison with a two-sided P below this is resolved.
ALPHA_PAIRED = 0.05
#: "About x" is reproduced within this factor either way.
ABOUT_FACTOR = 2.0

RULES = {
    "within": "reproduced when |ours| ≤ the paper's bound; otherwise not reproduced",
    "about": f"reproduced when |ours| is within a factor {ABOUT_FACTOR:g} of the paper's value; "
    "otherwise smaller or larger than claimed",
    "tail": f"consistent when the tail probability P ≥ {ALPHA_TAIL:g}; improbable below",
    "paired": f"supported (or reversed) when the paired two-sided P < {ALPHA_PAIRED:g} in the "
    "claimed (or the other) direction; not resolved otherwise",
    "exact": "right when the exact period average is zero (or matches the printed form) to "
    "round-off; otherwise wrong as printed",
    "count": "true when no printed row exceeds the bound; otherwise false as printed",
    "smaller": "supported when rotation's |error| is below both alternatives'",
    "settle": "supported when rotation's RMS settles (stays within the stated factor of its "
    "final value) before both alternatives'",
    "bound": "reachable with the simulated gyro when the value is at or above its white-noise "
    "bound; otherwise it needs a better gyro",
}

_FILTER = "rotalign's 12-state filter, navigation-grade tuning"
_OFF = f"{_FILTER}, no encoder aid"


def within(bound: float, ours: float) -> str:
    """Judge "within x": reproduced when |ours| <= bound."""
    return "reproduced" if abs(ours) <= bound else "not reproduced"


def about(value: float, ours: float) -> str:
    """Judge "about x": reproduced within a factor ``ABOUT_FACTOR`` either way."""
    if abs(ours) < value / ABOUT_FACTOR:
        return "smaller than claimed"
    if abs(ours) > value * ABOUT_FACTOR:
        return "larger than claimed"
    return "reproduced"


def by_tail(p_below: float) -> str:
    """Judge a statistic: consistent unless its own tail is below ``ALPHA_TAIL``."""
    return "consistent" if min(p_below, 1.0 - p_below) >= ALPHA_TAIL else "improbable"


def by_pair(paired: dict[str, Any]) -> str:
    """Judge "A beats B" on shared seeds (``ratio`` = RMS_A / RMS_B)."""
    if paired["p_two_sided"] >= ALPHA_PAIRED:
        return "not resolved"
    return "supported" if paired["ratio"] < 1.0 else "reversed"


class _Row:
    """One verdict row; ``v`` formats a number and records it in ``values``."""

    def __init__(self, ident: str, ref: str, section: str) -> None:
        self.ident, self.ref, self.section = ident, ref, section
        self.values: dict[str, Any] = {}

    def v(self, name: str, x: float, fmt: str) -> str:
        self.values[name] = x
        return format(x, fmt)

    def p(self, name: str, p_below: float) -> str:
        """Format a tail probability with its side: P(≤) lower tail, P(≥) upper tail."""
        side, t = ("≤", p_below) if p_below <= 0.5 else ("≥", 1.0 - p_below)
        self.values[name] = t
        if t < 1e-4:
            self.values["p_floor"] = 1e-4
            return f"P({side}) < 1e-4"
        return f"P({side}) = {t:.2g}"

    def pair(self, name: str, pr: dict[str, Any]) -> str:
        self.values[name] = {
            "ratio": pr["ratio"],
            "ratio_ci": pr["ratio_ci"],
            "p_two_sided": pr["p_two_sided"],
            "runs": pr["runs"],
        }
        p = pr["p_two_sided"]
        ptxt = f"P = {p:.2g}" if p >= 1e-4 else "P < 1e-4"
        if p < 1e-4:
            self.values["p_floor"] = 1e-4
        return (
            f"RMS ratio {pr['ratio']:.2f} [{pr['ratio_ci'][0]:.2f}, {pr['ratio_ci'][1]:.2f}], "
            f"paired {ptxt}"
        )

    def done(self, claim: str, verdict: str, evidence: str, rule: str, basis: str) -> dict:
        return {
            "id": self.ident,
            "ref": self.ref,
            "claim": claim,
            "verdict": verdict,
            "evidence": evidence,
            "rule": RULES[rule],
            "rule_key": rule,
            "basis": basis,
            "section": self.section,
            "values": self.values,
        }


def _equations(a: dict[str, Any]) -> list[dict[str, Any]]:
    eq = a["equations"]
    out = []
    # eq. 2: the constant drift's horizontal period mean, and what a 480 s window leaves.
    window = a["window_s"]
    r = _Row("eq2", "eq. 2", "a")
    r.values["window_s"] = window
    pm = max(abs(x) for x in eq["eq2"]["period_mean_b_dph"][:2])
    res = a["window_residual_480s"]
    terms = {
        n: float(
            sum(
                (v["heading_arcsec"] or 0.0)
                for k, v in a["schemes"][n]["terms"].items()
                if k.startswith("gyro bias (constant)")
            )
        )
        for n in ("continuous", "typical", "improved")
    }
    spread = max(terms.values()) - min(terms.values())
    res_ratio = max(res[n] for n in terms) / max(min(res[n] for n in terms), 1e-300)
    reaches = spread > 0.1 * max(abs(x) for x in terms.values())
    out.append(
        r.done(
            "eq. 2: a constant drift averages out over whole rotation periods",
            ("right over whole periods" if pm < 1e-12 else "wrong as printed")
            + (
                "; the window's residual shows in the heading"
                if reaches
                else f"; the {window:g} s window's residual does not show in the filter's heading"
            ),
            f"period mean {r.v('period_mean_dph', pm, '.1g')} °/h; {window:g} s window residual "
            f"(a) {r.v('res_a', res['continuous'], '.2g')}, (b) "
            f"{r.v('res_b', res['typical'], '.2g')}, (c) {r.v('res_c', res['improved'], '.2g')} "
            f"(ratio {r.v('res_ratio', res_ratio, '.0f')}), yet the constant drift's heading "
            f'term is {r.v("term_a", terms["continuous"], "+.2f")}", '
            f'{r.v("term_b", terms["typical"], "+.2f")}", '
            f"{r.v('term_c', terms['improved'], '+.2f')}\": the vertical gyro's lag, not the "
            "window",
            "exact",
            "closed form (period averages); heading terms from the filter's covariance model",
        )
    )
    r = _Row("eq5", "eq. 5", "a")
    e5 = eq["eq5"]
    num, closed = e5["numeric_mean_b_dph"], e5["closed_form_mean_b_dph"]
    agree = max(abs(x - y) for x, y in zip(num, closed, strict=True)) <= 1e-6 * max(
        abs(x) for x in num
    )
    printed = e5["paper_printed_values"]
    out.append(
        r.done(
            "eq. 5: a time-varying drift becomes a constant after modulation",
            ("wrong as printed; the corrected form holds" if agree else "not settled"),
            f"exact period average of the test drift [{r.v('num_x', num[0], '.4g')}, "
            f"{r.v('num_y', num[1], '.4g')}] °/h equals the corrected form "
            f"[{r.v('cf_x', closed[0], '.4g')}, {r.v('cf_y', closed[1], '.4g')}]; the printed "
            f"c₂T evaluates to {r.v('c2T', printed['c2_T_dph_per_s'], '.3g')} °/h per s (a "
            "rate of change, the wrong dimension)",
            "exact",
            "closed form (period averages)",
        )
    )
    r = _Row("eq9", "eq. 9", "a")
    r.values["window_s"] = window
    h9 = eq["eq9"]["rotation_axis_heading_arcsec"]
    out.append(
        r.done(
            "eq. 9: a symmetric scale factor is cancelled by reversal",
            within(10.0, h9["improved"]).replace("reproduced", "right for reversal")
            + ("; continuous rotation accumulates it" if abs(h9["continuous"]) > 10.0 else ""),
            f'rotation-axis k·θ̇ after {window:g} s: (c) {r.v("h_c", h9["improved"], "+.1f")}", (b) '
            f'{r.v("h_b", h9["typical"], "+.1f")}", continuous '
            f"{r.v('h_cont', h9['continuous'], '+.0f')}\" (bound: the paper's fig. 3, "
            f'{r.v("paper", 10.0, "g")}")',
            "within",
            "closed form (the angle error k·θ at the window's end)",
        )
    )
    r = _Row("eq12", "eq. 12", "a, b")
    e12 = eq["eq12"]
    out.append(
        r.done(
            "eq. 12: the gyro scale-factor asymmetry is cancelled by rotation",
            "wrong" if e12["equivalent_vertical_drift_dph"] > 1e-6 else "right",
            f"the rotation-axis gyro's k′|θ̇| averages to "
            f"{r.v('drift_dph', e12['equivalent_vertical_drift_dph'], '.3f')} °/h of vertical "
            f'drift: {r.v("heading_c", e12["heading_arcsec"]["improved"], "+.0f")}" of heading '
            "for (c)",
            "exact",
            "closed form; the heading from the filter's covariance model",
        )
    )
    r = _Row("eq15", "eq. 15", "a")
    b = eq["eq15"]["earth_rate_block"]
    ok = (
        abs(b["upper_arcsec"] - b["paper_arcsec"]) < 0.01
        and abs(b["lower_arcsec"] - b["paper_arcsec"]) < 0.01
    )
    out.append(
        r.done(
            "eq. 15: gyro misalignment leaves a T_s/T term",
            "right" if ok else "the term exists, but the printed entries are wrong",
            "for δ = "
            f'{r.v("d1", b["delta_1_arcsec"], "g")}"/{r.v("d2", b["delta_2_arcsec"], "g")}" '
            f'the exact entries are {r.v("upper", b["upper_arcsec"], "+.2f")}" and '
            f'{r.v("lower", b["lower_arcsec"], "+.2f")}", the printed form gives '
            f'{r.v("printed", b["paper_arcsec"], ".2f")}" on both',
            "exact",
            "closed form (period averages)",
        )
    )
    r = _Row("eq22", "eq. 22", "a")
    e22 = eq["eq22"]
    c22 = e22["schemes"]["improved"]
    dev = abs(c22["effective_arw_x_dpsh"] / e22["isotropic_dpsh"] - 1.0)
    out.append(
        r.done(
            "eq. 22: rotation averages the horizontal random walks",
            ("right" if dev <= 0.05 else "only approximate")
            + " (the printed form carries σ_y where the other horizontal axis belongs)",
            f"(c): effective ARW {r.v('eff_x', c22['effective_arw_x_dpsh'], '.6f')} / "
            f"{r.v('eff_y', c22['effective_arw_y_dpsh'], '.6f')} °/√h against the isotropic "
            f"{r.v('iso', e22['isotropic_dpsh'], '.6f')} °/√h, "
            f"{r.v('dev_pct', 100 * dev, '.1f')} % "
            f"apart (rule: right within {r.v('tol_pct', 5.0, 'g')} %)",
            "exact",
            "closed form (the schedule's ⟨cos 2θ⟩)",
        )
    )
    return out


def _single_factors(b: dict[str, Any], window: float) -> list[dict[str, Any]]:
    cases = b["cases"]
    out = []

    def fin(key: str) -> float:
        return float(cases[key]["off"]["final_error_arcsec"])

    for ident, ref, key, claim, value, kind in (
        ("fig2-ideal", "fig. 2", "ideal", 'ideal IMU: "within 1.0″"', 1.0, "within"),
        (
            "fig2-constant",
            "fig. 2",
            "constant",
            'constant drift: "still within 1.0″"',
            1.0,
            "within",
        ),
        ("fig2-ramp", "fig. 2", "ramp", 'time-varying drift: "10.0″"', 10.0, "about"),
        (
            "fig3-asymmetry",
            "fig. 3",
            "asymmetry",
            'scale-factor asymmetry: "still 1.0″"',
            1.0,
            "within",
        ),
        ("fig4", "fig. 4", "misalignment", 'misalignment: "about 3″"', 3.0, "about"),
    ):
        r = _Row(ident, ref, "b")
        ours = fin(key)
        r.values["paper"] = value
        r.values["window_s"] = window
        verdict = within(value, ours) if kind == "within" else about(value, ours)
        out.append(
            r.done(
                f"{ref}, {claim}",
                verdict,
                f'final heading error {r.v("ours", ours, "+.1f")}" (noise-free run, {window:g} s)',
                kind,
                _OFF + ", noise-free",
            )
        )
    r = _Row("fig3-scale", "fig. 3", "b")
    peak = float(cases["scale"]["off"]["max_abs_error_second_half_arcsec"])
    r.values["paper"] = 10.0
    out.append(
        r.done(
            'fig. 3, symmetric scale factor: "oscillating within 10.0″"',
            within(10.0, peak),
            f'max |error| over the second half {r.v("peak", peak, ".1f")}", final '
            f'{r.v("final", fin("scale"), "+.1f")}"',
            "within",
            _OFF + ", noise-free",
        )
    )
    r = _Row("fig5", "fig. 5", "b")
    mc = b["arw_monte_carlo"]["off"]
    p_in = float(b["arw_paper_10_arcsec"]["p_one_run_abs_below"])
    r.values["paper"] = 10.0
    # One run "about 10"": neither improbably small (P(|e| <= 10")) nor large (P(|e| >= 10")).
    verdict = "an ordinary draw" if min(p_in, 1.0 - p_in) >= ALPHA_TAIL else "an unusual draw"
    out.append(
        r.done(
            'fig. 5, random walk 0.0005 °/√h: "about 10.0″" (one run shown)',
            verdict + ", not an accuracy below the bound",
            f'for one run with σ {r.v("sigma", mc["sigma_arcsec"], ".1f")}": '
            f'P(|e| ≤ 10") = {r.v("p_in", p_in, ".2f")} and P(|e| ≥ 10") = '
            f"{r.v('p_out', 1.0 - p_in, '.2f')} (a two-sided band, not a tail); bound "
            f'{r.v("bound", mc["noise_bound_arcsec"], ".1f")}"',
            "tail",
            _OFF + f", {r.v('runs', mc['runs'], 'd')} runs",
        )
    )
    return out


def _fig6(c: dict[str, Any]) -> list[dict[str, Any]]:
    lit = c["paper_literal"]["schemes"]
    n = c["paper_literal"]["runs"]
    out = []
    r = _Row("fig6-static", "fig. 6", "c, f")
    s = lit["static"]
    r.values["paper"] = s["paper_arcsec"]
    r.values["runs"] = n
    r.values["dof"] = n - 1
    r.values["limit_pct"] = 97.5
    out.append(
        r.done(
            'fig. 6, single-position: "within 120″"',
            f"as a std: {by_tail(s['p_std_below'])}; as an RMS: {by_tail(s['p_rms_below'])}",
            f'deterministic {r.v("mu", s["mu_arcsec"], "+.0f")}" (bias-limited); our '
            f'{r.v("runs_n", n, "d")} runs scatter by {r.v("std", s["std_arcsec"], ".1f")}". As a '
            f"std ({s['std_test']}): {r.p('p_std', s['p_std_below'])}; as an RMS "
            f'({s["rms_test"]}, σ {r.v("sigma_rms", s["sigma_for_rms_arcsec"], ".0f")}"): '
            f"{r.p('p_rms', s['p_rms_below'])}",
            "tail",
            _OFF + ", the paper's fixed biases",
        )
    )
    r = _Row("fig6-two-position", "fig. 6", "c, f")
    s = lit["two-position"]
    m = s["arcmin_reading"]
    r.values["paper"] = s["paper_arcsec"]
    fits = [
        label
        for label, a, b in (
            ("30″", s["p_std_below"], s["p_rms_below"]),
            ("30′", m["p_std_below"], m["p_rms_below"]),
        )
        if by_tail(a) == "consistent" or by_tail(b) == "consistent"
    ]
    ranks_above = s["paper_arcsec"] < lit["improved"]["paper_arcsec"]
    verdict = (
        "an unknown misprint: neither reading fits"
        if not fits
        else "an unknown misprint; only the reading " + " or ".join(fits) + " fits"
    )
    out.append(
        r.done(
            'fig. 6, two-position: "within 30.0′" (printed in arcmin)',
            verdict,
            f'σ {r.v("sigma", s["sigma_arcsec"], ".1f")}". Read as 30′ = '
            f'{r.v("arcmin", m["paper_arcsec"], "g")}": std {r.p("p_std_m", m["p_std_below"])}, '
            f'RMS {r.p("p_rms_m", m["p_rms_below"])}. Read as 30": std '
            f"{r.p('p_std', s['p_std_below'])}, RMS {r.p('p_rms', s['p_rms_below'])}"
            + (
                f", and it would rank two-position above (c)'s "
                f"{r.v('paper_c', lit['improved']['paper_arcsec'], 'g')}\", against the paper's "
                "own conclusion"
                if ranks_above
                else ""
            ),
            "tail",
            _OFF + ", the paper's fixed biases",
        )
    )
    r = _Row("fig6-improved", "fig. 6", "c, f")
    s = lit["improved"]
    r.values["paper"] = s["paper_arcsec"]
    v_std, v_rms = by_tail(s["p_std_below"]), by_tail(s["p_rms_below"])
    v_rms0 = by_tail(s["p_rms_below_without_axis_asymmetry"])
    verdict = (
        f"{v_std} either way"
        if v_std == v_rms
        else f"depends on the statistic: as a std {v_std}, as an RMS {v_rms}"
    )
    out.append(
        r.done(
            'fig. 6, improved scheme: "within 45.0″"',
            verdict,
            f'μ {r.v("mu", s["mu_arcsec"], "+.1f")}" with the rotation-axis asymmetry, '
            f'{r.v("mu0", s["mu_without_axis_asymmetry_arcsec"], "+.1f")}" without; σ '
            f'{r.v("sigma", s["sigma_arcsec"], ".1f")}". As a std: '
            f"{r.p('p_std', s['p_std_below'])}; as an RMS: {r.p('p_rms', s['p_rms_below'])} with "
            f"the asymmetry, {r.p('p_rms0', s['p_rms_below_without_axis_asymmetry'])} without "
            f"it ({v_rms0})",
            "tail",
            _OFF + ", the paper's fixed biases",
        )
    )
    return out


def _conclusions(c: dict[str, Any], e: dict[str, Any]) -> list[dict[str, Any]]:
    out = []
    cs, pr = c["schemes"], c["paired"]
    ts = c["tuning_sensitivity"]
    r = _Row("concl-two-position", "§3.1.5, §4", "c")
    v_nav = by_pair(pr["improved_vs_two-position_off"])
    v_sens = by_pair(ts["improved_vs_two_position"])
    v_aid = by_pair(pr["improved_vs_two-position_heading"])
    verdict = (
        f"{v_nav} with either tuning"
        if v_sens == v_nav
        else f"{v_nav} with the navigation-grade tuning, {v_sens} with the sensor-derived one"
    ) + f"; {v_aid} with the encoder aid"
    out.append(
        r.done(
            "rotation (c) beats two-position alignment",
            verdict,
            f"no aid, navigation-grade: (c) over two-position "
            f"{r.pair('nav', pr['improved_vs_two-position_off'])} (RMS "
            f'{r.v("rms_c", cs["improved"]["off"]["rms_arcsec"], ".1f")}" against '
            f'{r.v("rms_tp", cs["two-position"]["off"]["rms_arcsec"], ".1f")}"); sensor-derived '
            f"tuning: {r.pair('sens', ts['improved_vs_two_position'])} (σ of (c) "
            f'{r.v("sigma_c_sens", ts["schemes"]["improved"]["sigma_arcsec"], ".1f")}", RMS '
            f'{r.v("rms_c_sens", ts["schemes"]["improved"]["rms_arcsec"], ".1f")}"); with the '
            f"aid: {r.pair('aid', pr['improved_vs_two-position_heading'])}",
            "paired",
            f"{_FILTER} and the sensor-derived tuning, "
            f"{r.v('runs', cs['improved']['off']['runs'], 'd')} "
            "runs on shared seeds",
        )
    )
    r = _Row("concl-static", "§3.1.5, §4", "c")
    out.append(
        r.done(
            "rotation (c) beats single-position alignment",
            by_pair(pr["improved_vs_static_off"]),
            f"no aid: (c) over static {r.pair('nav', pr['improved_vs_static_off'])}",
            "paired",
            _OFF + ", shared seeds",
        )
    )
    r = _Row("concl-c-vs-b", "§2, §3.1.5", "a, c")
    out.append(
        r.done(
            "the improved scheme (c) is better than the typical (b)",
            f"{by_pair(pr['improved_vs_typical_off'])} without the aid, "
            f"{by_pair(pr['improved_vs_typical_heading'])} with it",
            f"(c) over (b): no aid {r.pair('off', pr['improved_vs_typical_off'])}; with the aid "
            f"{r.pair('aid', pr['improved_vs_typical_heading'])}",
            "paired",
            f"{_FILTER}, shared seeds",
        )
    )
    r = _Row("concl-convergence", "§4", "c")
    cv = c["convergence"]
    rot = cv["improved"]["settle_s"]
    others = {k: cv[k]["settle_s"] for k in ("static", "two-position")}
    faster = rot is not None and all(o is None or rot < o for o in others.values())

    def t(x: float | None, name: str) -> str:
        if x is None:
            return "never"
        return f"{r.v(name, x, '.0f')} s"

    out.append(
        r.done(
            "rotation converges faster than single- and two-position alignment (conclusion)",
            "supported" if faster else "not supported: static settles sooner, at its bias limit",
            f"the RMS settles within {r.v('within', cv['rule_within'], 'g')}× of its final value "
            f"at: (c) {t(rot, 'settle_c')}, static {t(others['static'], 'settle_static')}, "
            f"two-position {t(others['two-position'], 'settle_tp')} (final RMS "
            f'{r.v("final_c", cv["improved"]["final_rms_arcsec"], ".0f")}", '
            f'{r.v("final_static", cv["static"]["final_rms_arcsec"], ".0f")}", '
            f'{r.v("final_tp", cv["two-position"]["final_rms_arcsec"], ".0f")}")',
            "settle",
            _OFF,
        )
    )
    r = _Row("sec2-warmup", "§2", "c")
    w = c["slow_drift"]["cases"]["warmup"]["heading_arcsec"]
    best = abs(w["improved"]) < min(abs(w["static"]), abs(w["two-position"]))
    out.append(
        r.done(
            "rotation copes with the warm-up drift of a FOG after turn-on",
            "supported" if best else "not supported",
            f'warm-up 0.01·e^(−t/300 s) °/h: (c) {r.v("c", w["improved"], "+.1f")}", (b) '
            f'{r.v("b", w["typical"], "+.1f")}", two-position '
            f'{r.v("tp", w["two-position"], "+.1f")}", static {r.v("st", w["static"], "+.1f")}"',
            "smaller",
            _OFF + ", noise-free",
        )
    )
    an = e["analysis"]["off"]
    r = _Row("sec2-rate", "§2", "e")
    r.values["paper_point"] = [18.0, 1.0]
    pv = an.get("paper_vs_optimum")
    o = an["optimum"]
    if "paper_point" not in an:
        verdict, evidence = "not tested", "the grid does not hold 18 °/s, 1 s"
    elif pv is None:
        verdict = "supported: it is the grid's best point"
        evidence = f'RMS {r.v("rms", o["rms_arcsec"], ".1f")}"'
    else:
        verdict = (
            "not resolved: it cannot be told from the grid's best"
            if pv["p_two_sided"] >= ALPHA_PAIRED
            else "not supported: the grid's best beats it"
        )
        evidence = (
            f'18 °/s, 1 s: RMS {r.v("rms_paper", an["paper_point"]["rms_arcsec"], ".1f")}"; best '
            f"{r.v('best_rate', o['rate_dps'], 'g')} °/s, "
            f"{r.v('best_dwell', o['dwell_s'], 'g')} s: "
            f'{r.v("rms_best", o["rms_arcsec"], ".1f")}"; {r.pair("paper_vs_best", pv)}'
        )
    if an["edge_side"]:
        evidence += "; the best sits on the grid's edge (" + ", ".join(an["edge_side"]) + ")"
    out.append(
        r.done(
            "18 °/s with T_s = 1 s is the compromise rate",
            verdict,
            evidence,
            "paired",
            f"{_OFF}, {r.v('runs', e['runs_per_point'], 'd')} runs per grid point on shared seeds",
        )
    )
    return out


def verdict_rows(sections: dict[str, Section]) -> list[dict[str, Any]]:
    """Return the verdict rows, one per claim of the paper, in the paper's order."""
    a, b, c, d, e, f = (sections[k].summary for k in "abcdef")
    sched = a["schemes"]["improved"]["schedule"]
    rows: list[dict[str, Any]] = []
    r = _Row("abstract", "abstract, §4", "d, f")
    bound = c["schemes"]["improved"]["off"]["noise_bound_arcsec"]
    arw = c["arw_eff_dpsh"]
    r.values["paper"] = 30.0
    r.values["window_min"] = 8
    rows.append(
        r.done(
            'abstract: "30″ (1σ) heading in 8 min" (experiment)',
            "reachable with the simulated gyro"
            if 30.0 >= bound
            else "needs a better gyro than the simulated one (the experiment's is not stated)",
            f"white-noise bound of the simulated gyro (ARW {r.v('arw', arw, 'g')} °/√h) "
            f'{r.v("bound", bound, ".1f")}"; 30″ needs ARW ≤ '
            f"{r.v('arw_needed', arw * 30.0 / bound, '.5f')} °/√h",
            "bound",
            "closed form N/(Ω cos L √T)",
        )
    )
    rows += _equations(a)
    rows += _single_factors(b, a["window_s"])
    rows += _fig6(c)
    # Table 1.
    r = _Row("table1-std", "table 1", "d")
    r.values["paper"] = list(d["paper_std_arcsec"])
    r.values["paper_rows"] = d["paper_rows"]
    r.values["confidence_pct"] = 95
    iv = d["arw_for_paper_heading_interval_95_dpsh"]
    sv = d["paper_heading_sigma_interval_95_arcsec"]
    rows.append(
        r.done(
            "table 1: heading std 12.5″ over 24 positions (pitch 3.7″, roll 2.7″)",
            "needs a better gyro than the simulated one"
            if sv[1] < d["noise_bound_arcsec"]
            else "reachable with the simulated gyro",
            f'σ behind the 12.5″: {r.v("s_lo", sv[0], ".1f")}–{r.v("s_hi", sv[1], ".1f")}" (95 %) '
            f'against the bound {r.v("bound", d["noise_bound_arcsec"], ".1f")}"; implied ARW '
            f"{r.v('arw', d['arw_for_paper_heading_dpsh'], '.5f')} °/√h "
            f"({r.v('arw_lo', iv[0], '.5f')}–{r.v('arw_hi', iv[1], '.5f')}, 95 %). Our 24 "
            f'rows: std {r.v("std_off", d["aid_off"]["heading_std_arcsec"], ".1f")}" without '
            f'the aid, {r.v("std_on", d["std_arcsec"]["heading"], ".1f")}" with it; the '
            "printed std is the plain std of its rows "
            f'({r.v("recomp", d["paper_std_recomputed_arcsec"][2], ".1f")}"; '
            "with installation means removed "
            + r.v("demeaned", d["paper_std_installation_means_removed_arcsec"]["heading"], ".1f")
            + '")',
            "bound",
            f"{_OFF} (and with the aid); closed form for the bound",
        )
    )
    r = _Row("table1-15", "table 1", "d")
    rows.append(
        r.done(
            'table 1: "alignment better than 15″" over the three installations',
            "false as printed" if d["paper_rows_over_bound"] else "true",
            f"{r.v('over', d['paper_rows_over_bound'], 'd')} of the "
            f"{r.v('rows', d['paper_rows'], 'd')} printed headings exceed "
            f'{r.v("paper", d["paper_bound_arcsec"], "g")}", the largest '
            f'{r.v("largest", d["paper_largest_abs_heading_arcsec"], ".1f")}"; ours: '
            f"{r.v('ours_off', d['aid_off']['rows_over_bound'], 'd')} without the aid, "
            f"{r.v('ours_on', d['rows_over_bound'], 'd')} with it",
            "count",
            f"the paper's printed rows; ours from {_OFF}",
        )
    )
    r = _Row("sec2-reversal", "§2", "f")
    t_acc = sched["accel_time_s"]
    rev = 2.0 * t_acc
    if abs(rev - 0.35) <= 0.05 * 0.35:
        verdict = "follows from J and τ"
    elif abs(t_acc - 0.35) <= 0.05 * 0.35:
        verdict = "it is the time from rest to the rate, not a reversal"
    else:
        verdict = "does not follow from J and τ"
    r.values["paper"] = 0.35
    r.values["rate_dps"] = sched["rate_dps"]
    rows.append(
        r.done(
            '§2: "0.35 s" from forward to reverse at 18 °/s',
            verdict,
            f"J, τ give {r.v('t_acc', t_acc, '.3f')} s from rest to 18 °/s and "
            f"{r.v('t_rev', rev, '.3f')} s for a reversal; 0.35 s reaches "
            f"{r.v('rate_035', f['rate_for_0p35_s_dps'], '.1f')} °/s (rule: follows within "
            f"{r.v('tol_pct', 5.0, 'g')} %)",
            "exact",
            "closed form (constant torque)",
        )
    )
    rows += _conclusions(c, e)
    return rows


def verdict_table(sections: dict[str, Section]) -> Table:
    """Return the executive summary table."""
    rows = [
        [r["ref"], r["claim"], r["verdict"], r["evidence"], r["basis"], r["section"]]
        for r in verdict_rows(sections)
    ]
    return Table(
        "Every claim of the paper and our verdict",
        ["where", "the paper says", "verdict", "what settles it", "filter / basis", "section"],
        rows,
        note="Rules (each verdict follows from the numbers by one of them): "
        + "; ".join(f"{k}: {v}" for k, v in RULES.items())
        + ". P(≤) is the lower tail (a statistic at or below the paper's value), P(≥) the "
        "upper; fig. 5's is a two-sided band for one run. 'Navigation-grade' is rotalign's "
        "default tuning for this sensor class (ARW 0.001 °/√h, VRW 10 µg/√Hz); the "
        "'sensor-derived' tuning is Tuning.from_sensor of the paper's set (the sweep study's).",
    )
