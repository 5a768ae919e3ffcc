"""Section a: what each scheme does to each error term, and the paper's eqs. 2/5/9/12/15/22.

Every value is computed here from the core (``rotalign.analysis.analyze`` per scheme and
``rotalign.schemes.window_stats`` for the moments); the paper's printed forms are shown as
text beside them, never used as numbers.

API
---
run(ctx) -> Section
    The section: per-term x scheme table, the equation table, three figures, the summary.
scheme_spec(name, config)
    The ``SchemeSpec`` the report uses for a scheme (two-position: move centred in the window).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from rotalign import units as u
from rotalign.analysis import Analysis, analyze
from rotalign.config import SchemeSpec
from rotalign.paper.common import (
    SCHEME_COLORS,
    SCHEMES,
    Context,
    FigureSpec,
    PaperConfig,
    Section,
    Table,
    new_figure,
    paper_sensor,
    save_figure,
    style,
)
from rotalign.schemes import build_scheme, window_stats

__all__ = ["run", "scheme_spec"]

SCHEME_LABELS = dict(SCHEMES)


def scheme_spec(name: str, config: PaperConfig, **update: float) -> SchemeSpec:
    """Return the report's spec of a scheme at the configured rate and dwell.

    Two-position takes no dwell: its index time centres the single move in the window.
    """
    data: dict[str, Any] = {"name": name, "rate_dps": config.rate_dps}
    if name != "two-position":
        data["dwell_s"] = config.dwell_s
    data.update(update)
    return SchemeSpec.model_validate(data)


def _vec(v: list[float] | None, digits: int = 3, tiny: float = 1e-12) -> str:
    if v is None:
        return "–"
    # Below 1e-12 of a unit is round-off of an exact cancellation.
    return "[" + ", ".join("0" if abs(x) < tiny else f"{x:.{digits}g}" for x in v) + "]"


def _num(x: float | None, fmt: str = ".2f") -> str:
    return "–" if x is None else format(x, fmt)


def _term_name(t: Any) -> str:
    return f"{t.triad} {t.term}" + (f" ({t.label})" if t.label else "")


def _analyses(ctx: Context) -> dict[str, Analysis]:
    cfg = ctx.config
    sens = paper_sensor(cfg)
    out = {}
    for name, _ in SCHEMES:
        out[name] = analyze(
            scheme_spec(name, cfg),
            window_s=cfg.duration_s,
            lat_deg=cfg.lat_deg,
            height_m=cfg.height_m,
            sensor=sens,
        )
    return out


def _find(a: Analysis, term: str, label_part: str = "") -> Any:
    for t in a.terms:
        if t.term == term and label_part in t.label:
            return t
    raise KeyError(f"analysis of {a.scheme['name']}: no term {term!r} ({label_part!r})")


def _complex(v: list[float]) -> complex:
    return complex(v[0], v[1])


def _eq5(cfg: PaperConfig) -> dict[str, Any]:
    """Quadratic drift over one period of continuous rotation: moments against the closed form.

    e(t) = a0 + a1 t + a2 t^2 on x and c0 + c1 t + c2 t^2 on y (code frame), absolute time.
    The period average is M0 e(t0) + M1 e'(t0) + M2 a2 with the schedule's moments (exact);
    the corrected closed form (docs/theory.md §3.3, in the code frame's counter-clockwise sense) is
    exp(i theta0) [-i e'(t_m)/w + e''/w^2].
    """
    sch = build_scheme(scheme_spec("continuous", cfg), duration_s=cfg.duration_s)
    period = float(sch.period or 0.0)
    t0 = float(sch.lead_duration) + 2.0 * period
    ws = window_stats(sch, t0, t0 + period)
    w = cfg.rate_dps * u.DEG_PER_S
    # The paper's ramp slope (0.005 deg/h over 200 s) on x, half of it with the other sign on
    # y, and a small curvature, all in deg/h, deg/h/s, deg/h/s^2.
    a = (0.0, 0.005 / 200.0, 2.0e-8)
    c = (0.0, -0.0025 / 200.0, 1.0e-8)

    def val(p: tuple[float, ...], t: float) -> float:
        return p[0] + p[1] * t + p[2] * t * t

    def der(p: tuple[float, ...], t: float) -> float:
        return p[1] + 2.0 * p[2] * t

    m0 = complex(ws["mean_cos"], ws["mean_sin"])
    m1, m2 = _complex(ws["first_moment"]), _complex(ws["second_moment"])
    e0, e1, e2 = (
        complex(val(a, t0), val(c, t0)),
        complex(der(a, t0), der(c, t0)),
        complex(a[2], c[2]),
    )
    numeric = m0 * e0 + m1 * e1 + m2 * e2
    tm = t0 + period / 2.0
    closed = complex(math.cos(ws["theta_start"]), math.sin(ws["theta_start"])) * (
        -1j * complex(der(a, tm), der(c, tm)) / w + 2.0 * e2 / w**2
    )
    # The printed form's horizontal entries, evaluated with T in s: c2 T is deg/h per s (it
    # lacks 1/w); a2 T / w is a rate, deg/h (rad is dimensionless).
    printed = {"c2_T_dph_per_s": c[2] * period, "a2_T_over_rate_dph": -a[2] * period / w}
    return {
        "scheme": "continuous",
        "period_s": period,
        "t0_s": t0,
        "drift_x_dph": {"a0": a[0], "a1_per_s": a[1], "a2_per_s2": a[2]},
        "drift_y_dph": {"c0": c[0], "c1_per_s": c[1], "c2_per_s2": c[2]},
        "numeric_mean_b_dph": [numeric.real, numeric.imag],
        "closed_form_mean_b_dph": [closed.real, closed.imag],
        "paper_printed_values": printed,
        "ramp_residual_dph": abs(a[1]) / w,
    }


def _period_stats(name: str, cfg: PaperConfig, **update: float) -> dict[str, Any]:
    """Window statistics over the first whole period after the one-off lead."""
    sch = build_scheme(scheme_spec(name, cfg, **update), duration_s=cfg.duration_s)
    t0 = float(sch.lead_duration)
    return window_stats(sch, t0, t0 + float(sch.period or 0.0))


def _first_moments(cfg: PaperConfig) -> dict[str, list[float]]:
    """Ramp leakage M1 = (1/T) integral Rz(theta)(t - t0) dt over one period, s (TV5)."""
    return {
        n: list(_period_stats(n, cfg)["first_moment"])
        for n in ("continuous", "typical", "improved")
    }


#: The unequal pair of the eq. 15 check, arcsec: delta_1 above, delta_2 below the diagonal.
EQ15_DELTAS_ARCSEC = (10.0, 5.0)


def _eq15_block(ws: dict[str, Any], dwell_s: float) -> dict[str, Any]:
    """Period average of Rz(theta) M Rz(theta)^T for M = [[0, d1], [d2, 0]] (docs/theory.md §3.6).

    With P = [[0, 1], [1, 0]] and J = [[0, 1], [-1, 0]], M = (d1 + d2)/2 P + (d1 - d2)/2 J;
    Rz J Rz^T = J, and Rz P Rz^T = [[-sin 2theta, cos 2theta], [cos 2theta, sin 2theta]].
    """
    d1, d2 = EQ15_DELTAS_ARCSEC
    sym, anti = (d1 + d2) / 2.0, (d1 - d2) / 2.0
    period, mean_cos2, imp_sin2 = ws["duration"], ws["mean_cos2"], ws["mean_sin2"]
    # The paper's form with Delta_zx = d1, Delta_xz = d2, on both off-diagonal entries.
    return {
        "period_s": period,
        "dwell_s": dwell_s,
        "delta_1_arcsec": d1,
        "delta_2_arcsec": d2,
        "mean_cos2": mean_cos2,
        "mean_sin2": imp_sin2,
        "four_ts_over_t": 4.0 * dwell_s / period,
        "upper_arcsec": sym * mean_cos2 + anti,
        "lower_arcsec": sym * mean_cos2 - anti,
        "diagonal_arcsec": [-sym * imp_sin2, sym * imp_sin2],
        "paper_arcsec": sym + 2.0 * (d1 - d2) * dwell_s / period,
    }


def _equations(cfg: PaperConfig, an: dict[str, Analysis]) -> tuple[Table, dict[str, Any]]:
    sens = paper_sensor(cfg)
    imp = an["improved"]
    boundary = imp.schedule["windows_on_period_boundaries_s"][0]
    on_boundary = analyze(
        scheme_spec("improved", cfg),
        window_s=boundary,
        lat_deg=cfg.lat_deg,
        height_m=cfg.height_m,
        sensor=sens,
    )
    bias = _find(imp, "bias", "constant")
    bias_b = _find(on_boundary, "bias", "constant")
    e5 = _eq5(cfg)
    m1 = _first_moments(cfg)

    sf_h = _find(imp, "scale factor", "Earth")
    kx, ky, kz = sens.gyro.scale_factor_ppm
    om_cl = u.OMEGA_IE * math.cos(math.radians(cfg.lat_deg)) / u.DEG_PER_HOUR
    sf_iso_north = (kx + ky) / 2.0 * 1e-6 * om_cl
    c2 = {n: _period_stats(n, cfg)["mean_cos2"] for n in ("continuous", "typical", "improved")}
    sf_axis = {n: _find(an[n], "scale factor", "rotation axis").heading_arcsec for n, _ in SCHEMES}
    asym = {n: _find(an[n], "asymmetry", "rotation axis") for n, _ in SCHEMES}
    rate_abs = imp.schedule["mean_abs_rate_period_dps"]
    ka_z = sens.gyro.k_a_ppm[2]

    mis_rate = {}
    for ts in (1.0, 5.0):
        ws = _period_stats("improved", cfg, dwell_s=ts)
        mis_rate[f"{ts:g}"] = {
            "period_s": ws["duration"],
            "mean_rate_trig_radps": list(ws["mean_rate_trig"]),
            # The paper's eq. 15 off-diagonal for unequal angles (zx = 10", xz = 5").
            "paper_formula_arcsec": (10.0 + 5.0) / 2.0 + 2.0 * (10.0 - 5.0) * ts / ws["duration"],
        }
    mis = _find(imp, "misalignment", "turntable")
    mis_earth = {n: _find(an[n], "misalignment", "Earth").heading_arcsec for n, _ in SCHEMES}
    eq15_block = _eq15_block(_period_stats("improved", cfg), cfg.dwell_s)

    # eq. 22 with unequal horizontal ARW (x 0.001, y 0.0005 deg/sqrt(h)): time average of
    # Rz diag(N^2) Rz^T, horizontal entries as effective ARW.
    nx, ny = 0.001, 0.0005
    arw = {}
    for n in ("continuous", "typical", "improved"):
        iso, aniso = (nx**2 + ny**2) / 2.0, (nx**2 - ny**2) / 2.0
        arw[n] = {
            "mean_cos2": c2[n],
            "effective_arw_x_dpsh": math.sqrt(iso + aniso * c2[n]),
            "effective_arw_y_dpsh": math.sqrt(iso - aniso * c2[n]),
        }
    arw_iso = math.sqrt((nx**2 + ny**2) / 2.0)

    s: dict[str, Any] = {
        "eq2": {
            "period_mean_b_dph": bias.period_mean_b,
            "window_mean_b_dph": bias.window_mean_b,
            "boundary_window_s": boundary,
            "boundary_window_mean_b_dph": bias_b.window_mean_b,
        },
        "eq5": {**e5, "first_moment_s": m1},
        "eq9": {
            "period_mean_b_dph": sf_h.period_mean_b,
            "isotropic_north_dph": sf_iso_north,
            "mean_cos2": c2,
            "rotation_axis_heading_arcsec": sf_axis,
        },
        "eq12": {
            "mean_abs_rate_period_dps": rate_abs,
            "equivalent_vertical_drift_dph": asym["improved"].period_mean_b[2],
            "closed_form_dph": ka_z * 1e-6 * rate_abs * 3600.0,
            "heading_arcsec": {n: asym[n].heading_arcsec for n in asym},
        },
        "eq15": {
            "earth_rate_block": eq15_block,
            "earth_rate_heading_arcsec": mis_earth,
            "by_dwell_s": mis_rate,
            "window_mean_b_dph": mis.window_mean_b,
            "level_arcsec": mis.level_arcsec,
            "misalignment_arcsec": sens.gyro.misalignment_arcsec.xz,
        },
        "eq22": {"arw_dpsh": [nx, ny], "isotropic_dpsh": arw_iso, "schemes": arw},
    }

    e2 = s["eq2"]
    rows = [
        [
            "2 (constant drift)",
            "⟨ε^b⟩ = [0, ε_y, 0]ᵀ over a period",
            "Right over whole periods; over a window that is not whole periods the horizontal "
            "residual is not zero, but it does not show in the filter's heading (the verdict "
            "table compares the schemes' residuals with their constant-drift terms).",
            f"(c), ε = 0.02 °/h: period mean {_vec(e2['period_mean_b_dph'])} °/h; "
            f"{cfg.duration_s:g} s window {_vec(e2['window_mean_b_dph'])} °/h; "
            f"{boundary:.1f} s window (a boundary) {_vec(e2['boundary_window_mean_b_dph'])} °/h",
        ],
        [
            "5 (time-varying drift)",
            "⟨ε^b⟩ = [c₂T, b₁t + b₂t², −a₂T/ρ̇]ᵀ",
            "Incomplete, and c₂T has the wrong dimension (°/h per s: it lacks 1/ω); a₂T/ρ̇ "
            "is a rate (°/h), as it should be. Correct (code frame, θ counter-clockwise): "
            "⟨E^b_x + iE^b_y⟩ = e^{iθ₀}[−i ė(t_m)/ω + ë/ω²], i.e. in the paper's frame "
            "−(c₁ + c₂T)/ω + 2a₂/ω² and (a₁ + a₂T)/ω + 2c₂/ω²: the drift change over one "
            "radian of rotation, not a constant. The schemes leak a ramp through "
            "M1 = (1/T)∫Rz(θ)(t − t₀)dt (docs/theory.md §3.3).",
            f"(a), one period, test drift: moments {_vec(e5['numeric_mean_b_dph'], 6)} °/h, "
            f"closed form {_vec(e5['closed_form_mean_b_dph'], 6)} °/h; the printed entries "
            f"evaluate to c₂T = {e5['paper_printed_values']['c2_T_dph_per_s']:.3g} °/h/s and "
            f"−a₂T/ρ̇ = {e5['paper_printed_values']['a2_T_over_rate_dph']:.3g} °/h. "
            f"M1 [in-phase, quadrature] s: (a) {_vec(m1['continuous'], 4)}, "
            f"(b) {_vec(m1['typical'], 4)}, (c) {_vec(m1['improved'], 4)}",
        ],
        [
            "9 (symmetric scale factor)",
            "K̄ = diag[(k_x + k_z)/2, k_y, (k_x + k_z)/2]",
            "Horizontal part right up to the dwells' ⟨cos 2θ⟩ term (Earth rate only: harmless, "
            "on north). The rotation-axis gyro's k·θ̇ is not modulated: bounded under reversal "
            "(peak 180°·k), unbounded for one-way rotation.",
            f"(c): north {sf_h.period_mean_b[1]:.4g} °/h against the isotropic "
            f"{sf_iso_north:.4g} °/h (⟨cos 2θ⟩ = {c2['improved']:.3f}); rotation-axis "
            "heading after "
            f"{cfg.duration_s:g} s: "
            + ", ".join(f'{lab.split(" ")[0]} {sf_axis[n]:+.1f}"' for n, lab in SCHEMES),
        ],
        [
            "12 (scale-factor asymmetry)",
            "K̄′ = 0 (cancelled by rotation)",
            "Wrong for the rotation-axis gyro: k′·|θ̇| never cancels, whatever the direction "
            "pattern; it acts as a vertical drift k′⟨|θ̇|⟩. The horizontal part does average out.",
            f"(c): ⟨|θ̇|⟩ = {rate_abs:.2f} °/s, k′ = {ka_z:g} ppm → "
            f"{s['eq12']['equivalent_vertical_drift_dph']:.3f} °/h of ε_U; heading: "
            + ", ".join(
                f'{lab.split(" ")[0]} {asym[n].heading_arcsec:+.1f}"'
                for n, lab in SCHEMES
                if asym[n].heading_arcsec is not None
            ),
        ],
        [
            "15 (gyro misalignment)",
            "(Δδ_zx + Δδ_xz)/2 + 2(Δδ_zx − Δδ_xz)T_s/T on both off-diagonal entries",
            "The T_s/T term exists; the paper swaps the sum and the difference and gives both "
            "entries one sign. The Earth-rate block M = [[0, δ₁], [δ₂, 0]] averages to "
            "⟨Rz M Rzᵀ⟩ = ±(δ₁ − δ₂)/2 (antisymmetric part, unchanged by rotation) + "
            "(δ₁ + δ₂)/2 · ⟨cos 2θ⟩ (symmetric part) off the diagonal, ∓(δ₁ + δ₂)/2 · ⟨sin 2θ⟩ "
            "on it. Dwells at 0°/180° make ⟨cos 2θ⟩ ≈ 4T_s/T, so the symmetric coefficient is "
            "≈ 2(δ₁ + δ₂)T_s/T: the paper's 2·T_s/T on the wrong combination. The same "
            "⟨cos 2θ⟩ appears in the eq. 9 and eq. 22 rows. The turntable-rate pair is a "
            "separate effect (level, docs/theory.md §3.6).",
            f'(c), δ₁ = {eq15_block["delta_1_arcsec"]:g}", δ₂ = '
            f'{eq15_block["delta_2_arcsec"]:g}": ⟨cos 2θ⟩ = {eq15_block["mean_cos2"]:.4f} '
            f"(4T_s/T = {eq15_block['four_ts_over_t']:.4f}); entries "
            f'{eq15_block["upper_arcsec"]:+.2f}" and {eq15_block["lower_arcsec"]:+.2f}" '
            f"against the paper's {eq15_block['paper_arcsec']:.2f}\" on both. With the "
            "paper's 10\" on all six angles the heading effect (misalignment × Earth rate) is "
            + ", ".join(
                f'{lab.split(" ")[0]} {mis_earth[n]:+.1f}"'
                for n, lab in SCHEMES
                if mis_earth[n] is not None
            ),
        ],
        [
            "22 (angle random walk)",
            "var = diag[½(σ_x² + σ_y²), σ², ½(σ_x² + σ_y²)]",
            "In the paper's frame y is the rotation axis: the horizontal entries should hold "
            "its horizontal axes x, z. Isotropic only for equal horizontal ARW or "
            "⟨cos 2θ⟩ = ⟨sin 2θ⟩ = 0 (uniform rotation); dwells at 0°/180° leave "
            "½(σ_x² − σ_y²)⟨cos 2θ⟩ (code frame).",
            f"ARW x {nx:g}, y {ny:g} °/√h: isotropic {arw_iso:.3e}; effective [x, y]: "
            + ", ".join(
                f"{lab.split(' ')[0]} [{arw[n]['effective_arw_x_dpsh']:.3e}, "
                f"{arw[n]['effective_arw_y_dpsh']:.3e}]"
                for n, lab in SCHEMES
                if n in arw
            )
            + " °/√h",
        ],
    ]
    table = Table(
        "The paper's equations beside the correct values",
        ["eq.", "the paper prints", "correct form and the discrepancy", "our value (computed)"],
        rows,
        note="Code frame: x right, y front (horizontal), z up = rotation axis; the paper's "
        "frame is front-up-right with rotation about y (docs/theory.md §0).",
    )
    return table, s


def _term_table(an: dict[str, Analysis]) -> tuple[Table, dict[str, Any]]:
    rows: list[list[str]] = []
    summ: dict[str, dict[str, Any]] = {}
    order = [_term_name(t) for t in an["improved"].terms]
    for name, _ in SCHEMES:
        a = an[name]
        summ[name] = {
            "schedule": a.schedule,
            "heading_arcsec": a.heading_arcsec,
            "level_arcsec": a.level_arcsec,
            "noise_bound_arcsec": a.noise["heading_bound_arcsec"],
            "terms": {
                _term_name(t): {
                    "unit": t.unit,
                    "period_mean_b": t.period_mean_b,
                    "window_mean_b": t.window_mean_b,
                    "heading_arcsec": t.heading_arcsec,
                    "level_arcsec": t.level_arcsec,
                    "why": t.why,
                }
                for t in a.terms
            },
        }
    for term in order:
        for name, label in SCHEMES:
            t = summ[name]["terms"].get(term)
            if t is None:
                continue
            rows.append(
                [
                    term,
                    label,
                    t["unit"],
                    _vec(t["period_mean_b"]),
                    _vec(t["window_mean_b"]),
                    _num(t["heading_arcsec"]),
                    _vec(t["level_arcsec"], 3) if t["level_arcsec"] else "–",
                    t["why"],
                ]
            )
    for name, label in SCHEMES:
        totals = summ[name]
        rows.append(
            [
                "total (sum of terms)",
                label,
                "",
                "",
                "",
                _num(totals["heading_arcsec"]),
                _vec(totals["level_arcsec"], 3),
                f'white-noise bound {totals["noise_bound_arcsec"]:.1f}"',
            ]
        )
    table = Table(
        "Every error term × scheme, in full (the paper's §3.1.5 set, 480 s, 39.9°N)",
        [
            "error term",
            "scheme",
            "unit",
            "period mean, b [x, y, z]",
            "window mean, b [x, y, z]",
            'predicted heading (")',
            'predicted level [φ_E, φ_N] (")',
            "why",
        ],
        rows,
        note="Static and two-position have no period (–). Heading + = clockwise = +φ_U.",
        collapsed=True,
    )
    return table, summ


#: Terms below this predicted heading effect in every scheme are left to the full table, arcsec.
_MATTERS_ARCSEC = 1.0


def _term_pivot(summ: dict[str, Any]) -> Table:
    """Predicted heading per term (rows) and scheme (columns), only the terms that matter."""
    terms = list(summ["improved"]["terms"])

    def h(name: str, term: str) -> float | None:
        t = summ[name]["terms"].get(term)
        return None if t is None else t["heading_arcsec"]

    def size(term: str) -> float:
        return max(abs(h(n, term) or 0.0) for n, _ in SCHEMES)

    kept = sorted((t for t in terms if size(t) >= _MATTERS_ARCSEC), key=size, reverse=True)
    rows = [[t] + [_num(h(n, t), "+.1f") for n, _ in SCHEMES] for t in kept]
    rows.append(
        ["total (all terms)"] + [_num(summ[n]["heading_arcsec"], "+.1f") for n, _ in SCHEMES]
    )
    dropped = len(terms) - len(kept)
    return Table(
        'Predicted heading error after 480 s (") of each term that matters, per scheme',
        ["error term"] + [lab for _, lab in SCHEMES],
        rows,
        note=f'Sorted by size; the {dropped} terms below {_MATTERS_ARCSEC:g}" in every scheme '
        "are in the full table below (and in summary.json). The rotation-axis terms dominate "
        "every rotating scheme; constant drift dominates static alignment.",
    )


def _fig_terms(an: dict[str, Analysis], ctx: Context) -> FigureSpec:
    terms = [_term_name(t) for t in an["improved"].terms if t.heading_arcsec is not None]
    with style():
        fig = new_figure(7.0, 4.6)
        ax = fig.add_subplot()
        h = 0.8 / len(SCHEMES)
        y = np.arange(len(terms))
        for i, (name, label) in enumerate(SCHEMES):
            vals = []
            for term in terms:
                t = next((x for x in an[name].terms if _term_name(x) == term), None)
                vals.append(0.0 if t is None or t.heading_arcsec is None else t.heading_arcsec)
            ax.barh(y + (i - 2) * h, vals, height=h, label=label, color=SCHEME_COLORS[name])
        ax.set_yticks(
            y,
            [
                t.replace("gyro ", "").replace(" x ", " × ").replace(" (Mxz, Myz)", "")
                for t in terms
            ],
        )
        ax.invert_yaxis()
        ax.set_xscale("symlog", linthresh=1.0)
        # Decades only, with plain labels: the default symlog labels crowd around zero.
        ticks = [-1000.0, -100.0, -10.0, -1.0, 0.0, 1.0, 10.0, 100.0]
        ax.set_xticks(ticks, [f"{t:+g}" if t else "0" for t in ticks])
        ax.set_xticks([], minor=True)
        ax.set_xlim(-1000.0, 100.0)
        ax.set_xlabel('predicted heading error after 480 s (", symlog: linear within ±1")')
        ax.set_title("Predicted heading error per error term (gyro and accelerometer) and scheme")
        handles, names = ax.get_legend_handles_labels()
        fig.legend(handles, names, loc="outside lower center", ncol=5, fontsize=7)
        save_figure(fig, "a_terms", ctx.figures_dir)
    return FigureSpec(
        "a_terms",
        "Predicted heading effect of each deterministic term of the paper's set (gyro terms "
        "and the accelerometer bias), per scheme (the modulation analysis). The rotation-axis "
        "asymmetry dominates every "
        "rotating scheme; constant drift dominates static alignment.",
    )


def _fig_residual(ctx: Context) -> tuple[FigureSpec, dict[str, Any]]:
    cfg = ctx.config
    windows = np.arange(20.0, 560.0 + 1e-9, 0.5)
    out: dict[str, Any] = {}
    boundary: dict[str, float] = {}
    with style():
        fig = new_figure(7.0, 3.8)
        ax = fig.add_subplot()
        for name, label in SCHEMES[1:]:
            sch = build_scheme(scheme_spec(name, cfg), duration_s=cfg.duration_s)
            mag = []
            for w in windows:
                ws = window_stats(sch, 0.0, float(w))
                mag.append(math.hypot(ws["mean_cos"], ws["mean_sin"]))
            col = SCHEME_COLORS[name]
            ax.semilogy(windows, np.maximum(mag, 1e-6), label=label, color=col)
            ws480 = window_stats(sch, 0.0, cfg.duration_s)
            out[name] = math.hypot(ws480["mean_cos"], ws480["mean_sin"])
            per = float(sch.period or 0.0)
            if per > 0.0:
                # The 0.5 s sampling misses the boundaries: evaluate the residual exactly there.
                ends = per * np.arange(1, int(windows[-1] / per) + 1)
                at = [window_stats(sch, 0.0, float(w)) for w in ends]
                exact = [math.hypot(x["mean_cos"], x["mean_sin"]) for x in at]
                boundary[name] = max(exact)
                ax.semilogy(ends, np.maximum(exact, 1e-6), "v", color=col, ms=4)
        period = float(build_scheme(scheme_spec("improved", cfg)).period or 0.0)
        for k in range(1, int(windows[-1] / period) + 1):
            ax.axvline(k * period, color="0.75", lw=0.6, zorder=0)
        ax.axvline(cfg.duration_s, color="k", ls="--", lw=1.0, label=f"{cfg.duration_s:g} s window")
        ax.set_xlabel("alignment window T (s); grey lines: period boundaries of (b)/(c)")
        ax.set_ylabel("|⟨Rz(θ)⟩| horizontal block (1)")
        ax.set_ylim(1e-6, 1.5)
        ax.set_title("How much of a constant horizontal drift survives a window of length T")
        handles, names = ax.get_legend_handles_labels()
        fig.legend(handles, names, loc="outside lower center", ncol=5, fontsize=7)
        save_figure(fig, "a_residual", ctx.figures_dir)
    return (
        FigureSpec(
            "a_residual",
            "Window residual of a constant horizontal drift, |⟨Rz(θ)⟩| over [0, T], sampled "
            "every 0.5 s (lines; floored at 1e-6 for the log axis). The samples miss the period "
            "boundaries, so the lines bottom out above zero; the triangles evaluate the "
            "residual exactly at each boundary (largest: "
            + ", ".join(f"{SCHEME_LABELS[k]} {v:.1g}" for k, v in boundary.items())
            + f"). At {cfg.duration_s:g} s the window is not whole periods "
            f"(docs/theory.md §3.2).",
        ),
        {**out, "at_period_boundaries_max": boundary},
    )


def _fig_axis(ctx: Context) -> FigureSpec:
    cfg = ctx.config
    sens = paper_sensor(cfg)
    kz = sens.gyro.scale_factor_ppm[2] * 1e-6
    ka = sens.gyro.k_a_ppm[2] * 1e-6
    t = np.linspace(0.0, cfg.duration_s, 4801)
    with style():
        fig = new_figure(7.0, 3.4)
        ax1, ax2 = fig.subplots(1, 2)
        for name, label in SCHEMES[1:]:
            sch = build_scheme(scheme_spec(name, cfg), duration_s=cfg.duration_s)
            th = sch.theta(t)
            # Open-loop heading change from the rotation-axis gyro (phi_U' = -eps_U):
            # symmetric -k (theta - theta0), asymmetric -k_a * travel.
            trav = np.concatenate([[0.0], np.cumsum(np.abs(np.diff(th)))])
            ax1.plot(t, -kz * (th - th[0]) / u.ARCSEC, label=label)
            ax2.plot(t, -ka * trav / u.ARCSEC, label=label)
        ax1.set_title(f"symmetric k = {kz * 1e6:g} ppm × θ̇")
        ax2.set_title(f"asymmetry k′ = {ka * 1e6:g} ppm × |θ̇|")
        ax1.set_ylim(-60, 60)
        for ax in (ax1, ax2):
            ax.set_xlabel("time (s)")
            ax.set_ylabel("open-loop heading change (arcsec)")
        ax1.legend(loc="lower left")
        save_figure(fig, "a_axis", ctx.figures_dir)
    return FigureSpec(
        "a_axis",
        "Open-loop heading change from the rotation-axis gyro's scale-factor errors: the "
        "symmetric part is bounded under reversal and grows without bound one way (clipped at "
        '±60"); the asymmetric part accumulates in every rotating scheme. The filter reports '
        "about half of the latter as a lag (§4).",
    )


def run(ctx: Context) -> Section:
    """Build section a."""
    ctx.progress("a: modulation analysis", 0, 3)
    an = _analyses(ctx)
    terms, summ = _term_table(an)
    eqs, eq_summ = _equations(ctx.config, an)
    ctx.progress("a: modulation analysis", 1, 3)
    figs = [_fig_terms(an, ctx)]
    res_fig, residual = _fig_residual(ctx)
    figs.append(res_fig)
    ctx.progress("a: modulation analysis", 2, 3)
    figs.append(_fig_axis(ctx))
    ctx.progress("a: modulation analysis", 3, 3)
    imp = summ["improved"]["schedule"]
    return Section(
        key="a",
        title="Modulation: every error term × scheme, and the paper's equations",
        lead=(
            "What each rotation scheme does to each deterministic error term of the paper's "
            "§3.1.5 set: its mean over one period and over the actual 480 s window (carrier "
            "frame b), and the predicted heading and level errors after alignment, from the "
            "modulation analysis of the core. The second table sets the paper's eqs. 2, 5, 9, "
            "12, 15 and 22 beside the correct forms, each with a value computed here.\n\n"
            f"The reciprocating schemes have a period of {imp['period_s']:.4f} s at "
            f"{ctx.config.rate_dps:g} °/s with T_s = {ctx.config.dwell_s:g} s, so 480 s is "
            f"{imp['periods_in_window']:.2f} periods; the nearest windows that end on a "
            f"boundary are {imp['windows_on_period_boundaries_s'][0]:.1f} s and "
            f"{imp['windows_on_period_boundaries_s'][1]:.1f} s."
        ),
        figures=figs,
        tables=[eqs, _term_pivot(summ), terms],
        summary={
            "window_s": ctx.config.duration_s,
            "schemes": summ,
            "equations": eq_summ,
            "window_residual_480s": residual,
        },
        notes=[
            "Eq. 12 is the consequential error: the rotation-axis asymmetry is an unmodulated "
            f"vertical drift of {eq_summ['eq12']['equivalent_vertical_drift_dph']:.3f} °/h, "
            f'worth {eq_summ["eq12"]["heading_arcsec"]["improved"]:+.1f}" of heading for (c).',
            "Eq. 5 is incomplete and its c₂T entry has the wrong dimension (°/h per s); "
            "a₂T/ρ̇ is a rate (°/h). The corrected form agrees with the schedule's exact "
            "moments.",
            "Eq. 15's T_s/T term exists: ⟨cos 2θ⟩ = "
            f"{eq_summ['eq15']['earth_rate_block']['mean_cos2']:.3f} ≈ 4T_s/T for (b)/(c). "
            "The paper swaps the sum and the difference of the two angles and gives both "
            "entries one sign; the effect on heading is about "
            f'{eq_summ["eq15"]["earth_rate_heading_arcsec"]["improved"]:+.1f}" for (c).',
        ],
    )
