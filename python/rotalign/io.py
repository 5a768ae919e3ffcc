"""IMU logs: the one in-memory layout, CSV/NPZ reading and atomic writing, and validation.

Layout (declared once, in ``COLUMNS``): sample k covers the interval (t[k-1], t[k]]; the
increments are in the IMU frame p (x right, y front, z up), SI.

====== ========= ===== =================================================
column array     unit  meaning
====== ========= ===== =================================================
t      t (n,)    s     end of the sample interval
dthx.. dtheta    rad   angle increments (n, 3)
dvx..  dv        m/s   velocity increments (n, 3)
theta  theta     rad   encoder angle at t (optional)
====== ========= ===== =================================================

API
---
ImuLog
    Frozen dataclass of the arrays plus ``meta`` (dict), ``source``, ``first_line`` and
    ``declared`` (how the reader was told the samples' units, for messages).
DeclaredUnits
    The gyro and accelerometer columns and units a log was read with.
read_native(path, source)
    Read rotalign's ``.npz`` layout.
atomic_write(path, writer)
    The atomic file write used for every output.
write_log(path, log, meta=None)
    Write atomically (temporary file in the same directory, then ``os.replace``); metadata
    goes to ``# key = <json>`` comment lines or the npz ``meta`` entry. Same input, same bytes.
validate_log(log, source=None, ...)
    Reject logs that are broken or implausible for a still carrier, in one ``LogError`` line.
"""

from __future__ import annotations

import json
import os
import re
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, BinaryIO

import numpy as np

from rotalign import _core
from rotalign import units as u
from rotalign._errors import LogError
from rotalign.fmt import sig

__all__ = [
    "COLUMNS",
    "UNITS",
    "DeclaredUnits",
    "ImuLog",
    "atomic_write",
    "meta_from_comments",
    "read_native",
    "validate_log",
    "write_log",
]

COLUMNS: tuple[str, ...] = ("t", "dthx", "dthy", "dthz", "dvx", "dvy", "dvz", "theta")
UNITS: dict[str, str] = {
    "t": "s",
    "dthx": "rad",
    "dthy": "rad",
    "dthz": "rad",
    "dvx": "m/s",
    "dvy": "m/s",
    "dvz": "m/s",
    "theta": "rad",
}
_META_LINE = re.compile(r"^([A-Za-z_][\w.-]*) = (.*)$")
_NPZ_EPOCH = (1980, 1, 1, 0, 0, 0)


@dataclass(frozen=True)
class DeclaredUnits:
    """The columns and units a log's samples were read with, so that a refusal can say them.

    Attributes
    ----------
    gyro_columns, accel_columns : str
        ``dthx..dthz`` / ``dvx..dvz`` (increments) or ``wx..wz`` / ``fx..fz`` (rates).
    gyro_units, accel_units : str
        A key of ``rotalign.units.GYRO_UNITS`` / ``ACCEL_UNITS``.
    """

    gyro_columns: str = "dthx..dthz"
    gyro_units: str = "rad"
    accel_columns: str = "dvx..dvz"
    accel_units: str = "m/s"


