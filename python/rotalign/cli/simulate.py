"""``rotalign simulate``: write a simulated IMU log (still or swaying carrier)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import click

from rotalign._errors import ConfigError
from rotalign.cli.common import (
    FINITE,
    _checked_output,
    _examples,
    _positive,
    _stack,
    attitude_options,
    log_options,
    scheme_options,
    scheme_spec,
    sea_options,
    sensor_option,
    site_options,
)
from rotalign.io import write_log

__all__ = ["simulate"]


def _checked_log_out(ctx: click.Context, param: click.Parameter, value: Path | None) -> Any:
    # A log is a file (CSV or NPZ with metadata), never stdout.
    if value is not None and str(value) == "-":
        raise ConfigError("--out: expected a file name (a log is not written to stdout)")
    return _checked_output(ctx, param, value)


# simulate's fault options and their defaults (an exact encoder, an IMU square on its axis).
_FAULT_DEFAULTS: dict[str, float] = {
    "encoder_sign": 1,
    "encoder_scale": 1.0,
    "encoder_latency_s": 0.0,
    "encoder_lsb_arcsec": 0.0,
    "encoder_offset_arcsec": 0.0,
    "axis_tilt_x_arcsec": 0.0,
    "axis_tilt_y_arcsec": 0.0,
}


fault_options = _stack(
    click.option(
        "--encoder-sign",
        type=click.Choice(["1", "-1"]),
        default="1",
        show_default=True,
        callback=lambda _c, _p, v: int(v),
        help="Encoder sense: -1 logs the angle counting the other way.",
    ),
    click.option(
        "--encoder-scale",
        type=FINITE,
        default=1.0,
        show_default=True,
        help="Encoder scale factor (1 = exact; 57.29578 logs degrees).",
    ),
    click.option(
        "--encoder-latency-s",
        type=FINITE,
        default=0.0,
        show_default=True,
        help="Encoder latency, s: the logged angle is the true angle this long before.",
    ),
    click.option(
        "--encoder-lsb-arcsec",
        type=FINITE,
        default=0.0,
        show_default=True,
        help="Encoder quantisation step, arcsec (0 = off).",
    ),
    click.option(
        "--encoder-offset-arcsec",
        type=FINITE,
        default=0.0,
        show_default=True,
        help="Encoder zero offset, arcsec.",
    ),
    click.option(
        "--axis-tilt-x-arcsec",
        type=FINITE,
        default=0.0,
        show_default=True,
        help="IMU tilt on the table about x, arcsec: C_p^b = Rz(theta) Rx(tx) Ry(ty).",
    ),
    click.option(
        "--axis-tilt-y-arcsec",
        type=FINITE,
        default=0.0,
        show_default=True,
        help="IMU tilt on the table about y, arcsec.",
    ),
)


def _faults(values: dict[str, Any]) -> tuple[Any, tuple[float, float]]:
    """Return simulate's ``EncoderErrors`` and axis tilt (arcsec) from the fault options."""
    from rotalign.sim import EncoderErrors

    encoder = EncoderErrors(
        sign=values["encoder_sign"],
        scale=values["encoder_scale"],
        latency_s=values["encoder_latency_s"],
        lsb_arcsec=values["encoder_lsb_arcsec"],
        offset_arcsec=values["encoder_offset_arcsec"],
    )
    return encoder, (values["axis_tilt_x_arcsec"], values["axis_tilt_y_arcsec"])


def _command_line(scheme: str, opts: dict[str, Any], fixed: dict[str, Any]) -> str:
    """Return the simulate command that reproduces a log (without --out: logs compare equal)."""
    from rotalign.config import SCHEME_OPTIONS

    parts = ["rotalign", "simulate", "--scheme", scheme]
    for k in SCHEME_OPTIONS:
        if opts.get(k) is not None:
            parts += ["--" + k.replace("_", "-"), str(opts[k])]
    for k, v in fixed.items():
        parts += ["--" + k.replace("_", "-"), str(v)]
    return " ".join(parts)


@click.command(
    epilog=_examples(
        "rotalign simulate --scheme improved --sensor paper --duration-s 120 --out sim.csv",
        "rotalign simulate --sensor paper --duration-s 120 --sea calm --seed 2 --out calm.csv",
    )
)
@scheme_options
@log_options
@site_options
@attitude_options
@sensor_option("ideal")
@click.option(
    "--seed",
    type=click.IntRange(0, 2**64 - 1),
    default=0,
    show_default=True,
    help="Seed of every random error term (recorded in the log).",
)
@click.option(
    "--out",
    "out",
    required=True,
    type=click.Path(dir_okay=False, path_type=Path),
    callback=_checked_log_out,
    help="Output log: .csv (t,dthx,dthy,dthz,dvx,dvy,dvz,theta) or .npz.",
)
@fault_options
@sea_options
def simulate(
    scheme: str,
    duration_s: float,
    imu_rate_hz: float,
    lat_deg: float,
    height_m: float,
    heading_deg: float,
    pitch_deg: float,
    roll_deg: float,
    sensor: str,
    seed: int,
    out: Path,
    sea: str | None,
    motion_lever: tuple[float, float, float],
    **opts: Any,
) -> None:
    """Simulate a still or swaying carrier whose IMU turns by a scheme, and write the log.

    The log holds increments over each interval in the IMU frame (right-front-up, rad and m/s)
    and the encoder angle theta (rad); the seed, command, versions, scheme, sensor, encoder
    errors, axis tilt and the truth at the last sample are recorded as metadata.
    """
    from rotalign.sim import simulate as simulate_log

    faults = {k: opts.pop(k) for k in _FAULT_DEFAULTS}
    encoder, tilt = _faults(faults)

    _positive("--duration-s", duration_s)
    _positive("--imu-rate-hz", imu_rate_hz)
    spec = scheme_spec(scheme, opts)
    fixed = {
        "duration_s": duration_s,
        "imu_rate_hz": imu_rate_hz,
        "lat_deg": lat_deg,
        "height_m": height_m,
        "heading_deg": heading_deg,
        "pitch_deg": pitch_deg,
        "roll_deg": roll_deg,
        "sensor": sensor,
        "seed": seed,
        **{k: v for k, v in faults.items() if v != _FAULT_DEFAULTS[k]},
    }
    if sea is not None:
        fixed["sea"] = sea
    if sea is not None or motion_lever != (0.0, 0.0, 0.0):
        fixed["lever_arm_to_motion_centre_m"] = " ".join(f"{x:g}" for x in motion_lever)
    log = simulate_log(
        spec,
        lat_deg=lat_deg,
        height_m=height_m,
        heading_deg=heading_deg,
        pitch_deg=pitch_deg,
        roll_deg=roll_deg,
        rate_hz=imu_rate_hz,
        duration_s=duration_s,
        sensor=sensor,
        seed=seed,
        encoder=encoder,
        axis_tilt_arcsec=tilt,
        sea=sea,
        lever_arm_to_motion_centre_m=motion_lever,
    )
    write_log(out, log, {"command": _command_line(scheme, opts, fixed)})
    click.echo(
        f"wrote {out}: {len(log)} samples, {duration_s:g} s at {imu_rate_hz:g} Hz, "
        f"scheme {log.meta['scheme']['name']}, sensor {sensor}, seed {seed}"
    )
