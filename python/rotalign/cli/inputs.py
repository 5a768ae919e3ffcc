"""The command line's log-input options (shared by ``align`` and ``convert``) and their report.

``input_options`` adds ``--format``, ``--columns``, ``--time-units``, ``--imu-axes``,
``--imu-frame``, ``--accel-axes``, ``--gyro-units``, ``--accel-units``, ``--max-gap-samples``,
``--start-s`` and ``--end-s``; ``read_from_options`` pops them from a command's keyword
arguments and reads the log; ``report_warnings`` prints what the reader found;
``print_sensor_axes`` shows an alignment in the user's own sensor axes.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import replace
from pathlib import Path
from typing import Any, TypeVar

import click
import numpy as np
from rich.console import Console

from rotalign._errors import ConfigError
from rotalign.readers import (
    FORMATS,
    AxisMap,
    IoWarning,
    ReadResult,
    io_warnings,
    parse_axes,
    read_input,
)
from rotalign.readers.text import TIME_UNITS

__all__ = [
    "input_options",
    "print_sensor_axes",
    "read_from_options",
    "report_warnings",
    "sensor_attitude",
    "sensor_axes_dict",
]

F = TypeVar("F", bound=Callable[..., Any])

_OPTIONS = (
    click.option(
        "--format",
        "in_format",
        type=click.Choice(FORMATS),
        help="Input format [from the name and content].",
    ),
    click.option(
        "--columns",
        help="A CSV's own column names, e.g. t=time,wx=gyro_x,...,fz=accel_z[,theta=enc] "
        "(dthx..dvz increments, wx..wz and fx..fz rates); other columns are ignored.",
    ),
    click.option(
        "--time-units",
        type=click.Choice(tuple(TIME_UNITS)),
        default="s",
        show_default=True,
        help="Unit of the time column.",
    ),
    click.option(
        "--imu-axes",
        help="Sensor axes to the IMU frame (R/L, F/B, U/D; U = turntable axis), e.g. "
        "x=F,y=U,z=R, or rfu|frd|flu [rfu; frd for KF-GINS]. Left-handed is refused.",
    ),
    click.option(
        "--imu-frame",
        type=click.Choice(["rfu", "frd", "flu"]),
        help="Shorthand of --imu-axes: right-front-up, forward-right-down, forward-left-up.",
    ),
    click.option(
        "--accel-axes",
        help="The accelerometer triad's own axes when they differ from the gyros' "
        "(--imu-axes), same form, e.g. x=L,y=B,z=U for accelerometers whose x, y run "
        "against the gyros' [as --imu-axes].",
    ),
    click.option(
        "--gyro-units",
        type=click.Choice(["rad", "deg", "rad/s", "deg/s", "deg/h"]),
        help="Gyro columns: increments (rad, deg) or interval-mean rates (rad/s, deg/s, "
        "deg/h) [rad; rad/s for wx..wz].",
    ),
    click.option(
        "--accel-units",
        type=click.Choice(["m/s", "g*s", "m/s2", "g"]),
        help="Accelerometer columns: increments (m/s, g*s) or interval-mean rates (m/s2, g) "
        "[m/s; m/s2 for fx..fz].",
    ),
    click.option(
        "--max-gap-samples",
        type=click.IntRange(0, None),
        default=0,
        show_default=True,
        help="Fill gaps of up to N missing samples by splitting the next increment.",
    ),
    click.option("--start-s", type=float, help="Window start, s from the log's start."),
    click.option("--end-s", type=float, help="Window end, s from the log's start."),
)
_KEYS = (
    "in_format",
    "columns",
    "time_units",
    "imu_axes",
    "imu_frame",
    "accel_axes",
    "gyro_units",
    "accel_units",
    "max_gap_samples",
    "start_s",
    "end_s",
)


def input_options(f: F) -> F:
    """Decorate a command with the log-input options."""
    for d in reversed(_OPTIONS):
        f = d(f)
    return f


def read_from_options(path: Path, opts: dict[str, Any], *, segments: bool = True) -> ReadResult:
    """Pop the input options from ``opts`` and read ``path``.

    Parameters
    ----------
    path : pathlib.Path
        The log.
    opts : dict
        The command's keyword arguments (the input options are removed).
    segments : bool
        Whether to look for still/turning spans and disturbance bursts.

    Returns
    -------
    ReadResult
        The log in rotalign's layout and the reader's warnings.
    """
    o = {k: opts.pop(k) for k in _KEYS}
    for k in ("start_s", "end_s"):
        if o[k] is not None and not math.isfinite(o[k]):
            raise ConfigError(f"--{k.replace('_', '-')}: expected a finite number, got {o[k]}")
    axes, frame = o["imu_axes"], o["imu_frame"]
    if axes is not None and frame is not None:
        raise ConfigError("--imu-axes and --imu-frame: give one (--imu-frame is a shorthand)")
    read = read_input(
        path,
        fmt=o["in_format"],
        columns=o["columns"],
        time_units=o["time_units"],
        axes=axes if axes is not None else frame,
        gyro_units=o["gyro_units"],
        accel_units=o["accel_units"],
        max_gap_samples=o["max_gap_samples"],
        start_s=o["start_s"],
        end_s=o["end_s"],
        segments=segments,
    )
    return _accel_axes(read, o["accel_axes"])


def _accel_axes(read: ReadResult, spec: str | None) -> ReadResult:
    """Re-map the accelerometer triad by its own axes (``--accel-axes``), if given.

    The reader mapped both triads by the gyros' axes M_g: dv_imu = M_g dv_s. The
    accelerometers' own M_a gives M_a dv_s = M_a M_g^T dv_imu.
    """
    if spec is None:
        return read
    try:
        axes = parse_axes(spec)
    except ConfigError as e:
        # The parser names --imu-axes; this mapping came from --accel-axes.
        raise ConfigError(str(e).replace("--imu-axes", "--accel-axes", 1)) from None
    remap = axes.to_imu @ read.axes.to_imu.T
    log = read.log
    meta = {**log.meta, "accel_axes": axes.spec}
    return replace(read, log=replace(log, dv=log.dv @ remap.T, meta=meta))


def report_warnings(warnings: list[IoWarning]) -> list[str]:
    """Print each warning as ``rotalign: warning: ...`` on stderr; return the lines."""
    lines = io_warnings(warnings)
    for line in lines:
        click.echo(f"rotalign: warning: {line}", err=True)
    return lines


def _dcm(heading_deg: float, pitch_deg: float, roll_deg: float) -> np.ndarray:
    # PSINS a2mat with yaw = -heading: C_b^n = Rz(yaw) Rx(pitch) Ry(roll), n = ENU.
    y, p, r = np.radians([-heading_deg, pitch_deg, roll_deg])
    rz = np.array([[np.cos(y), -np.sin(y), 0], [np.sin(y), np.cos(y), 0], [0, 0, 1]])
    rx = np.array([[1, 0, 0], [0, np.cos(p), -np.sin(p)], [0, np.sin(p), np.cos(p)]])
    ry = np.array([[np.cos(r), 0, np.sin(r)], [0, 1, 0], [-np.sin(r), 0, np.cos(r)]])
    return rz @ rx @ ry


def _euler(c: np.ndarray) -> tuple[float, float, float]:
    # PSINS m2att: pitch = asin(C32), roll = atan2(-C31, C33), yaw = atan2(-C12, C22).
    pitch = math.degrees(math.asin(max(-1.0, min(1.0, float(c[2, 1])))))
    roll = math.degrees(math.atan2(-float(c[2, 0]), float(c[2, 2])))
    yaw = math.degrees(math.atan2(-float(c[0, 1]), float(c[1, 1])))
    return (-yaw) % 360.0, pitch, roll


def sensor_attitude(
    heading_deg: float, pitch_deg: float, roll_deg: float, axes: AxisMap
) -> tuple[float, float, float]:
    """Return the PSINS Euler angles (heading, pitch, roll, deg) of the sensor triad itself.

    The IMU attitude C_b^n maps to the sensor triad as C_s^n = C_b^n M (v_b = M v_s).
    """
    return _euler(_dcm(heading_deg, pitch_deg, roll_deg) @ axes.to_imu)


def sensor_axes_dict(result: Any, axes: AxisMap) -> dict[str, Any] | None:
    """Return the attitude and triad estimates in the user's sensor axes (None for RFU).

    Keys: ``axes`` (the mapping), ``heading_deg``, ``pitch_deg``, ``roll_deg`` (PSINS Euler
    angles of the sensor triad) and ``estimates`` (``{name: {"value", "sigma"}}`` on sensor
    x, y, z; a sigma moves with its axis, as the mapping only permutes and negates).
    """
    if axes.is_identity:
        return None
    from rotalign.axes import estimates_in_user_axes, from_axis_map

    a = result.imu
    h, p, r = sensor_attitude(a.heading_deg, a.pitch_deg, a.roll_deg, axes)
    # The vector estimates in the sensor's axes: the one conversion the JSON's
    # ``estimates_user_axes`` also uses.
    user = estimates_in_user_axes(result.estimates, from_axis_map(axes))
    est = {k: v for k, v in user.items() if isinstance(v, dict)}
    return {"axes": axes.spec, "heading_deg": h, "pitch_deg": p, "roll_deg": r, "estimates": est}


def print_sensor_axes(result: Any, axes: AxisMap, console: Console) -> None:
    """Print the IMU attitude and the triad estimates in the user's sensor axes."""
    d = sensor_axes_dict(result, axes)
    if d is None:
        return
    console.print(
        f"In the sensor's own axes ({d['axes']}): triad heading {d['heading_deg']:.6f} deg, "
        f"pitch {d['pitch_deg']:.6f} deg, roll {d['roll_deg']:.6f} deg (PSINS Euler of the "
        f"sensor axes)"
    )
    for name, e in d["estimates"].items():
        pairs = zip(e["value"], e["sigma"], strict=True)
        console.print(
            f"  {name} (sensor x, y, z): " + ", ".join(f"{x:.4g} ± {s:.2g}" for x, s in pairs)
        )
