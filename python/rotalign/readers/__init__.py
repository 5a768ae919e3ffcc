"""Reading and writing every supported log format, chosen from the name, the content or a flag.

Formats (``FORMATS``): ``csv`` (rotalign's CSV, a user's CSV with a column map, ``.csv.gz``),
``npz``, ``hdf5``, ``kf-gins`` (KF-GINS IMU text), ``psins-imu`` (PSINS ``.imu`` counts),
``psins-mat`` (PSINS ``.mat``). See ``docs/formats.md``.

API
---
detect_format(path)
    The format of a file from its name and first bytes.
read_log(path, **options)
    The log alone, with no segment search (``read_input(...).log``); also ``rotalign.read_log``.
read_input(path, *, fmt=None, columns=None, time_units="s", axes=None, gyro_units=None,
accel_units=None, max_gap_samples=0, start_s=None, end_s=None)
    Read, convert to rotalign's layout, fill short gaps, cut the window and find the still,
    turning and disturbed spans. Returns a ``ReadResult`` (log, warnings, axes, format).
write_output(path, log, fmt=None)
    Write a log (rotalign's layout) in any format, atomically.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from rotalign._errors import ConfigError, LogError
from rotalign.io import DeclaredUnits, ImuLog, read_native, write_log
from rotalign.readers.axes import AxisMap, parse_axes
from rotalign.readers.columns import ColumnMap, parse_columns
from rotalign.readers.warnings import IoWarning, io_warnings
from rotalign.units import ACCEL_UNITS, GYRO_UNITS

__all__ = [
    "FORMATS",
    "AxisMap",
    "ColumnMap",
    "IoWarning",
    "ReadResult",
    "detect_format",
    "io_warnings",
    "parse_axes",
    "parse_columns",
    "read_log",
    "read_input",
    "write_output",
]

FORMATS: tuple[str, ...] = ("csv", "npz", "hdf5", "kf-gins", "psins-imu", "psins-mat")
#: The axes each format's file uses, when the format defines them.
_FORMAT_AXES = {"kf-gins": "frd"}
_BY_SUFFIX = {
    ".csv": "csv",
    ".tsv": "csv",
    ".npz": "npz",
    ".h5": "hdf5",
    ".hdf5": "hdf5",
    ".imu": "psins-imu",
    ".mat": "psins-mat",
}


@dataclass(frozen=True)
class ReadResult:
    """What ``read_input`` found.

    Attributes
    ----------
    log : ImuLog
        The samples in rotalign's layout (right-front-up increments, SI).
    warnings : list of IoWarning
        Header defaults, ignored columns, filled gaps, segments, disturbance bursts.
    axes : AxisMap
        The sensor-to-IMU mapping that was applied.
    fmt : str
        The format read.
    """

    log: ImuLog
    warnings: list[IoWarning] = field(default_factory=list)
    axes: AxisMap = field(default_factory=lambda: parse_axes("rfu"))
    fmt: str = "csv"


def _sniff_text(path: Path) -> str:
    from rotalign.readers._text import is_gzip

    if is_gzip(path):
        return "csv"
    with open(path, "rb") as fh:
        head = fh.read(4096)
    for raw in head.splitlines():
        line = raw.strip()
        if not line:
            continue
        if line.startswith(b"%"):
            return "psins-imu"
        if line.startswith(b"#"):
            continue
        fields = line.replace(b",", b" ").split()
        try:
            [float(f) for f in fields]
        except ValueError:
            return "csv"
        return "kf-gins" if len(fields) == 7 else "csv"
    return "csv"


def detect_format(path: str | os.PathLike[str]) -> str:
    """Return the format of ``path``: from the suffix, else from the first line.

    ``.txt`` and unknown suffixes are looked at: ``%`` comments mean a PSINS ``.imu``, a first
    row of seven numbers a KF-GINS file, anything else a CSV with a header.
    """
    p = Path(path)
    name = p.name.lower()
    for gz in (".csv.gz", ".tsv.gz", ".txt.gz"):
        if name.endswith(gz):
            return "csv"
    fmt = _BY_SUFFIX.get(p.suffix.lower())
    return fmt if fmt is not None else _sniff_text(p)


def _check_format(fmt: str | None, what: str) -> None:
    if fmt is not None and fmt not in FORMATS:
        raise ConfigError(f"{what}: expected one of {', '.join(FORMATS)}, got {fmt!r}")


def _read_raw(
    p: Path, source: str, fmt: str, columns: ColumnMap | None, time_units: str
) -> tuple[ImuLog, list[IoWarning]]:
    if columns is not None and fmt != "csv":
        raise ConfigError(f"--columns: only for CSV logs, not {fmt}")
    if time_units != "s" and fmt not in ("csv", "kf-gins"):
        raise ConfigError(f"--time-units: only for CSV and KF-GINS logs, not {fmt}")
    if fmt == "csv":
        from rotalign.readers.text import read_csv

        return read_csv(p, source, columns, time_units)
    if fmt == "kf-gins":
        from rotalign.readers.text import read_kfgins

        return read_kfgins(p, source, time_units)
    if fmt == "psins-imu":
        from rotalign.readers.psins import read_psins_imu

        return read_psins_imu(p, source)
    if fmt == "psins-mat":
        from rotalign.readers.psins import read_psins_mat

        return read_psins_mat(p, source)
    if fmt == "hdf5":
        from rotalign.readers.hdf5 import read_hdf5

        return read_hdf5(p, source)
    return read_native(p, source), []


def _resolve_units(
    columns: ColumnMap | None, gyro_units: str | None, accel_units: str | None
) -> tuple[str, str]:
    g_rate = columns is not None and columns.gyro_rate
    a_rate = columns is not None and columns.accel_rate
    g = gyro_units or ("rad/s" if g_rate else "rad")
    a = accel_units or ("m/s2" if a_rate else "m/s")
    if g in GYRO_UNITS and g_rate and not GYRO_UNITS[g][0]:
        raise ConfigError(f"--gyro-units: the columns wx..wz are rates, got the increment unit {g}")
    if a in ACCEL_UNITS and a_rate and not ACCEL_UNITS[a][0]:
        raise ConfigError(
            f"--accel-units: the columns fx..fz are rates, got the increment unit {a}"
        )
    return g, a


def read_input(
    path: str | os.PathLike[str],
    *,
    fmt: str | None = None,
    columns: str | ColumnMap | None = None,
    time_units: str = "s",
    axes: str | None = None,
    gyro_units: str | None = None,
    accel_units: str | None = None,
    max_gap_samples: int = 0,
    start_s: float | None = None,
    end_s: float | None = None,
    segments: bool = True,
) -> ReadResult:
    """Read a log of any format into rotalign's layout.

    Parameters
    ----------
    path : str or path-like
        The file.
    fmt : str, optional
        One of ``FORMATS`` (default: ``detect_format``).
    columns : str or ColumnMap, optional
        A user's CSV column names (``t=time,wx=gyro_x,...``).
    time_units : str
        Unit of the time column: ``s``, ``ms``, ``us``, ``ns``.
    axes : str, optional
        Sensor axes to IMU frame (``x=F,y=U,z=R``, ``rfu``, ``frd``, ``flu``); default the
        format's own (``frd`` for KF-GINS, else ``rfu``).
    gyro_units, accel_units : str, optional
        Units of the samples (see ``rotalign.convert``); default rad and m/s, or rad/s and
        m/s2 for rate columns.
    max_gap_samples : int
        Fill gaps of up to this many missing samples.
    start_s, end_s : float, optional
        Window, s from the log's start.
    segments : bool
        Whether to report still/turning spans and disturbance bursts.

    Returns
    -------
    ReadResult
        The log and what the reading found.
    """
    from rotalign.convert import convert_log
    from rotalign.readers.gaps import fill_gaps, select_window

    p = Path(path)
    source = str(path)
    _check_format(fmt, "--format")
    if not p.is_file():
        raise LogError(f"{source}: no such file")
    fmt = fmt or detect_format(p)
    cmap = parse_columns(columns) if isinstance(columns, str) else columns
    g, a = _resolve_units(cmap, gyro_units, accel_units)
    axis_map = parse_axes(axes or _FORMAT_AXES.get(fmt, "rfu"))
    log, warnings = _read_raw(p, source, fmt, cmap, time_units)
    log, filled = fill_gaps(log, max_gap_samples)
    warnings += filled
    log = select_window(log, start_s, end_s)
    log = convert_log(log, imu_frame=axis_map, gyro_units=g, accel_units=a)
    if axis_map.theta_sign < 0 and log.theta is not None:
        # The encoder turns with the table about up; a down sensor axis makes rotalign read
        # the angle as counted about it, which a user may not have meant.
        warnings.append(
            IoWarning(
                "theta_reversed",
                f"{source}: --imu-axes {axis_map.spec} puts a sensor axis down, so the encoder "
                "angle is read as counted about it and reversed to count counter-clockwise "
                "about up; if your encoder already counts counter-clockwise seen from above, "
                "add --theta-sign -1",
                {"axes": axis_map.spec},
            )
        )
    rates = (cmap is not None and cmap.gyro_rate, cmap is not None and cmap.accel_rate)
    log = replace(
        log,
        declared=DeclaredUnits(
            gyro_columns="wx..wz" if rates[0] else "dthx..dthz",
            gyro_units=g,
            accel_columns="fx..fz" if rates[1] else "dvx..dvz",
            accel_units=a,
        ),
    )
    if segments:
        from rotalign.readers.segments import find_segments

        warnings += find_segments(log)
    return ReadResult(log=log, warnings=warnings, axes=axis_map, fmt=fmt)


def write_output(
    path: str | os.PathLike[str], log: ImuLog, fmt: str | None = None
) -> list[IoWarning]:
    """Write ``log`` (rotalign's layout) as ``fmt`` (default from the name), atomically.

    Returns
    -------
    list of IoWarning
        ``dropped`` when the format cannot store the encoder angle.
    """
    p = Path(path)
    _check_format(fmt, "--to")
    fmt = fmt or _BY_SUFFIX.get(p.suffix.lower(), "csv")
    if (
        p.name.lower().endswith(".txt")
        and fmt == "csv"
        and _BY_SUFFIX.get(p.suffix.lower()) is None
    ):
        fmt = "kf-gins"
    warnings: list[IoWarning] = []
    if log.theta is not None and fmt in ("kf-gins", "psins-imu"):
        warnings.append(
            IoWarning("dropped", f"{p}: {fmt} has no encoder column: theta not written", {})
        )
    if fmt in ("csv", "npz"):
        if fmt == "npz" and p.suffix.lower() != ".npz":
            raise ConfigError(f"{p}: an npz output needs the .npz suffix")
        write_log(p, log)
    elif fmt == "kf-gins":
        from rotalign.readers.text import write_kfgins

        write_kfgins(p, log)
    elif fmt == "psins-imu":
        from rotalign.readers.psins import write_psins_imu

        write_psins_imu(p, log)
    elif fmt == "psins-mat":
        from rotalign.readers.psins import write_psins_mat

        write_psins_mat(p, log)
    else:
        from rotalign.readers.hdf5 import write_hdf5

        write_hdf5(p, log)
    return warnings


def read_log(path: str | os.PathLike[str], **options: Any) -> ImuLog:
    """Read an IMU log of any supported format into rotalign's layout.

    Parameters
    ----------
    path : str or path-like
        ``.csv`` (header ``t,dthx,dthy,dthz,dvx,dvy,dvz[,theta]`` or the PSINS alias
        ``t,wx,wy,wz,vx,vy,vz``; other columns skipped), the same gzip-compressed as
        ``.csv.gz``, ``.npz`` (arrays named as the CSV columns, plus an optional JSON
        ``meta``), HDF5, KF-GINS text, PSINS ``.imu`` or ``.mat`` (``docs/formats.md``).
    **options
        Keyword arguments of ``read_input`` (``fmt``, ``columns``,
        ``time_units``, ``axes``, ``gyro_units``, ``accel_units``, ``max_gap_samples``,
        ``start_s``, ``end_s``).

    Returns
    -------
    ImuLog
        The samples, with ``meta`` from the file's metadata.
    """
    return read_input(path, segments=False, **options).log
