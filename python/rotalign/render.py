"""Terminal rendering of alignment and Monte Carlo results (rich tables; nothing computed here).

API
---
print_alignment(result, console)
    The IMU and carrier attitude with 1-sigma, the sensor-error estimates, the coarse stage.
print_user_axes(estimates, console)
    The vector estimates again in the log's own axes (logs not in right-front-up).
print_montecarlo(result, console)
    Final RMS, sigma, RMS/sigma against its chi-square band, and the noise bound.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

from rich.table import Table

from rotalign import fmt

if TYPE_CHECKING:
    from rich.console import Console

    from rotalign.align import AlignResult
    from rotalign.montecarlo import McResult

__all__ = ["print_alignment", "print_montecarlo", "print_user_axes"]


def print_alignment(
    result: AlignResult, console: Console, truth: dict[str, Any] | None = None
) -> None:
    """Print an alignment result.

    Parameters
    ----------
    result : AlignResult
        The result.
    console : rich.console.Console
        Where to print.
    truth : dict, optional
        ``rotalign.truth.truth_errors`` of a simulated log: adds the error against the truth.
    """
    t = Table(title=f"Attitude at t = {fmt.seconds(result.t_end_s)} s (1-sigma in arcsec)")
    for col in (
        "frame",
        "heading (deg)",
        "1-sigma",
        "pitch (deg)",
        "1-sigma",
        "roll (deg)",
        "1-sigma",
    ):
        t.add_column(col, justify="right")
    rows = [("IMU", result.imu)]
    if result.carrier is not None:
        rows.append(("carrier", result.carrier))
    for name, a in rows:
        t.add_row(
            name,
            fmt.angle_deg(a.heading_deg),
            fmt.arcsec(a.heading_sigma_arcsec),
            fmt.angle_deg(a.pitch_deg),
            fmt.fixed(a.pitch_sigma_arcsec, 2),
            fmt.angle_deg(a.roll_deg),
            fmt.fixed(a.roll_sigma_arcsec, 2),
        )
    console.print(t)
    e = Table(title="Estimated sensor errors (IMU frame x right, y front, z up)")
    e.add_column("quantity")
    e.add_column("value")
    e.add_column("1-sigma")
    for name, v in result.estimates.items():
        e.add_row(
            name,
            ", ".join(fmt.sig(x, 4, signed=True) for x in v["value"]),
            ", ".join(fmt.sig(x, 3) for x in v["sigma"]),
        )
    console.print(e)
    c = result.coarse
    console.print(
        f"coarse ({c['method']}, {fmt.seconds(c['duration_s'])} s): estimated 1-sigma heading "
        f'{fmt.fixed(c["heading_sigma_arcsec"], 0)}", level '
        f'{fmt.fixed(c["level_sigma_arcsec"], 1)}"; '
        f"encoder aid: {result.config['options']['encoder_used']}; "
        f"tuning: {result.config['tuning']['name']}"
    )
    considered = result.config.get("considered") or []
    if considered:
        # Terms in every sigma without being estimated: the user sees what the sigma covers.
        console.print(f"considered in the 1-sigma (not estimated): {', '.join(considered)}")
    noise = log_noise_line(result.diagnostics)
    if noise:
        console.print(noise)
    wide_note = wide_heading_note(result.diagnostics)
    if wide_note:
        console.print(wide_note)
    if truth is not None:
        for frame in ("imu", "carrier"):
            if frame in truth:
                parts = [
                    f'{name} {fmt.arcsec(e["error_arcsec"], signed=True)}" '
                    f"({fmt.fixed(e['error_over_sigma'] or 0.0, 1, signed=True)} sigma)"
                    for name, e in truth[frame].items()
                ]
                console.print(f"error against the simulation truth ({frame}): {', '.join(parts)}")
    if result.warnings:
        # Each warning is one stderr line (rotalign align prints them); the table counts them.
        console.print(f"warnings: {len(result.warnings)} (see stderr)")
    # What no data can reveal goes one-to-one into the carrier heading: said every time.
    console.print(
        "not checkable from the data: the IMU's yaw on its plate, an axis mapping turned about "
        "z, the encoder's zero"
    )


def log_noise_line(d: dict[str, float]) -> str | None:
    """Return the terminal line of the log's own noise terms with their 1-sigma, if estimated.

    The IEEE-952 terms the core reads from every log (``noise.rs``): white rate and specific-
    force noise (ARW, VRW) and the bounded gyro angle and velocity noise (round-off, dither,
    vibration), which does not accumulate and is never booked as ARW.

    Parameters
    ----------
    d : dict
        The result's diagnostics (SI).

    Returns
    -------
    str or None
        The line, or None when the log was too short to estimate them.
    """
    from rotalign import units as u

    # (name, diagnostic stem, unit suffix, SI per shown unit, shown unit, its fit flag or None)
    keys = (
        ("ARW", "log_gyro_white", "_rad_per_sqrt_s", u.DEG_PER_SQRT_HOUR, "deg/sqrt(h)", "gyro"),
        ("angle noise", "log_gyro_angle_noise", "_rad", u.ARCSEC, "arcsec", None),
        (
            "VRW",
            "log_accel_white",
            "_m_per_s_per_sqrt_s",
            u.MICRO_G_PER_SQRT_HZ,
            "ug/sqrt(Hz)",
            "accel",
        ),
        ("velocity noise", "log_accel_velocity_noise", "_m_per_s", 1e-3, "mm/s", None),
    )
    if any(stem + unit not in d for _, stem, unit, _, _, _ in keys):
        return None
    parts = []
    for name, stem, unit, k, label, triad in keys:
        value, sigma = d[stem + unit] / k, d[stem + "_sigma" + unit] / k
        part = f"{name} {fmt.sig(value, 3)} +- {fmt.sig(sigma, 2)} {label}"
        # A cluster line that does not fit (a pulse train, a vibration): its slope is no density.
        if triad is not None and d.get(f"log_{triad}_white_fits", 1.0) == 0.0:
            part += f" (not white noise: no {name})"
        parts.append(part)
    return (
        "the log's own noise (1-sigma): "
        + ", ".join(parts)
        + " (the angle and velocity noise are bounded: round-off, dither, vibration)"
    )


def print_user_axes(estimates: dict[str, Any], console: Console) -> None:
    """Print the vector estimates in the log's own axes (``estimates_in_user_axes``).

    Parameters
    ----------
    estimates : dict
        ``rotalign.axes.estimates_in_user_axes`` of the result.
    console : rich.console.Console
        Where to print.
    """
    axes = ", ".join(f"{c} {n}" for c, n in zip("xyz", estimates["axes"], strict=True))
    for name, v in estimates.items():
        if isinstance(v, dict):
            value = ", ".join(fmt.sig(x, 4, signed=True) for x in v["value"])
            sigma = ", ".join(fmt.sig(x, 3) for x in v["sigma"])
            console.print(f"in the log's axes ({axes}): {name} {value} (1-sigma {sigma})")


def print_montecarlo(result: McResult, console: Console) -> None:
    """Print Monte Carlo statistics.

    Parameters
    ----------
    result : McResult
        The study.
    console : rich.console.Console
        Where to print.
    """
    s = result.summary()
    lo, hi = s["ratio_band"]
    t = Table(
        title=f"{s['runs']} runs, seed {result.config['seed']}: final IMU errors (arcsec; "
        f"RMS/sigma band {lo:.3f}-{hi:.3f} at {100 * s['confidence']:g} %)"
    )
    for col in ("angle", "RMS", "mean", "std", "filter 1-sigma", "RMS/sigma", "consistent"):
        t.add_column(col, justify="right")
    for name in ("heading", "pitch", "roll"):
        r = s[name]
        t.add_row(
            name,
            fmt.fixed(r["rms_arcsec"], 2),
            fmt.fixed(r["mean_arcsec"], 2, signed=True),
            fmt.fixed(r["std_arcsec"], 2),
            fmt.fixed(r["sigma_arcsec"], 2),
            fmt.fixed(r["rms_over_sigma"], 3),
            "yes" if r["consistent"] else "NO",
        )
    console.print(t)
    console.print(
        f"white-noise heading bound N/(Omega cos L sqrt(T)) of the simulated gyro: "
        f'{fmt.arcsec(s["noise_bound_arcsec"])}"'
    )


def wide_heading_note(diagnostics: dict[str, float]) -> str | None:
    """Return the terminal line saying the wide-heading formulation was used, or None.

    Parameters
    ----------
    diagnostics : dict of str to float
        The result's diagnostics; ``wide_heading_*`` are set when the coarse heading 1-sigma was
        beyond the linear filter's range (``wide_heading_mixture_sigma_rad`` in rad).
    """
    n = diagnostics.get("wide_heading_components")
    if n is None:
        return None
    sigma_deg = math.degrees(diagnostics.get("wide_heading_mixture_sigma_rad", math.nan))
    head = (
        f"wide heading: the coarse 1-sigma is beyond the linear filter's range, so a Gaussian sum "
        f"of {int(n)} fine filters searched the whole circle (mixture 1-sigma {sigma_deg:.1f} deg)"
    )
    if diagnostics.get("wide_heading_refined") == 1.0:
        return head + "; the linear filter refined its mean"
    return head + f"; an answer of +/-{sigma_deg:.0f} deg is what the data allow"