@dataclass(frozen=True, eq=False)
class ImuLog:
    """IMU samples: increments over (t[k-1], t[k]] in the IMU frame (right-front-up), SI.

    Attributes
    ----------
    t : numpy.ndarray
        (n,) end time of each interval, s.
    dtheta : numpy.ndarray
        (n, 3) angle increments, rad.
    dv : numpy.ndarray
        (n, 3) velocity increments, m/s.
    theta : numpy.ndarray or None
        (n,) encoder angle at t, rad, when known.
    meta : dict
        Metadata (seed, command, versions, scheme, sensor ...), JSON-serialisable.
    source : str
        Where the log came from (a file name), for messages.
    first_line : int or None
        Line number of sample 0 in a text file (None for binary formats).
    declared : DeclaredUnits
        The columns and units the samples were read with (rotalign's own layout by default).
    """

    t: np.ndarray
    dtheta: np.ndarray
    dv: np.ndarray
    theta: np.ndarray | None = None
    meta: dict[str, Any] = field(default_factory=dict)
    source: str = ""
    first_line: int | None = None
    declared: DeclaredUnits = field(default_factory=DeclaredUnits)

    def __post_init__(self) -> None:
        """Check shapes and coerce the arrays to contiguous float64."""
        t = np.ascontiguousarray(self.t, dtype=float)
        n = t.shape[0] if t.ndim == 1 else -1
        if n < 0:
            raise LogError(f"{self.source or 'log'}: t: expected shape (n,), got {t.shape}")
        object.__setattr__(self, "t", t)
        for name in ("dtheta", "dv"):
            a = np.ascontiguousarray(getattr(self, name), dtype=float)
            if a.shape != (n, 3):
                raise LogError(
                    f"{self.source or 'log'}: {name}: expected shape ({n}, 3), got {a.shape}"
                )
            object.__setattr__(self, name, a)
        if self.theta is not None:
            th = np.ascontiguousarray(self.theta, dtype=float)
            if th.shape != (n,):
                raise LogError(
                    f"{self.source or 'log'}: theta: expected shape ({n},), got {th.shape}"
                )
            object.__setattr__(self, "theta", th)

    def __len__(self) -> int:
        """Return the number of samples."""
        return int(self.t.shape[0])

    @property
    def duration_s(self) -> float:
        """Covered time, s: last t minus first t plus one median interval."""
        if len(self) < 2:
            return 0.0
        return float(self.t[-1] - self.t[0] + np.median(np.diff(self.t)))

    def where(self, row: int) -> str:
        """Name sample ``row`` (0-based) for a message: ``FILE line L`` or ``FILE row R``."""
        src = self.source or "log"
        if self.first_line is not None:
            return f"{src} line {self.first_line + row}"
        return f"{src} row {row}"


def meta_from_comments(comments: list[str]) -> dict[str, Any]:
    """``key = <json>`` comments to ``meta[key]``; the others to ``meta["comments"]``."""
    meta: dict[str, Any] = {}
    free: list[str] = []
    for c in comments:
        m = _META_LINE.match(c)
        if m:
            try:
                meta[m.group(1)] = json.loads(m.group(2))
                continue
            except json.JSONDecodeError:
                pass
        free.append(c)
    if free:
        meta["comments"] = free
    return meta


def _comments_from_meta(meta: dict[str, Any]) -> list[str]:
    lines: list[str] = []
    for key, value in meta.items():
        if key == "comments" and isinstance(value, list):
            lines.extend(str(v) for v in value)
        else:
            lines.append(f"{key} = {json.dumps(value, sort_keys=True, separators=(',', ':'))}")
    return lines


def read_native(path: Path, source: str) -> ImuLog:
    """Read rotalign's ``.npz`` layout (arrays named as the CSV columns, JSON ``meta``)."""
    import zipfile  # here and below on use: a CSV alignment needs none of zip, gzip, tempfile

    try:
        z = np.load(path, allow_pickle=False)
    except (ValueError, OSError, zipfile.BadZipFile) as e:
        raise LogError(f"{source}: not a readable .npz file ({e})") from None
    with z:
        names = set(z.files)
        cols: dict[str, np.ndarray] = {}
        expected = "t,dthx,dthy,dthz,dvx,dvy,dvz[,theta]"
        for c in COLUMNS:
            if c in names:
                cols[c] = np.asarray(z[c], dtype=float)
            elif c != "theta":
                raise LogError(f"{source}: missing array {c} (expected arrays {expected})")
        unknown = sorted(names - set(COLUMNS) - {"meta"})
        if unknown:
            raise LogError(f"{source}: unknown array '{unknown[0]}' (expected arrays {expected})")
        n = cols["t"].shape[0] if cols["t"].ndim == 1 else -1
        for c, a in cols.items():
            if a.shape != (n,):
                raise LogError(f"{source}: array {c}: expected shape ({max(n, 0)},), got {a.shape}")
        meta: dict[str, Any] = {}
        if "meta" in names:
            try:
                meta = json.loads(str(z["meta"]))
            except json.JSONDecodeError:
                raise LogError(f"{source}: meta: expected a JSON text") from None
    return ImuLog(
        t=cols["t"],
        dtheta=np.column_stack([cols["dthx"], cols["dthy"], cols["dthz"]]),
        dv=np.column_stack([cols["dvx"], cols["dvy"], cols["dvz"]]),
        theta=cols.get("theta"),
        meta=meta,
        source=source,
    )


