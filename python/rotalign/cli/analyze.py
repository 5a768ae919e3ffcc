"""``rotalign analyze``: a scheme over an alignment window.

Its kinematics and the modulation of each sensor error.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import click

from rotalign.cli.common import (
    FINITE,
    _console,
    _examples,
    _positive,
    _write_json,
    attitude_options,
    json_option,
    scheme_options,
    scheme_spec,
    sensor_option,
    site_options,
)
from rotalign.output import table_to_stderr

__all__ = ["analyze"]


@click.command(
    epilog=_examples(
        "rotalign analyze --scheme improved --rate-dps 18 --dwell-s 1 --duration-s 480",
    )
)
@scheme_options
@click.option(
    "--duration-s", type=FINITE, default=480.0, show_default=True, help="Alignment window, s."
)
@site_options
@attitude_options
@sensor_option("paper")
@json_option
def analyze(
    scheme: str,
    duration_s: float,
    lat_deg: float,
    height_m: float,
    heading_deg: float,
    pitch_deg: float,
    roll_deg: float,
    sensor: str,
    json_out: Path | None,
    **opts: Any,
) -> None:
    """Analyse a rotation scheme over an alignment window.

    Prints the schedule's kinematics (period in s, move and acceleration times, mean |rate|,
    travel, moves, how the window sits against period boundaries), then what the scheme does
    to each sensor error: its mean over a period and over the window, the predicted heading
    and level errors after alignment (arcsec; heading + = clockwise = +phi_U), and the
    white-noise heading bound.
    """
    from rotalign.analysis import analyze as run_analysis
    from rotalign.analysis import print_analysis

    _positive("--duration-s", duration_s)
    spec = scheme_spec(scheme, opts)
    result = run_analysis(
        spec,
        window_s=duration_s,
        lat_deg=lat_deg,
        height_m=height_m,
        heading_deg=heading_deg,
        pitch_deg=pitch_deg,
        roll_deg=roll_deg,
        sensor=sensor,
    )
    print_analysis(result, _console(stderr=table_to_stderr(json_out)))
    _write_json(json_out, result.to_dict())
