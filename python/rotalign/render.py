"""Terminal rendering of alignment and Monte Carlo results (rich tables; nothing computed here).

API
---
print_alignment(result, console)
    The IMU and carrier attitude with 1-sigma, the sensor-error estimates, the coarse stage.
print_montecarlo(result, console)
    Final RMS, sigma, RMS/sigma against its chi-square band, and the noise bound.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from rich.table import Table

if TYPE_CHECKING:
    from rich.console import Console

    from rotalign.align import AlignResult
    from rotalign.montecarlo import McResult

__all__ = ["print_alignment", "print_montecarlo"]


def print_alignment(result: AlignResult, console: Console) -> None:
    """Print an alignment result.

    Parameters
    ----------
    result : AlignResult
        The result.
    console : rich.console.Console
        Where to print.
    """
    t = Table(title=f"Attitude at t = {result.t_end_s:g} s (1-sigma in arcsec)")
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
            f"{a.heading_deg:.6f}",
            f"{a.heading_sigma_arcsec:.1f}",
            f"{a.pitch_deg:.6f}",
            f"{a.pitch_sigma_arcsec:.2f}",
            f"{a.roll_deg:.6f}",
            f"{a.roll_sigma_arcsec:.2f}",
        )
    console.print(t)
    e = Table(title="Estimated sensor errors (IMU frame x right, y front, z up)")
    e.add_column("quantity")
    e.add_column("value")
    e.add_column("1-sigma")
    for name, v in result.estimates.items():
        e.add_row(
            name,
            ", ".join(f"{x:+.4g}" for x in v["value"]),
            ", ".join(f"{x:.3g}" for x in v["sigma"]),
        )
    console.print(e)
    c = result.coarse
    console.print(
        f"coarse ({c['method']}, {c['duration_s']:g} s): estimated 1-sigma heading "
        f'{c["heading_sigma_arcsec"]:.0f}", level {c["level_sigma_arcsec"]:.1f}"; '
        f"encoder aid: {result.config['options']['encoder_used']}; "
        f"tuning: {result.config['tuning']['name']}"
    )
    if result.warnings:
        # Each warning is one stderr line (rotalign align prints them); the table counts them.
        console.print(f"warnings: {len(result.warnings)} (see stderr)")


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
            f"{r['rms_arcsec']:.2f}",
            f"{r['mean_arcsec']:+.2f}",
            f"{r['std_arcsec']:.2f}",
            f"{r['sigma_arcsec']:.2f}",
            f"{r['rms_over_sigma']:.3f}",
            "yes" if r["consistent"] else "NO",
        )
    console.print(t)
    console.print(
        f"white-noise heading bound N/(Omega cos L sqrt(T)) of the simulated gyro: "
        f'{s["noise_bound_arcsec"]:.1f}"'
    )
