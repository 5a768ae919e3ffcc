"""Delimited text logs: rotalign's CSV, a user's CSV (``--columns``), KF-GINS IMU text.

- rotalign CSV (``.csv``, ``.csv.gz``, ``.tsv``, ``.txt``): header ``t,dthx,...`` or the
  PSINS alias; comma, semicolon, tab or blanks; other columns are skipped and reported.
- A user's CSV: the same, with ``ColumnMap`` naming the user's columns; ``time_units``
  scales t.
- KF-GINS IMU text: no header; per row t (s, seconds of GPS week accepted), Δθ x y z (rad),
  Δv x y z (m/s), axes front-right-down; blank- or comma-separated. Returned in those axes
  (``meta["axes"] = "frd"``); the caller maps them.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, BinaryIO

import numpy as np

from rotalign import _core
from rotalign._errors import ConfigError
from rotalign.io import ImuLog, atomic_write, meta_from_comments
from rotalign.readers._text import parse_text
from rotalign.readers.columns import ColumnMap
from rotalign.readers.warnings import IoWarning

__all__ = ["TIME_UNITS", "read_csv", "read_kfgins", "write_kfgins"]

TIME_UNITS: dict[str, float] = {"s": 1.0, "ms": 1e-3, "us": 1e-6, "ns": 1e-9}


def _scale_time(d: dict[str, Any], time_units: str) -> None:
    if time_units not in TIME_UNITS:
        raise ConfigError(
            f"--time-units: expected one of {', '.join(TIME_UNITS)}, got {time_units!r}"
        )
    k = TIME_UNITS[time_units]
    if k != 1.0:
        d["t"] *= k
        d["t_start"] *= k


def read_csv(
    path: Path, source: str, columns: ColumnMap | None = None, time_units: str = "s"
) -> tuple[ImuLog, list[IoWarning]]:
    """Read rotalign's CSV or a user's CSV (streamed; the text is never held whole).

    Parameters
    ----------
    path : pathlib.Path
        The file (plain or gzip).
    source : str
        Name for messages.
    columns : ColumnMap, optional
        The user's column names (rate columns are returned as they are; ``convert_log``
        turns them into increments).
    time_units : str
        Unit of the t column: ``s``, ``ms``, ``us`` or ``ns``.

    Returns
    -------
    ImuLog, list of IoWarning
        The samples and an ``ignored_columns`` warning when columns were skipped.
    """
    d = parse_text(path, source, names=None if columns is None else columns.names)
    _scale_time(d, time_units)
    meta = meta_from_comments(d["comments"])
    log = ImuLog(
        t=d["t"],
        dtheta=d["dtheta"],
        dv=d["dv"],
        theta=d["theta"],
        meta=meta,
        source=source,
        first_line=d["header_line"] + 1,
    )
    warnings: list[IoWarning] = []
    ignored = [c if c else "(unnamed index)" for c in d["ignored"]]
    if ignored:
        warnings.append(
            IoWarning(
                "ignored_columns",
                f"{source}: ignored column(s) {', '.join(ignored)}",
                {"columns": d["ignored"]},
            )
        )
    return log, warnings


def read_kfgins(path: Path, source: str, time_units: str = "s") -> tuple[ImuLog, list[IoWarning]]:
    """Read a KF-GINS IMU text file (t, Δθ, Δv; front-right-down; no header).

    Parameters
    ----------
    path : pathlib.Path
        The file.
    source : str
        Name for messages.
    time_units : str
        Unit of the time column (``s`` for KF-GINS).

    Returns
    -------
    ImuLog, list of IoWarning
        The samples in front-right-down axes (``meta["axes"] = "frd"``), no warnings.
    """
    d = parse_text(path, source, positions=[0, 1, 2, 3, 4, 5, 6])
    _scale_time(d, time_units)
    meta = {"format": "kf-gins", "axes": "frd", **meta_from_comments(d["comments"])}
    log = ImuLog(
        t=d["t"],
        dtheta=d["dtheta"],
        dv=d["dv"],
        meta=meta,
        source=source,
        first_line=d["header_line"] + 1,
    )
    return log, []


def write_kfgins(path: Path, log: ImuLog) -> Path:
    """Write a log as KF-GINS IMU text (front-right-down, blank-separated), atomically.

    Parameters
    ----------
    path : pathlib.Path
        Destination.
    log : ImuLog
        Samples in rotalign's layout (right-front-up); theta is not stored.

    Returns
    -------
    pathlib.Path
        The written path.
    """
    # RFU -> FRD: front = y, right = x, down = -z (exact: only swaps and a sign change).
    frd_th = np.column_stack([log.dtheta[:, 1], log.dtheta[:, 0], -log.dtheta[:, 2]])
    frd_dv = np.column_stack([log.dv[:, 1], log.dv[:, 0], -log.dv[:, 2]])
    data = _core.write_csv(log.t, frd_th, frd_dv, None, [], " ", False)

    def writer(fh: BinaryIO) -> None:
        fh.write(data)

    return atomic_write(path, writer)
