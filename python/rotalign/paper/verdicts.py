"""The executive summary: every claim of the paper with its verdict, in one table.

Built only from the sections' summaries, so each settling number is one the report shows (and
derives) in the section named in the last column.

API
---
verdict_table(sections) -> Table
    One row per claim: the claim, the verdict, the number that settles it, the section.
verdict_rows(sections) -> list of dict
    The same rows for ``summary.json``.
"""

from __future__ import annotations

from rotalign.paper.common import Section, Table

__all__ = ["verdict_rows", "verdict_table"]


def _p(x: float) -> str:
    t = min(x, 1.0 - x)
    return f"= {t:.2g}" if t >= 1e-4 else "< 1e-4"


def verdict_rows(sections: dict[str, Section]) -> list[dict[str, str]]:
    """Return the verdict rows (claim, verdict, evidence, section)."""
    a, b, c, d, e, f = (sections[k].summary for k in "abcdef")
    eq = a["equations"]
    e15 = eq["eq15"]["earth_rate_block"]
    cs = c["schemes"]
    lit = c["paper_literal"]["schemes"]
    slow = c["slow_drift"]["cases"]
    imp, typ, tp = cs["improved"], cs["typical"], cs["two-position"]
    arw10 = b["arw_paper_10_arcsec"]["p_one_run_abs_below"]
    flat = e["flatness"]
    bound = imp["off"]["noise_bound_arcsec"]
    sched = a["schemes"]["improved"]["schedule"]

    def row(claim: str, verdict: str, evidence: str, where: str) -> dict[str, str]:
        return {"claim": claim, "verdict": verdict, "evidence": evidence, "section": where}

    li, lt, ls = lit["improved"], lit["two-position"], lit["static"]
    return [
        row(
            "eq. 12: gyro scale-factor asymmetry is cancelled by rotation",
            "wrong (the consequential error)",
            f"the rotation-axis gyro's k′|θ̇| never cancels: "
            f"{eq['eq12']['equivalent_vertical_drift_dph']:.3f} °/h of vertical drift, "
            f'{eq["eq12"]["heading_arcsec"]["improved"]:+.0f}" of heading for (c)',
            "a, b",
        ),
        row(
            'fig. 6: improved scheme "within 45""',
            "depends on the statistic",
            f"as a 10-run std: {li['as_std']} with the asymmetry present (P "
            f"{_p(li['p_std_below'])}); as a 10-run RMS: {li['as_rms']} with it, "
            f"{li['as_rms_without_axis_asymmetry']} without it (P "
            f"{_p(li['p_rms_below_without_axis_asymmetry'])})",
            "c, f",
        ),
        row(
            'fig. 6: two-position "within 30.0′" (read as 30")',
            "improbable either way",
            f'σ {lt["sigma_arcsec"]:.0f}": as a 10-run std P {_p(lt["p_std_below"])}, as a '
            f"10-run RMS P {_p(lt['p_rms_below'])}",
            "c, f",
        ),
        row(
            'fig. 6: single-position "within 120""',
            "improbable either way",
            f'deterministic {ls["mu_arcsec"]:+.0f}" (bias-limited), scatter '
            f'{ls["sigma_arcsec"]:.0f}": std P {_p(ls["p_std_below"])}, RMS P '
            f"{_p(ls['p_rms_below'])}",
            "c, f",
        ),
        row(
            "rotation beats two-position alignment",
            "reversed with the paper's filter; true with the encoder aid or slow drifts",
            f'no aid: two-position RMS {tp["off"]["rms_arcsec"]:.0f}" against (b) '
            f'{typ["off"]["rms_arcsec"]:.0f}", (c) {imp["off"]["rms_arcsec"]:.0f}"; warm-up: '
            f'two-position {slow["warmup"]["heading_arcsec"]["two-position"]:+.0f}", (c) '
            f'{slow["warmup"]["heading_arcsec"]["improved"]:+.1f}"; ramp: two-position '
            f'{slow["ramp"]["heading_arcsec"]["two-position"]:+.0f}", (c) '
            f'{slow["ramp"]["heading_arcsec"]["improved"]:+.1f}"',
            "c",
        ),
        row(
            "the improved scheme (c) is better than the typical (b)",
            "not supported",
            "same σ; (c) leaks a ramp in quadrature, (b) does not; with the aid the "
            f'deterministic parts are (b) {typ["heading"]["deterministic_arcsec"]:+.1f}", (c) '
            f'{imp["heading"]["deterministic_arcsec"]:+.1f}"',
            "a, c",
        ),
        row(
            'fig. 5: ARW 0.0005 °/√h gives "about 10"" (one run)',
            "an ordinary draw, not below the bound",
            f'P(|e| ≤ 10") = {arw10:.2f} for one run with σ '
            f'{b["arw_monte_carlo"]["off"]["sigma_arcsec"]:.1f}"',
            "b",
        ),
        row(
            "eq. 15: misalignment leaves a T_s/T term",
            "the term exists; sum and difference swapped, one sign too many",
            f'⟨cos 2θ⟩ = {e15["mean_cos2"]:.3f}; for δ = {e15["delta_1_arcsec"]:g}"/'
            f'{e15["delta_2_arcsec"]:g}" the entries are {e15["upper_arcsec"]:+.2f}" and '
            f'{e15["lower_arcsec"]:+.2f}", the paper\'s {e15["paper_arcsec"]:.2f}" on both',
            "a",
        ),
        row(
            "eq. 5: time-varying drift becomes a constant",
            "incomplete; c₂T has the wrong dimension",
            "the residual is the drift change over one radian of rotation; a₂T/ρ̇ is a rate (°/h)",
            "a",
        ),
        row(
            "eqs. 2, 9, 22: constant drift, symmetric scale factor, random walk",
            "right over whole periods (eq. 22 mislabels σ_y for σ_z)",
            "480 s is "
            f"{sched['periods_in_window']:.2f} periods, so the window leaves a residual; end on "
            "a period boundary",
            "a",
        ),
        row(
            "18 °/s, T_s = 1 s is the compromise rate",
            "no sharp optimum: flat",
            f"with the aid {flat['heading']['points_within_1_arcsec']} of "
            f'{flat["heading"]["points"]} grid points are within 1" of the best; without it the '
            "best point is on the grid's edge",
            "e",
        ),
        row(
            'table 1: heading std 12.5", level 3.7"/2.7"',
            "a consistency check only",
            f'12.5" is below the {bound:.0f}" bound of the simulated gyro; the experiment\'s '
            "ARW is not stated; the std removes installation means, hiding constant offsets; "
            "our level match is tuned in",
            "d",
        ),
        row(
            "0.35 s from forward to reverse at 18 °/s",
            "does not follow from J and τ",
            f"{sched['accel_time_s']:.3f} s to reach 18 °/s; 0.35 s reaches "
            f"{f['rate_for_0p35_s_dps']:.1f} °/s",
            "f",
        ),
    ]


def verdict_table(sections: dict[str, Section]) -> Table:
    """Return the executive summary table."""
    rows = [[r["claim"], r["verdict"], r["evidence"], r["section"]] for r in verdict_rows(sections)]
    return Table(
        "The paper's claims and our verdicts",
        ["the paper says", "verdict", "what settles it", "section"],
        rows,
        note="Probabilities P: of a 10-run statistic at least as far out as the paper's value "
        "(appendix, statistics). Our runs: the paper's error set at 39.9°N, 480 s (assumptions "
        "below).",
    )
