"""``rotalign align``: align a log, coarse then the fine Kalman filter.

The IMU (and carrier) attitude with 1-sigma, the checks' warnings, the base.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import click

from rotalign._errors import ConfigError
from rotalign.cli.common import (
    FINITE,
    _align_options,
    _checked_output,
    _console,
    _examples,
    _one_line,
    _save_plots,
    _tuning,
    _write_json,
    filter_options,
    json_option,
    plot_option,
)
from rotalign.cli.inputs import input_options
from rotalign.output import table_to_stderr, write_output

__all__ = ["align"]


@click.command(
    epilog=_examples(
        "rotalign simulate --scheme two-position --sensor paper --duration-s 300 --out two.csv",
        "rotalign align two.csv --lat-deg 39.9 --sensor paper --json two.json",
        "rotalign align docs/examples/frd_rates.csv --imu-frame frd --gyro-units deg/s "
        "--accel-units g --lat-deg 39.9 --sensor paper",
    )
)
@click.argument("log", type=click.Path(dir_okay=False, path_type=Path))
@click.option(
    "--lat-deg", type=FINITE, help="Geodetic latitude, deg (north +) [the log's header, if any]."
)
@click.option("--height-m", type=FINITE, help="Height above WGS-84, m [the log's header, or 0].")
@click.option(
    "--sensor",
    default=None,
    help="Tune the filter from a preset (ideal, paper, mems, rlg) or a sensor file "
    "[default: navigation-grade "
    "FOG: ARW 0.001 deg/sqrt(h), VRW 10 ug/sqrt(Hz), 0.02 deg/h, 50 ug].",
)
@input_options
@filter_options
@json_option
@click.option(
    "--history",
    "history_out",
    type=click.Path(dir_okay=False, path_type=Path),
    callback=_checked_output,
    help="Write the filter history (time, attitude, 1-sigma, innovations) as CSV or NPZ "
    "('-': CSV to stdout).",
)
@click.option(
    "--theta-sign",
    type=click.Choice(["1", "-1"]),
    default="1",
    show_default=True,
    help="Sense of the encoder column: 1 counter-clockwise about up, -1 reversed.",
)
@click.option(
    "--theta-units",
    type=click.Choice(["rad", "deg"]),
    default="rad",
    show_default=True,
    help="Unit of the encoder column.",
)
@click.option(
    "--theta-scale",
    type=FINITE,
    default=1.0,
    show_default=True,
    help="Factor on the encoder angle (after its unit).",
)
@click.option(
    "--encoder-latency-s",
    default="0",
    show_default=True,
    help="Encoder latency against the gyros, s (theta is read at t + latency), or 'auto' "
    "to estimate it from the log (estimate and 1-sigma reported).",
)
@click.option(
    "--tune",
    type=click.Choice(["spec", "auto"]),
    default="spec",
    show_default=True,
    help="spec: the tuning as given (--sensor or the default); auto: its gyro and "
    "accelerometer white noise replaced by the log's own (estimated with a 1-sigma, named in "
    "the JSON's tuning).",
)
@click.option(
    "--strict",
    is_flag=True,
    help="Exit with status 3 when there is any integrity warning (the JSON is still written).",
)
@click.option(
    "--base",
    type=click.Choice(["auto", "still", "swaying"]),
    default="auto",
    show_default=True,
    help="The carrier's base: auto detects a swaying one (a moored ship) from the log.",
)
@plot_option
def align(
    log: Path,
    lat_deg: float | None,
    height_m: float | None,
    sensor: str | None,
    json_out: Path | None,
    history_out: Path | None,
    theta_sign: str,
    theta_units: str,
    theta_scale: float,
    encoder_latency_s: str,
    strict: bool,
    base: str,
    plot_dir: Path | None,
    **opts: Any,
) -> int:
    """Align LOG (any format, see --format; theta optional): IMU and carrier attitude.

    Logs in other axes, units or columns are converted first (--imu-axes, --gyro-units,
    --accel-units, --columns, --time-units); the answer is in rotalign's frames and, for other
    axes, also in the sensor's own. A PSINS header's latitude and height are the defaults.

    Coarse alignment on the first seconds (inertial frame, works while the IMU turns), then the
    fine Kalman filter over the whole log: zero velocity at the rotation axis and, when the log
    has theta, the encoder heading-constancy measurement. Headings clockwise from north; 1-sigma
    in arcsec; a heading error is +phi_U. The JSON is written only when everything succeeded.

    Integrity checks (time base, gravity, up axis, encoder sense/units/scale/latency, latitude,
    biases) print one line per warning on stderr, naming the likely cause and the option that
    fixes it; --strict then exits with status 3.
    """
    from rotalign.align import align as run_align
    from rotalign.axes import from_axis_map, result_extras
    from rotalign.cli.inputs import print_sensor_axes, read_from_options, sensor_axes_dict
    from rotalign.encoder import EncoderCorrection
    from rotalign.integrity import from_reader
    from rotalign.readers.defaults import site_defaults
    from rotalign.render import print_alignment

    if table_to_stderr(json_out) and table_to_stderr(history_out):
        raise ConfigError("--history: only one of --json and --history can be '-' (stdout)")
    tuning = _tuning(sensor, opts)
    options = _align_options(opts)
    correction = EncoderCorrection(
        sign=float(theta_sign),
        units=theta_units,
        scale=theta_scale,
        latency_s=_latency(encoder_latency_s),
    )
    given = (opts.get("gyro_units"), opts.get("accel_units"))
    read = read_from_options(log, opts)
    # Unset units are rotalign's increments for its own layouts, else the format's own.
    native = read.fmt in ("csv", "npz", "hdf5")
    units = {
        "gyro_units": given[0] or ("rad" if native else f"{read.fmt} native"),
        "accel_units": given[1] or ("m/s" if native else f"{read.fmt} native"),
    }
    data = read.log
    lat_deg, height_m, site_warn = site_defaults(data, lat_deg, height_m)
    result = run_align(
        data,
        lat_deg=lat_deg,
        height_m=height_m,
        tuning=tuning,
        options=options,
        encoder_correction=correction,
        base=base,
    )
    # The reader's notes join the integrity warnings, except the still/turning spans: a
    # description of every log, not a warning (they go into the JSON as "segments").
    segments = [w.values for w in read.warnings if w.code == "segments"]
    # An axis map with a sensor axis down reverses θ; say so only when the encoder's sense
    # disagrees with the z gyro, where it is the likely cause (otherwise the reversal was right).
    sense_wrong = any(w.code == "encoder_sense" for w in result.warnings)
    result.warnings.extend(
        from_reader(w.code, w.message, w.values)
        for w in read.warnings + site_warn
        if w.code != "segments" and (w.code != "theta_reversed" or sense_wrong)
    )
    axes = from_axis_map(read.axes)
    extras = result_extras(result, data, log, axes, fmt=read.fmt, **units)
    console = _console(stderr=table_to_stderr(json_out, history_out))
    print_alignment(result, console, extras.get("truth"))
    print_sensor_axes(result, read.axes, console)
    if result.base is not None:
        console.print(result.base.summary(), highlight=False)
    for w in result.warnings:
        click.echo(f"rotalign: warning: {w.code}: {_one_line(w.message)}", err=True)
    if plot_dir is not None:
        from rotalign.plots import alignment_figures
        from rotalign.truth import simulation_truth

        truth = simulation_truth(data.meta)
        _save_plots(plot_dir, alignment_figures(result, data.theta, data.t, truth))
    if history_out is not None:
        _write_history(history_out, result)
    out = {**result.to_dict(), **extras}
    sensor_axes = sensor_axes_dict(result, read.axes)
    if sensor_axes is not None:
        out["sensor_axes"] = sensor_axes
    if segments:
        out["segments"] = segments[0]
    _write_json(json_out, out)
    return 3 if strict and result.warnings else 0


def _latency(text: str) -> float | str:
    if text.strip() == "auto":
        return "auto"
    try:
        value = float(text)
    except ValueError:
        raise ConfigError(f"--encoder-latency-s: expected seconds or auto, got {text!r}") from None
    if not math.isfinite(value):
        raise ConfigError(f"--encoder-latency-s: expected a finite number, got {text!r}")
    return value


def _write_history(path: Path, result: Any) -> None:
    import io

    import numpy as np

    table = result.history.table()
    cols = result.history.COLUMNS
    if path.suffix == ".npz" and str(path) != "-":
        buf = io.BytesIO()
        np.savez(buf, **{c: table[:, i] for i, c in enumerate(cols)})
        data = buf.getvalue()
    else:
        lines = [",".join(cols)] + [",".join(repr(float(x)) for x in row) for row in table]
        data = ("\n".join(lines) + "\n").encode()
    write_output(path, data, "--history")
