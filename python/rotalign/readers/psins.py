"""PSINS logs: the compact SIMU text ``.imu`` (integer counts) and ``.mat`` (``[wm vm t]``).

``.imu``: ``%`` comment lines, three header rows, then counts ``gx gy gz ax ay az`` per sample,
axes right-front-up (rotalign's IMU frame). Header rows:

1. pitch, roll, yaw (deg; PSINS yaw is counter-clockwise from north, so heading = -yaw),
   VE, VN, VU (m/s);
2. latitude (deg), longitude (deg), height (m), t0 (s), sampling interval (ms), g (m/s^2);
3. gyro scale (arcsec per count) x3, accelerometer scale (micro-g s per count) x3.

Δθ = count x scale x π/648000 rad, Δv = count x scale x 1e-6 x g m/s (g from row 2), and sample
k (0-based) covers (t0 + k ts, t0 + (k+1) ts]. The writer rounds the running sums, so each
count carries the previous rounding remainder and the summed increments never drift by more
than half a count.

``.mat``: a variable ``imu`` of shape (n, 7): Δθ (rad), Δv (m/s), t (s), right-front-up;
optional ``theta`` (n,) and ``meta`` (JSON text). Needs scipy (the ``mat`` extra).
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any, BinaryIO

import numpy as np

from rotalign import units as u
from rotalign._errors import ConfigError, LogError
from rotalign.io import ImuLog, atomic_write
from rotalign.readers._text import parse_text
from rotalign.readers.warnings import IoWarning

__all__ = ["read_psins_imu", "read_psins_mat", "write_psins_imu", "write_psins_mat"]

_ROWS = (
    ("pitch0 roll0 yaw0 (deg) VE0 VN0 VU0 (m/s)", 6),
    ("latitude (deg) longitude (deg) height (m) t0 (s) sampling interval (ms) g (m/s^2)", 6),
    ("gyro scale (arcsec/count) x3, accelerometer scale (ug*s/count) x3", 6),
)
#: Default count weights of the writer: fine enough that quantisation is far below any FOG
#: or RLG noise (0.001 arcsec per count; 0.1 micro-g s per count).
GYRO_ARCSEC_PER_COUNT = 1e-3
ACCEL_UGS_PER_COUNT = 0.1
#: g of the writer's header when the log does not say (PSINS's own glv.g0).
PSINS_G0 = 9.7803267714


def _header_numbers(d: dict[str, Any], source: str) -> list[list[float]]:
    rows: list[list[float]] = []
    for (what, n), text, line in zip(_ROWS, d["preamble"], d["preamble_lines"], strict=True):
        fields = text.replace(",", " ").split()
        try:
            values = [float(f) for f in fields]
        except ValueError:
            values = []
        if len(values) != n or not all(math.isfinite(v) for v in values):
            raise LogError(
                f"{source} line {line}: PSINS header row {len(rows) + 1}: expected {n} "
                f"numbers ({what}), got '{text.strip()}'"
            )
        rows.append(values)
    return rows


def read_psins_imu(path: Path, source: str) -> tuple[ImuLog, list[IoWarning]]:
    """Read a PSINS ``.imu`` log (counts) into SI increments, right-front-up.

    Parameters
    ----------
    path : pathlib.Path
        The file (``%`` comments, three header rows, counts).
    source : str
        Name for messages.

    Returns
    -------
    ImuLog, list of IoWarning
        The samples (``meta["header_defaults"]``: lat_deg, height_m, heading_deg, pitch_deg,
        roll_deg from the header) and a ``header_defaults`` warning reporting them.
    """
    d = parse_text(
        path,
        source,
        positions=[1, 2, 3, 4, 5, 6],
        comment_chars="%",
        preamble_rows=3,
        need_t=False,
    )
    att, site, scale = _header_numbers(d, source)
    lat, lon, height, t0, ts_ms, g = site
    line2 = d["preamble_lines"][1]
    if not -90.0 <= lat <= 90.0:
        raise LogError(f"{source} line {line2}: latitude: expected -90 to 90 deg, got {lat:g}")
    if not ts_ms > 0.0:
        raise LogError(
            f"{source} line {line2}: sampling interval: expected a number > 0 ms, got {ts_ms:g}"
        )
    if not 9.0 <= g <= 10.6:
        raise LogError(f"{source} line {line2}: g: expected 9.0-10.6 m/s^2, got {g:g}")
    if not all(s > 0.0 for s in scale):
        raise LogError(
            f"{source} line {d['preamble_lines'][2]}: scale factors: expected numbers > 0, "
            f"got {' '.join(f'{s:g}' for s in scale)}"
        )
    dtheta = d["dtheta"]
    dtheta *= np.asarray(scale[:3]) * u.ARCSEC
    dv = d["dv"]
    dv *= np.asarray(scale[3:]) * 1e-6 * g
    ts = ts_ms * 1e-3
    n = int(d["rows"])
    t = t0 + ts * np.arange(1, n + 1, dtype=float)
    heading = (-att[2]) % 360.0
    defaults = {
        "lat_deg": lat,
        "lon_deg": lon,
        "height_m": height,
        "heading_deg": heading,
        "pitch_deg": att[0],
        "roll_deg": att[1],
    }
    meta: dict[str, Any] = {
        "format": "psins-imu",
        "header_defaults": defaults,
        "psins": {
            "t0_s": t0,
            "ts_s": ts,
            "g_mps2": g,
            "gyro_arcsec_per_count": scale[:3],
            "accel_ugs_per_count": scale[3:],
            "velocity_mps": att[3:],
        },
    }
    if d["comments"]:
        meta["comments"] = d["comments"]
    log = ImuLog(
        t=t, dtheta=dtheta, dv=dv, meta=meta, source=source, first_line=d["header_line"] + 1
    )
    warn = IoWarning(
        "header_defaults",
        f"{source}: PSINS header: latitude {lat:g} deg, height {height:g} m, heading "
        f"{heading:g} deg (yaw {att[2]:g}), pitch {att[0]:g}, roll {att[1]:g} deg "
        f"(the file says these may be inaccurate)",
        defaults,
    )
    return log, [warn]


def _counts(x: np.ndarray, weight: np.ndarray) -> np.ndarray:
    # Round the running sum, not each sample: every count carries the previous remainder.
    c = np.rint(np.cumsum(x / weight, axis=0))
    return np.diff(c, axis=0, prepend=np.zeros((1, 3))).astype(np.int64)


def _regular_step(log: ImuLog, what: str) -> float:
    if len(log) < 2:
        raise ConfigError(f"{what}: expected at least 2 samples, got {len(log)}")
    ts = float(log.t[-1] - log.t[0]) / (len(log) - 1)
    dev = np.abs(log.t - (log.t[0] + ts * np.arange(len(log))))
    k = int(np.argmax(dev))
    if dev[k] > 1e-6 * ts:
        raise ConfigError(
            f"{what}: the format has no time column, so t must be regular; sample {k} is "
            f"{dev[k]:.3g} s off the grid of {ts:.6g} s (fill gaps first)"
        )
    return ts


def write_psins_imu(
    path: Path,
    log: ImuLog,
    *,
    gyro_arcsec_per_count: float = GYRO_ARCSEC_PER_COUNT,
    accel_ugs_per_count: float = ACCEL_UGS_PER_COUNT,
) -> Path:
    """Write a log as PSINS ``.imu`` counts (remainder carried), atomically.

    Parameters
    ----------
    path : pathlib.Path
        Destination.
    log : ImuLog
        Samples in rotalign's layout with regular t (the format stores t0 and the interval).
    gyro_arcsec_per_count, accel_ugs_per_count : float
        Count weights, arcsec and micro-g s.

    Returns
    -------
    pathlib.Path
        The written path.
    """
    ts = _regular_step(log, f"{path}: PSINS .imu")
    hd = log.meta.get("header_defaults", {})
    psins = log.meta.get("psins", {})
    g = float(psins.get("g_mps2", PSINS_G0))
    wg = np.full(3, gyro_arcsec_per_count * u.ARCSEC)
    wa = np.full(3, accel_ugs_per_count * 1e-6 * g)
    counts = np.hstack([_counts(log.dtheta, wg), _counts(log.dv, wa)])
    t0 = float(log.t[0]) - ts
    head = (
        "% PSINS-format SIMU log file written by rotalign.\n"
        "% rows: [pitch0 roll0 yaw0 (deg) VE0 VN0 VU0 (m/s)], [lat0 lon0 (deg) h0 (m) t0 (s) "
        "ts (ms) g (m/s^2)], [gyro arcsec/count x3, accel ug*s/count x3]; then counts, "
        "X-Right, Y-Forward, Z-Up.\n"
        f"{hd.get('pitch_deg', 0.0)!r} {hd.get('roll_deg', 0.0)!r} "
        f"{-float(hd.get('heading_deg', 0.0))!r} 0 0 0\n"
        f"{hd.get('lat_deg', 0.0)!r} {hd.get('lon_deg', 0.0)!r} {hd.get('height_m', 0.0)!r} "
        f"{t0!r} {ts * 1e3!r} {g!r}\n"
        + " ".join([repr(gyro_arcsec_per_count)] * 3 + [repr(accel_ugs_per_count)] * 3)
        + "\n"
    )

    def writer(fh: BinaryIO) -> None:
        fh.write(head.encode())
        np.savetxt(fh, counts, fmt="%d", delimiter=" ")

    return atomic_write(path, writer)


def _scipy_io() -> Any:
    try:
        import scipy.io  # type: ignore[import-untyped,import-not-found,unused-ignore]
    except ImportError:
        raise ConfigError(
            "PSINS .mat needs scipy: pip install 'rotalign[mat]' (or scipy)"
        ) from None
    return scipy.io


def read_psins_mat(path: Path, source: str) -> tuple[ImuLog, list[IoWarning]]:
    """Read a PSINS ``.mat`` with ``imu = [wm vm t]`` (n, 7), right-front-up, SI.

    Parameters
    ----------
    path : pathlib.Path
        The file.
    source : str
        Name for messages.

    Returns
    -------
    ImuLog, list of IoWarning
        The samples (no warnings).
    """
    sio = _scipy_io()
    try:
        m = sio.loadmat(path)
    except (ValueError, OSError, TypeError, NotImplementedError) as e:
        raise LogError(f"{source}: not a readable .mat file ({e})") from None
    imu = m.get("imu")
    if imu is None:
        names = sorted(k for k in m if not k.startswith("__"))
        raise LogError(f"{source}: no variable imu (expected imu = [wm vm t], got {names})")
    imu = np.asarray(imu)
    if imu.ndim != 2 or imu.shape[1] != 7 or not np.issubdtype(imu.dtype, np.number):
        raise LogError(f"{source}: imu: expected a numeric (n, 7) array [wm vm t], got {imu.shape}")
    imu = imu.astype(float)
    theta = m.get("theta")
    meta: dict[str, Any] = {"format": "psins-mat"}
    if "meta" in m:
        try:
            meta = json.loads(str(np.asarray(m["meta"]).ravel()[0]))
        except (json.JSONDecodeError, IndexError):
            raise LogError(f"{source}: meta: expected a JSON text") from None
    th = None if theta is None else np.asarray(theta, dtype=float).ravel()
    log = ImuLog(t=imu[:, 6], dtheta=imu[:, :3], dv=imu[:, 3:6], theta=th, meta=meta, source=source)
    return log, []


def write_psins_mat(path: Path, log: ImuLog) -> Path:
    """Write ``imu = [wm vm t]`` (and ``theta``, ``meta``) as a ``.mat`` file, atomically."""
    sio = _scipy_io()
    data: dict[str, Any] = {
        "imu": np.column_stack([log.dtheta, log.dv, log.t]),
        "meta": json.dumps(log.meta, sort_keys=True),
    }
    if log.theta is not None:
        data["theta"] = log.theta
    return atomic_write(path, lambda fh: sio.savemat(fh, data, do_compression=False))