def _npz_bytes_to(fh: Any, log: ImuLog, meta: dict[str, Any]) -> None:
    # A zip written entry by entry with a fixed timestamp: np.savez stamps the current time,
    # which would make identical logs differ.
    arrays: dict[str, np.ndarray] = {"t": log.t}
    for i, c in enumerate(("dthx", "dthy", "dthz")):
        arrays[c] = np.ascontiguousarray(log.dtheta[:, i])
    for i, c in enumerate(("dvx", "dvy", "dvz")):
        arrays[c] = np.ascontiguousarray(log.dv[:, i])
    if log.theta is not None:
        arrays["theta"] = log.theta
    import zipfile

    arrays["meta"] = np.array(json.dumps(meta, sort_keys=True))
    with zipfile.ZipFile(fh, "w", compression=zipfile.ZIP_STORED, allowZip64=True) as zf:
        for name, a in arrays.items():
            info = zipfile.ZipInfo(f"{name}.npy", date_time=_NPZ_EPOCH)
            with zf.open(info, "w", force_zip64=True) as f:
                np.lib.format.write_array(f, a, allow_pickle=False)


def _umask() -> int:
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def atomic_write(path: str | os.PathLike[str], writer: Callable[[BinaryIO], Any]) -> Path:
    """Write a file atomically: a temporary file in the same directory, then ``os.replace``.

    Readers see the old file or the complete new one, never a part; on any failure the
    temporary file is removed. The file gets the usual permissions (0666 less the umask).

    Parameters
    ----------
    path : str or path-like
        Destination.
    writer : callable
        Called with the open binary file.

    Returns
    -------
    pathlib.Path
        The written path.
    """
    p = Path(path)
    import tempfile

    fd, tmp = tempfile.mkstemp(prefix=f".{p.name}.", suffix=".tmp", dir=p.parent)
    try:
        with os.fdopen(fd, "wb") as fh:
            writer(fh)
            fh.flush()
            os.fsync(fh.fileno())
        os.chmod(tmp, 0o666 & ~_umask())
        os.replace(tmp, p)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return p


def write_log(
    path: str | os.PathLike[str], log: ImuLog, meta: dict[str, Any] | None = None
) -> Path:
    """Write a log atomically: never a half-written file, even on failure.

    Parameters
    ----------
    path : str or path-like
        Destination; ``.npz`` writes arrays, anything else the CSV text format (gzip-compressed
        when the name ends in ``.gz``).
    log : ImuLog
        The samples.
    meta : dict, optional
        Metadata merged over ``log.meta`` (JSON-serialisable values).

    Returns
    -------
    pathlib.Path
        The written path.
    """
    p = Path(path)
    merged = {**log.meta, **(meta or {})}
    if p.suffix.lower() == ".npz":

        def writer(fh: Any) -> None:
            _npz_bytes_to(fh, log, merged)
    else:
        data = _core.write_csv(log.t, log.dtheta, log.dv, log.theta, _comments_from_meta(merged))
        if p.name.lower().endswith(".gz"):
            # mtime 0 and no file name: same log, same bytes.
            import gzip

            data = gzip.compress(data, mtime=0)

        def writer(fh: Any) -> None:
            fh.write(data)

    return atomic_write(p, writer)


