"""A minimal reader of the PSINS compact SIMU text log (``.imu``), for ``rotalign allan``.

Stop-gap: one function, to be replaced by the project's full reader of this format.

Format: ``%`` comment lines and blank lines are skipped; row 1 holds the initial attitude and
velocity, row 2 latitude (deg), longitude (deg), height (m), t0 (s), the sampling interval
(ms) and g (m/s^2), row 3 the gyro scale (arcsec per count) x3 and the accelerometer scale
(ug s per count) x3; then one row of integer counts gx gy gz ax ay az per sample, axes
right-front-up. Sample k ends at t0 + (k + 1) dt.

API
---
read_psins_imu(path) -> ImuLog
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from rotalign import units as u
from rotalign._errors import LogError
from rotalign.io import ImuLog

__all__ = ["read_psins_imu"]


def read_psins_imu(path: str | Path) -> ImuLog:
    """Read a PSINS ``.imu`` log into increments (rad, m/s) in the IMU frame.

    Parameters
    ----------
    path : str or pathlib.Path
        The file.

    Returns
    -------
    ImuLog
        The samples (no encoder angle); ``meta`` holds the header's site and scales.
    """
    name = str(path)
    try:
        text = Path(path).read_text(encoding="ascii", errors="strict")
    except FileNotFoundError:
        raise LogError(f"{name}: no such file") from None
    except (OSError, UnicodeDecodeError) as e:
        raise LogError(f"{name}: cannot read ({e})") from None
    rows: list[tuple[int, list[float]]] = []
    for lineno, line in enumerate(text.splitlines(), start=1):
        s = line.strip()
        if not s or s.startswith("%"):
            continue
        try:
            values = [float(x) for x in s.split()]
        except ValueError:
            raise LogError(f"{name}: line {lineno}: expected 6 numbers, got '{s[:40]}'") from None
        if len(values) != 6:
            raise LogError(f"{name}: line {lineno}: expected 6 numbers, got {len(values)}")
        rows.append((lineno, values))
    if len(rows) < 4:
        raise LogError(f"{name}: expected three header rows and samples, got {len(rows)} rows")
    site, scale = rows[1][1], rows[2][1]
    lat_deg, _, height_m, t0, dt_ms, g = site
    if not (dt_ms > 0.0 and 9.0 < g < 10.6 and all(x > 0.0 for x in scale)):
        raise LogError(
            f"{name}: line {rows[1][0]}-{rows[2][0]}: expected an interval > 0 ms, g near "
            f"9.8 m/s^2 and positive scales, got interval {dt_ms:g} ms, g {g:g}"
        )
    counts = np.array([v for _, v in rows[3:]], dtype=float)
    if not np.all(np.isfinite(counts)):
        bad = int(np.argwhere(~np.isfinite(counts))[0][0])
        raise LogError(f"{name}: line {rows[3 + bad][0]}: expected finite counts")
    dt = dt_ms * 1e-3
    n = len(counts)
    return ImuLog(
        t=t0 + dt * np.arange(1, n + 1),
        dtheta=counts[:, :3] * np.array(scale[:3]) * u.ARCSEC,
        dv=counts[:, 3:] * np.array(scale[3:]) * 1e-6 * g,
        meta={
            "format": "PSINS .imu",
            "site": {"lat_deg": lat_deg, "height_m": height_m},
            "gyro_scale_arcsec_per_count": scale[:3],
            "accel_scale_ug_s_per_count": scale[3:],
            "g_mps2": g,
        },
        source=name,
        first_line=rows[3][0],
    )
