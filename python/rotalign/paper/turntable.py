"""Section d: the turntable test of the paper's table 1 (8 headings x 3 installations).

The INS stands level on a turntable locked at 0, 45, ..., 315 deg; it is installed three
times. Each installation draws (from the report's seed) a fresh turn-on bias, 1-sigma the
filter's prior (0.02 deg/h, 50 ug per axis, added to the paper's constant biases), a
mounting error of the INS case against the turntable reference, a constant small rotation
in the carrier frame (1-sigma ``mounting_level_arcsec`` on pitch and roll,
``mounting_heading_arcsec`` on heading), and a tilt of the turntable top from level, a small
rotation fixed in the navigation frame (1-sigma ``table_tilt_arcsec`` about east and north).
These are our assumptions; the paper states none. The tilt is what the paper's level columns
show: per installation a once-per-revolution sinusoid of the table heading, pitch and roll in
quadrature, with the mean removed (``paper_level_fit``). The carrier attitude is
C_b^n = Rot(tilt) Rz(-heading) C_mount. Every row is a fresh turn-on of the noise (its own
seed), scheme (c) with the encoder aid (the paper's INS is a real system), 480 s. Errors are
the carrier estimate minus the nominal turntable position (heading, 0, 0).

API
---
PAPER_TABLE1
    The paper's 24 rows (installation, table heading deg, pitch/roll/heading error deg).
paper_level_fit()
    Least-squares fit a + b cos h + c sin h of the paper's columns per installation.
carrier_euler_deg(table_heading_deg, tilt_en_arcsec, mount_hpr_arcsec)
    The carrier's (heading, pitch, roll) on a tilted turntable with a mounted case, deg.
run(ctx) -> Section
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from rotalign.align import Tuning
from rotalign.montecarlo import chi_ratio_band, noise_bound_arcsec
from rotalign.paper import stats
from rotalign.paper.common import (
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
    wrap_arcsec,
)
from rotalign.paper.modulation import scheme_spec

__all__ = ["PAPER_TABLE1", "run"]

_H = (0.0, 45.0, 90.0, 135.0, 180.0, 225.0, 270.0, 315.0)
# fmt: off
_PITCH = (-8.6e-5, -4.0e-4, 6.9e-5, 4.7e-4, 1.1e-3, 1.2e-3, 3.1e-4, -6.0e-6,
          -3.7e-4, 8.2e-4, 1.3e-3, 9.2e-4, -1.2e-4, -7e-4, -1.2e-3, -7.1e-4,
          2.1e-3, 1.9e-3, 9.0e-4, 2.3e-4, -1.2e-3, -1.7e-3, -1.3e-3, -9.2e-4)
_ROLL = (-5.2e-4, 2.9e-4, 9.6e-4, 9.4e-4, 4.6e-4, -4.1e-4, -8.6e-4, -8.5e-4,
         6.4e-4, 7.8e-4, 1.4e-4, -4.6e-4, -7.2e-4, -9.4e-4, -1.5e-4, 7.1e-4,
         8.9e-4, 7.0e-5, -7.5e-4, -1.2e-3, -9.8e-4, -1.4e-4, 7.7e-4, 1.3e-3)
_HEAD = (-4.2e-3, -3.9e-3, 5.3e-3, 3.3e-3, -1.9e-3, 5.0e-3, -3.6e-3, -5.7e-3,
         -5.7e-4, -6.8e-3, 1.5e-3, -1.2e-3, 2.7e-3, 2.5e-4, 1.7e-4, 3.8e-3,
         -0.00518, 0.00092, 0.00419, 0.00165, -0.00193, -0.00184, -7.9e-05, 0.00226)
# fmt: on

#: The paper's table 1 as printed: (installation, turntable deg, pitch, roll, heading error deg).
PAPER_TABLE1: tuple[tuple[int, float, float, float, float], ...] = tuple(
    (1 + i // 8, _H[i % 8], _PITCH[i], _ROLL[i], _HEAD[i]) for i in range(24)
)
#: The standard deviations the paper prints under its table, arcsec (pitch, roll, heading).
PAPER_STD_ARCSEC = (3.7, 2.7, 12.5)
#: The paper's conclusion from table 1: alignment "better than 15"" (优于 15").
PAPER_BOUND_ARCSEC = 15.0


def _rot(axis: int, angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    m = np.eye(3)
    i, j = [(1, 2), (2, 0), (0, 1)][axis]
    m[i, i], m[i, j], m[j, i], m[j, j] = c, -s, s, c
    return m


def _euler_dcm(heading_deg: float, pitch_deg: float, roll_deg: float) -> np.ndarray:
    """C_b^n = Rz(yaw) Rx(pitch) Ry(roll), yaw = -heading (PSINS, the code's convention)."""
    r = math.radians
    return _rot(2, -r(heading_deg)) @ _rot(0, r(pitch_deg)) @ _rot(1, r(roll_deg))


def carrier_euler_deg(
    table_heading_deg: float,
    tilt_en_arcsec: tuple[float, float],
    mount_hpr_arcsec: tuple[float, float, float],
) -> tuple[float, float, float]:
    """Return the carrier's (heading, pitch, roll), deg, on a tilted turntable.

    C_b^n = Rot(tilt) Rz(-heading) C_mount, with the tilt a rotation vector [E, N, 0] in n and
    the mount the case's (heading, pitch, roll) offsets against the turntable top, arcsec.
    """
    tilt = np.array([tilt_en_arcsec[0], tilt_en_arcsec[1], 0.0]) / 3600.0
    angle = math.radians(float(np.linalg.norm(tilt)))
    if angle > 0.0:
        k = np.radians(tilt) / angle
        kx = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
        r_tilt = np.eye(3) + math.sin(angle) * kx + (1.0 - math.cos(angle)) * kx @ kx
    else:
        r_tilt = np.eye(3)
    h, p, rl = (x / 3600.0 for x in mount_hpr_arcsec)
    c = r_tilt @ _euler_dcm(table_heading_deg, 0.0, 0.0) @ _euler_dcm(h, p, rl)
    pitch = math.degrees(math.asin(max(-1.0, min(1.0, c[2, 1]))))
    roll = math.degrees(math.atan2(-c[2, 0], c[2, 2]))
    heading = -math.degrees(math.atan2(-c[0, 1], c[1, 1]))
    return heading % 360.0, pitch, roll


def paper_level_fit() -> dict[str, Any]:
    """Fit a + b cos h + c sin h to each of the paper's columns per installation, arcsec."""
    arr = np.asarray(PAPER_TABLE1)
    out: dict[str, Any] = {}
    for j in (1, 2, 3):
        sel = arr[arr[:, 0] == j]
        h = np.radians(sel[:, 1])
        design = np.column_stack([np.ones(len(h)), np.cos(h), np.sin(h)])
        fits = {}
        for i, name in ((2, "pitch"), (3, "roll"), (4, "heading")):
            y = sel[:, i] * 3600.0
            coef = np.linalg.lstsq(design, y, rcond=None)[0]
            resid = y - design @ coef
            fits[name] = {
                "mean_arcsec": float(coef[0]),
                "amplitude_arcsec": float(math.hypot(coef[1], coef[2])),
                "phase_deg": float(math.degrees(math.atan2(coef[2], coef[1]))),
                "residual_std_arcsec": float(np.std(resid, ddof=3)),
                "raw_std_arcsec": float(np.std(y, ddof=1)),
            }
        out[str(j)] = fits
    return out


def _std(x: list[float]) -> float:
    return float(np.std(np.asarray(x), ddof=1))


def _fig(rows: list[dict[str, Any]], ctx: Context) -> FigureSpec:
    with style():
        fig = new_figure(7.0, 3.7)
        axes = fig.subplots(1, 3)
        names = (("pitch", "pitch"), ("roll", "roll"), ("heading", "heading"))
        for ax, (key, label) in zip(axes, names, strict=True):
            for j in sorted({r["installation"] for r in rows}):
                sel = [r for r in rows if r["installation"] == j]
                ax.plot(
                    [r["table_heading_deg"] for r in sel],
                    [r[f"{key}_error_arcsec"] for r in sel],
                    "o-",
                    ms=3.5,
                    label=f"rotalign, installation {j}",
                )
            paper = PAPER_TABLE1
            idx = {"pitch": 2, "roll": 3, "heading": 4}[key]
            ax.plot(
                [p[1] for p in paper],
                [p[idx] * 3600.0 for p in paper],
                "x",
                color="0.4",
                ms=4,
                label="paper, table 1",
            )
            ax.set_xticks(list(_H[::2]))
            ax.set_xlabel("turntable heading (deg)")
            ax.set_ylabel(f"{label} error (arcsec)")
            ax.set_title(label)
        handles, names = axes[2].get_legend_handles_labels()
        fig.legend(handles, names, loc="outside lower center", ncol=4, fontsize=7)
        save_figure(fig, "d_turntable", ctx.figures_dir)
    return FigureSpec(
        "d_turntable",
        "Turntable test: pitch, roll and heading error of the carrier estimate against the "
        "turntable position, per installation (lines), with the paper's table 1 values "
        "(crosses).",
    )


def run(ctx: Context) -> Section:
    """Build section d."""
    cfg = ctx.config
    base = paper_sensor(cfg)
    spec = scheme_spec("improved", cfg)
    tuning = Tuning.navigation_grade()
    rng = np.random.default_rng(sub_seed(cfg.seed, 4))
    installs: list[dict[str, Any]] = []
    for j in range(cfg.installations):
        gyro = rng.normal(0.0, cfg.turn_on_gyro_dph, 3)
        accel = rng.normal(0.0, cfg.turn_on_accel_ug, 3)
        mount = rng.normal(0.0, 1.0, 3) * np.array(
            [cfg.mounting_level_arcsec, cfg.mounting_level_arcsec, cfg.mounting_heading_arcsec]
        )
        tilt = rng.normal(0.0, cfg.table_tilt_arcsec, 2)
        installs.append(
            {
                "installation": j + 1,
                "turn_on_gyro_dph": gyro.tolist(),
                "turn_on_accel_ug": accel.tolist(),
                "mounting_pitch_arcsec": float(mount[0]),
                "mounting_roll_arcsec": float(mount[1]),
                "mounting_heading_arcsec": float(mount[2]),
                "table_tilt_en_arcsec": tilt.tolist(),
            }
        )
    rows: list[dict[str, Any]] = []
    total = len(installs) * len(cfg.table_headings_deg)
    for j, ins in enumerate(installs):
        g = base.gyro.model_copy(
            update={
                "bias_dph": tuple(
                    b + d for b, d in zip(base.gyro.bias_dph, ins["turn_on_gyro_dph"], strict=True)
                )
            }
        )
        a = base.accel.model_copy(
            update={
                "bias_ug": tuple(
                    b + d for b, d in zip(base.accel.bias_ug, ins["turn_on_accel_ug"], strict=True)
                )
            }
        )
        sens = base.model_copy(update={"gyro": g, "accel": a})
        for k, hdg in enumerate(cfg.table_headings_deg):
            ch, cp, cr = carrier_euler_deg(
                hdg,
                (ins["table_tilt_en_arcsec"][0], ins["table_tilt_en_arcsec"][1]),
                (
                    ins["mounting_heading_arcsec"],
                    ins["mounting_pitch_arcsec"],
                    ins["mounting_roll_arcsec"],
                ),
            )
            runs = {
                mode: simulate_align(
                    cfg,
                    spec,
                    sens,
                    encoder=mode,
                    tuning=tuning,
                    seed=sub_seed(cfg.seed, 4, j, k),
                    heading_deg=ch,
                    pitch_deg=cp,
                    roll_deg=cr,
                ).result
                for mode in ("heading", "off")
            }
            c = runs["heading"].carrier
            c_off = runs["off"].carrier
            rows.append(
                {
                    "installation": j + 1,
                    "table_heading_deg": hdg,
                    "pitch_error_arcsec": c.pitch_deg * 3600.0,
                    "roll_error_arcsec": c.roll_deg * 3600.0,
                    "heading_error_arcsec": float(wrap_arcsec(c.heading_deg - hdg)),
                    "heading_sigma_arcsec": c.heading_sigma_arcsec,
                    "pitch_sigma_arcsec": c.pitch_sigma_arcsec,
                    "roll_sigma_arcsec": c.roll_sigma_arcsec,
                    "heading_error_off_arcsec": float(wrap_arcsec(c_off.heading_deg - hdg)),
                    "heading_sigma_off_arcsec": c_off.heading_sigma_arcsec,
                }
            )
            ctx.progress("d: turntable test", len(rows), total)

    def col(key: str) -> list[float]:
        return [r[key] for r in rows]

    n = len(rows)
    std = {k: _std(col(f"{k}_error_arcsec")) for k in ("pitch", "roll", "heading")}
    mean = {k: float(np.mean(col(f"{k}_error_arcsec"))) for k in ("pitch", "roll", "heading")}
    # The paper's level columns have zero mean per installation: compare like with like too.
    demeaned: dict[str, float] = {}
    for angle_name in ("pitch", "roll", "heading"):
        x = np.asarray(col(f"{angle_name}_error_arcsec"))
        inst = np.asarray(col("installation"))
        for j in set(inst.tolist()):
            x[inst == j] -= x[inst == j].mean()
        demeaned[angle_name] = float(np.sqrt(np.sum(x**2) / (n - len(installs))))
    fit = paper_level_fit()
    # The constant offset the filter without the aid would leave: the set's deterministic part.
    c_off = simulate_align(
        cfg, spec, noise_free(base), encoder="off", tuning=tuning
    ).final_error_arcsec
    sigma_h = float(np.sqrt(np.mean(np.square(col("heading_sigma_arcsec")))))
    # Expected heading scatter: the filter's sigma and the installations' mounting spread.
    expected_h = math.hypot(sigma_h, cfg.mounting_heading_arcsec)
    lo, hi = chi_ratio_band(n - 1, 0.99)
    paper_std = [
        _std([p[i] * 3600.0 for p in PAPER_TABLE1]) for i in (2, 3, 4)
    ]  # recomputed from the printed rows
    arw = float(np.sqrt((base.gyro.arw_dpsh[0] ** 2 + base.gyro.arw_dpsh[1] ** 2) / 2.0))
    # The white-noise bound N / (Omega cos L sqrt(T)) of the simulated gyro (docs/theory.md §1.3).
    bound = float(noise_bound_arcsec(arw, arw, cfg.lat_deg, cfg.duration_s))
    # The gyro ARW that would put the white-noise bound at the paper's 12.5".
    arw_for_paper = arw * PAPER_STD_ARCSEC[2] / bound
    # 95 % interval of the σ behind the paper's 24-row std (23 dof), hence of the ARW it implies
    # (the white-noise bound is proportional to the ARW).
    dof = len(PAPER_TABLE1) - 1
    s_lo = PAPER_STD_ARCSEC[2] * math.sqrt(dof / stats.chi2_quantile(0.975, dof))
    s_hi = PAPER_STD_ARCSEC[2] * math.sqrt(dof / stats.chi2_quantile(0.025, dof))
    arw_interval = [arw * s_lo / bound, arw * s_hi / bound]
    paper_head = [p[4] * 3600.0 for p in PAPER_TABLE1]
    paper_over_15 = [h for h in paper_head if abs(h) > PAPER_BOUND_ARCSEC]
    paper_demeaned = {}
    for name_i, idx in (("pitch", 2), ("roll", 3), ("heading", 4)):
        xs = np.asarray([p[idx] * 3600.0 for p in PAPER_TABLE1])
        inst_p = np.asarray([p[0] for p in PAPER_TABLE1])
        for j in set(inst_p.tolist()):
            xs[inst_p == j] -= xs[inst_p == j].mean()
        paper_demeaned[name_i] = float(
            np.sqrt(np.sum(xs**2) / (len(xs) - len(set(inst_p.tolist()))))
        )
    head_off = col("heading_error_off_arcsec")
    std_off = _std(head_off)
    sigma_off = float(np.sqrt(np.mean(np.square(col("heading_sigma_off_arcsec")))))

    table_rows = [
        [
            str(r["installation"]),
            f"{r['table_heading_deg']:g}",
            f"{r['pitch_error_arcsec']:+.1f}",
            f"{r['roll_error_arcsec']:+.1f}",
            f"{r['heading_error_arcsec']:+.1f}",
            f"{r['heading_sigma_arcsec']:.1f}",
            f"{p[2] * 3600:+.1f}",
            f"{p[3] * 3600:+.1f}",
            f"{p[4] * 3600:+.1f}",
        ]
        for r, p in zip(rows, PAPER_TABLE1, strict=False)
    ]
    table_rows.append(
        [
            "mean",
            "",
            f"{mean['pitch']:+.1f}",
            f"{mean['roll']:+.1f}",
            f"{mean['heading']:+.1f}",
            "",
            "",
            "",
            "",
        ]
    )
    table_rows.append(
        [
            "std",
            "",
            f"{std['pitch']:.1f}",
            f"{std['roll']:.1f}",
            f"{std['heading']:.1f}",
            f"{sigma_h:.1f} (RMS σ)",
            f"{paper_std[0]:.1f}",
            f"{paper_std[1]:.1f}",
            f"{paper_std[2]:.1f}",
        ]
    )
    table_rows.append(
        [
            "std, installation means removed",
            "",
            f"{demeaned['pitch']:.1f}",
            f"{demeaned['roll']:.1f}",
            f"{demeaned['heading']:.1f}",
            "",
            "",
            "",
            "",
        ]
    )
    table = Table(
        "Turntable test: carrier estimate minus turntable position (8 headings × "
        f"{cfg.installations} installations)",
        [
            "installation",
            "turntable (deg)",
            'pitch (")',
            'roll (")',
            'heading (")',
            'filter σ heading (")',
            'paper pitch (")',
            'paper roll (")',
            'paper heading (")',
        ],
        table_rows,
        note=(
            'Paper columns: its table 1 converted from degrees; its std row (3.7, 2.7, 12.5") '
            "is the sample std of those rows. Ours: the paper's sensor set, turn-on spread "
            f"{cfg.turn_on_gyro_dph:g} °/h / {cfg.turn_on_accel_ug:g} µg per installation, "
            f'mounting 1σ {cfg.mounting_level_arcsec:g}" (pitch, roll) and '
            f'{cfg.mounting_heading_arcsec:g}" (heading) and table tilt 1σ '
            f'{cfg.table_tilt_arcsec:g}" (east, north) per installation (assumed), scheme (c) '
            "with the encoder aid."
        ),
    )
    inst_rows = [
        [
            str(i["installation"]),
            "[" + ", ".join(f"{x:+.4f}" for x in i["turn_on_gyro_dph"]) + "]",
            "[" + ", ".join(f"{x:+.1f}" for x in i["turn_on_accel_ug"]) + "]",
            f"{i['mounting_pitch_arcsec']:+.2f}",
            f"{i['mounting_roll_arcsec']:+.2f}",
            f"{i['mounting_heading_arcsec']:+.2f}",
            "[" + ", ".join(f"{x:+.2f}" for x in i["table_tilt_en_arcsec"]) + "]",
        ]
        for i in installs
    ]
    inst_table = Table(
        "The installations' draws (from the report's seed)",
        [
            "installation",
            "turn-on gyro bias [x, y, z] (°/h)",
            "turn-on accel bias [x, y, z] (µg)",
            'mounting pitch (")',
            'mounting roll (")',
            'mounting heading (")',
            'table tilt [E, N] (")',
        ],
        inst_rows,
    )
    fit_rows = [
        [
            j,
            name,
            f"{f['mean_arcsec']:+.2f}",
            f"{f['amplitude_arcsec']:.2f}",
            f"{f['phase_deg']:+.0f}",
            f"{f['residual_std_arcsec']:.2f}",
            f"{f['raw_std_arcsec']:.2f}",
        ]
        for j, fits in fit.items()
        for name, f in fits.items()
    ]
    fit_table = Table(
        "The paper's table 1 fitted per installation: a + b cos h + c sin h (h = table heading)",
        [
            "installation",
            "column",
            'mean a (")',
            'amplitude √(b² + c²) (")',
            "phase (deg)",
            'residual std (")',
            'raw std (")',
        ],
        fit_rows,
        note="Level: zero mean and a once-per-revolution sinusoid, pitch and roll about 90° "
        'apart, residual well under 1" mostly: a level reference fixed in the navigation '
        "frame (the turntable top's tilt) after the installation offset was removed. Heading: "
        "no such pattern; the residual is the scatter.",
    )
    summary = {
        "installations": installs,
        "rows": rows,
        "mean_arcsec": mean,
        "std_arcsec": std,
        "heading_sigma_rms_arcsec": sigma_h,
        "expected_heading_std_arcsec": expected_h,
        "heading_std_over_expected": std["heading"] / expected_h,
        "std_ratio_band_99": [lo, hi],
        "heading_std_consistent": bool(lo <= std["heading"] / expected_h <= hi),
        "noise_bound_arcsec": bound,
        "paper_std_arcsec": list(PAPER_STD_ARCSEC),
        "paper_std_recomputed_arcsec": paper_std,
        "std_installation_means_removed_arcsec": demeaned,
        "paper_level_fit": fit,
        "arw_for_paper_heading_dpsh": arw_for_paper,
        "scheme": spec.to_dict(),
        "encoder": "heading",
        "hidden_constant_offset_without_aid_arcsec": c_off,
        "paper_heading_mean_per_installation_arcsec": {
            j: fit[j]["heading"]["mean_arcsec"] for j in sorted(fit)
        },
        "paper_std_installation_means_removed_arcsec": paper_demeaned,
        "paper_bound_arcsec": PAPER_BOUND_ARCSEC,
        "paper_rows_over_bound": len(paper_over_15),
        "paper_rows": len(paper_head),
        "paper_largest_abs_heading_arcsec": max(abs(h) for h in paper_head),
        "arw_for_paper_heading_interval_95_dpsh": arw_interval,
        "paper_heading_sigma_interval_95_arcsec": [s_lo, s_hi],
        "aid_off": {
            "encoder": "off",
            "heading_std_arcsec": std_off,
            "heading_mean_arcsec": float(np.mean(head_off)),
            "heading_sigma_rms_arcsec": sigma_off,
            "rows_over_bound": int(sum(abs(h) > PAPER_BOUND_ARCSEC for h in head_off)),
        },
        "rows_over_bound": int(
            sum(abs(h) > PAPER_BOUND_ARCSEC for h in col("heading_error_arcsec"))
        ),
    }
    return Section(
        key="d",
        title="The turntable test (the paper's table 1)",
        lead=(
            "The paper's laboratory test: the INS level on a turntable locked at eight "
            "headings, installed three times, aligned for 8 minutes at each position. Here "
            "each installation is a fresh turn-on bias, a fresh mounting error of the case "
            "against the turntable (our assumption: 1σ "
            f'{cfg.mounting_level_arcsec:g}" on pitch and roll, '
            f'{cfg.mounting_heading_arcsec:g}" on heading) and a fresh tilt of the turntable '
            f'top ({cfg.table_tilt_arcsec:g}" 1σ about east and north, fixed in the navigation '
            "frame); the errors are the carrier estimate minus the nominal turntable position."
            "\n\n"
            "This is a consistency check, not a reproduction. The level spreads are inputs "
            'chosen so that the level std comes out near the paper\'s 3.7"/2.7": the level '
            "match is tuned in and confirms nothing. Every position is aligned twice on the "
            "same data seed: with rotalign's filter without the encoder aid (the paper's "
            "configuration, and what the verdicts use) and with it (rotalign's best).\n\n"
            "What the paper's std is: the plain sample std of its 24 printed rows is "
            + ", ".join(f'{x:.1f}"' for x in paper_std)
            + ' (pitch, roll, heading) against the printed 3.7/2.7/12.5"; with each '
            "installation's mean removed it would be "
            + ", ".join(f'{paper_demeaned[k]:.1f}"' for k in ("pitch", "roll", "heading"))
            + ". Its installation means are heading "
            + ", ".join(f'{fit[j]["heading"]["mean_arcsec"]:+.1f}"' for j in sorted(fit))
            + ", pitch "
            + ", ".join(f'{fit[j]["pitch"]["mean_arcsec"]:+.1f}"' for j in sorted(fit))
            + ". A constant heading offset common to all 24 rows, such as the "
            f'{c_off:+.0f}" the rotation-axis asymmetry leaves without the encoder aid '
            "(section c), does not enter any std: what the check can show is whether the "
            "scatter fits the filter's σ, not the paper's absolute accuracy."
        ),
        figures=[_fig(rows, ctx)],
        tables=[table, inst_table, fit_table],
        summary=summary,
        notes=[
            f'Heading std {std["heading"]:.1f}" over {n} rows against the expected '
            f'{expected_h:.1f}" (filter σ and mounting): ratio '
            f"{std['heading'] / expected_h:.2f}, 99 % band [{lo:.2f}, {hi:.2f}]. The white-"
            f"noise bound of the simulated gyro (ARW 0.001 °/√h, the paper's simulation value) "
            f'is {bound:.1f}"; the experiment\'s ARW is not stated. 12.5" as the std of 24 '
            f'rows puts the σ behind it in {s_lo:.1f}–{s_hi:.1f}" (95 %, χ² with {dof} dof), '
            f"so the white-noise bound it allows implies ARW ≲ {arw_for_paper:.5f} °/√h "
            f"({arw_interval[0]:.5f}–{arw_interval[1]:.5f} °/√h, 95 %).",
            f"Without the encoder aid (the paper's configuration) the heading std is "
            f'{std_off:.1f}" about a mean of {float(np.mean(head_off)):+.1f}" (filter σ '
            f'{sigma_off:.1f}"). The paper concludes "better than 15"": '
            f'{len(paper_over_15)} of its own {len(paper_head)} printed headings exceed 15" '
            f'(the largest {max(abs(h) for h in paper_head):.1f}").',
            f'Level std {std["pitch"]:.1f}" / {std["roll"]:.1f}" comes from the mounting and '
            'table-tilt spreads we assumed (about the paper\'s 3.7"/2.7" by construction); the '
            "level means carry the misalignment's level error ≈ m (section a, eq. 15).",
            "The paper's level columns have installation means of "
            + ", ".join(
                f'{fit[j]["pitch"]["mean_arcsec"]:+.1f}/{fit[j]["roll"]["mean_arcsec"]:+.1f}"'
                for j in sorted(fit)
            )
            + " (pitch/roll) and follow a once-per-revolution sinusoid of the table heading "
            "(amplitudes "
            + ", ".join(
                f'{fit[j]["pitch"]["amplitude_arcsec"]:.1f}/{fit[j]["roll"]["amplitude_arcsec"]:.1f}"'
                for j in sorted(fit)
            )
            + " pitch/roll): a level reference fixed in the navigation frame, the turntable's "
            "tilt, rather than the alignment's level accuracy.",
        ],
    )