def _other_unit(
    table: dict[str, tuple[bool, float]], declared: str, si_value: float, lo: float, hi: float
) -> tuple[str, float] | None:
    """Return the unit of the declared kind (rate or increment) putting the samples in range.

    ``si_value`` is what the samples give when read in ``declared``; read in another unit of
    the same kind they give ``si_value / scale(declared) * scale(other)``, returned with it.
    """
    is_rate, scale = table.get(declared, (False, 1.0))
    for name, (rate, other) in table.items():
        value = si_value / scale * other
        if name != declared and rate == is_rate and lo <= value <= hi:
            return name, value
    return None


def _units_advice(
    table: dict[str, tuple[bool, float]],
    declared: str,
    columns: str,
    option: str,
    si_value: float,
    plausible: tuple[float, float],
    shown: Callable[[float], str],
) -> str:
    """Say how the columns were read and, when another unit of their kind fits, which."""
    better = _other_unit(table, declared, si_value, *plausible)
    read_as = f"the {columns} columns were read as {declared}"
    if better is None:
        return f"{read_as}; check the columns (--columns) and {option}"
    unit, value = better
    return f"{read_as}; in {unit} they give {shown(value)}: use {option} {unit}"


def _time_resolution_hint(t: np.ndarray, repeated: bool) -> str:
    """Explain equal or backward time stamps that come from the file, not the logger."""
    if np.array_equal(t.astype(np.float32).astype(float), t):
        k = int(np.argmax(np.abs(t)))
        step = float(np.spacing(np.float32(t[k])))
        return (
            f"; every t is a float32 value (resolution {sig(step, 3)} s at t = {sig(t[k], 6)} s):"
            " store the time column as float64 or print it with more digits"
        )
    return "; a repeated record, or too few digits in the time column?" if repeated else ""


def validate_log(
    log: ImuLog,
    source: str | None = None,
    *,
    max_rate_dps: float = 1000.0,
    still: bool = True,
    f_mean_range_mps2: tuple[float, float] = (9.0, 10.6),
    max_f_g: float = 3.0,
    min_duration_s: float = 10.0,
    min_samples: int = 100,
    gap_factor: float = 1.5,
) -> ImuLog:
    """Check that a log is usable for alignment; raise one ``LogError`` line if not.

    Checks, in order: non-finite values; too few samples or too short; duplicated or
    non-increasing timestamps; gaps (an interval above ``gap_factor`` times the median);
    angular rates above ``max_rate_dps`` (a turntable turns at tens of deg/s); and, for a
    ``still`` carrier, single samples with specific force above ``max_f_g`` g and a mean
    specific force outside ``f_mean_range_mps2`` (local gravity is 9.78-9.83 m/s^2).

    Parameters
    ----------
    log : ImuLog
        The samples.
    source : str, optional
        Name for messages (default ``log.source``).
    max_rate_dps : float
        Largest plausible angular rate, deg/s.
    still : bool
        Whether the carrier is still (enables the specific-force checks).
    f_mean_range_mps2 : tuple of float
        Accepted range of the mean abs(f), m/s^2.
    max_f_g : float
        Largest plausible single-sample abs(f), in g (9.80665 m/s^2).
    min_duration_s : float
        Shortest usable log, s.
    min_samples : int
        Fewest usable samples.
    gap_factor : float
        Largest interval as a multiple of the median interval.

    Returns
    -------
    ImuLog
        The same log (for chaining).
    """
    if source is not None:
        log = replace(log, source=source)
    src = log.source or "log"
    cols = {
        "t": log.t[:, None],
        "dthx": log.dtheta[:, :1],
        "dthy": log.dtheta[:, 1:2],
        "dthz": log.dtheta[:, 2:],
        "dvx": log.dv[:, :1],
        "dvy": log.dv[:, 1:2],
        "dvz": log.dv[:, 2:],
    }
    if log.theta is not None:
        cols["theta"] = log.theta[:, None]
    # One pass over the contiguous arrays; the per-column search runs only on failure.
    arrays = [log.t, log.dtheta, log.dv] + ([log.theta] if log.theta is not None else [])
    all_finite = all(bool(np.isfinite(a).all()) for a in arrays)
    bad_rows = (
        []
        if all_finite
        else [
            (int(np.argmax(~np.isfinite(a[:, 0]))), c)
            for c, a in cols.items()
            if not np.isfinite(a).all()
        ]
    )
    if bad_rows:
        row, c = min(bad_rows)
        value = float(cols[c][row, 0])
        raise LogError(f"{log.where(row)}, column {c}: expected a finite number, got {value}")
    n = len(log)
    if n < min_samples or log.duration_s < min_duration_s:
        raise LogError(
            f"{src}: {n} samples over {log.duration_s:.6g} s (expected at least "
            f"{min_samples} samples and {min_duration_s:g} s)"
        )
    dt = np.diff(log.t)
    nonpos = np.flatnonzero(dt <= 0.0)
    if nonpos.size:
        k = int(nonpos[0]) + 1
        t, tp = float(log.t[k]), float(log.t[k - 1])
        hint = _time_resolution_hint(log.t, repeated=t == tp)
        if t == tp:
            raise LogError(
                f"{log.where(k)}: duplicated timestamp t = {sig(t, 15)} s (expected strictly "
                f"increasing t{hint})"
            )
        raise LogError(
            f"{log.where(k)}: t = {sig(t, 15)} s is before the previous sample's t = "
            f"{sig(tp, 15)} s (expected strictly increasing t{hint})"
        )
    med = float(np.median(dt))
    gaps = np.flatnonzero(dt > gap_factor * med)
    if gaps.size:
        k = int(gaps[0]) + 1
        raise LogError(
            f"{log.where(k)}: gap of {dt[k - 1]:.6g} s before t = {sig(float(log.t[k]), 15)} s "
            f"(expected intervals of about {med:.6g} s, at most {gap_factor:g}x that)"
        )
    h = np.concatenate([[med], dt])
    rate = np.sqrt(np.einsum("ij,ij->i", log.dtheta, log.dtheta)) / h
    k = int(np.argmax(rate))
    if np.degrees(rate[k]) > max_rate_dps:
        d = log.declared
        advice = _units_advice(
            u.GYRO_UNITS,
            d.gyro_units,
            d.gyro_columns,
            "--gyro-units",
            float(rate[k]),
            (0.0, max_rate_dps * u.DEG_PER_S),
            lambda w: f"{sig(w / u.DEG_PER_S, 3)} deg/s",
        )
        raise LogError(
            f"{log.where(k)}: |omega| = {np.degrees(rate[k]):.6g} deg/s (expected at "
            f"most {max_rate_dps:g} deg/s for a turntable): {advice}"
        )
    if still:
        g0 = _core.STANDARD_GRAVITY
        f = np.sqrt(np.einsum("ij,ij->i", log.dv, log.dv)) / h
        k = int(np.argmax(f))
        lo, hi = f_mean_range_mps2
        mean_f = float(np.mean(f))
        d = log.declared

        def accel_advice() -> str:
            # The mean over the log says the unit; one sample's spike does not.
            return _units_advice(
                u.ACCEL_UNITS,
                d.accel_units,
                d.accel_columns,
                "--accel-units",
                mean_f,
                (lo, hi),
                lambda x: f"a mean |f| of {sig(x, 4)} m/s^2",
            )

        if f[k] > max_f_g * g0:
            raise LogError(
                f"{log.where(k)}: |f| = {f[k]:.6g} m/s^2 = {f[k] / g0:.3g} g "
                f"(expected at most {max_f_g:g} g on a still carrier): {accel_advice()}"
            )
        if not lo <= mean_f <= hi:
            raise LogError(
                f"{src}: mean |f| = {mean_f:.6g} m/s^2 (expected {lo:g}-{hi:g} m/s^2 "
                f"on a still carrier): {accel_advice()}"
            )
    return log
