"""Converting foreign logs at the edge: IMU frame, rates versus increments, units.

rotalign's layout is increments over (t[k-1], t[k]] in the IMU frame right-front-up (RFU), rad
and m/s, with the encoder angle counter-clockwise about up. Other tools log forward-right-down
(FRD: pyins, KF-GINS, NaveGo, navtk) or rates instead of increments, in deg, deg/s, deg/h or g.
``convert_log`` maps such a log once, so nothing inside has to know. Any right-handed
mapping of the sensor axes is accepted (``x=F,y=U,z=R``: an IMU that turns about its y axis),
with ``rfu``, ``frd`` and ``flu`` as shorthands.

API
---
IMU_FRAMES
    The shorthand IMU frames: ``rfu`` (rotalign, PSINS), ``frd``, ``flu`` (forward-left-up).
GYRO_UNITS, ACCEL_UNITS
    The accepted sample units (increments or rates).
convert_log(log, *, imu_frame="rfu", gyro_units="rad", accel_units="m/s")
    Return the log in rotalign's layout.

Rates are read as the mean rate over each interval (what a digital rate output is: the
sensor's own integral divided by the interval), so increment = rate x (t[k] - t[k-1]); the
first interval is taken as long as the second.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from rotalign import units as u
from rotalign._errors import ConfigError
from rotalign.io import ImuLog
from rotalign.readers.axes import SHORTHANDS, AxisMap, parse_axes

__all__ = ["ACCEL_UNITS", "GYRO_UNITS", "IMU_FRAMES", "convert_log"]

IMU_FRAMES: tuple[str, ...] = tuple(SHORTHANDS)

GYRO_UNITS = u.GYRO_UNITS
ACCEL_UNITS = u.ACCEL_UNITS


def _increments(samples: np.ndarray, t: np.ndarray, is_rate: bool) -> np.ndarray:
    if not is_rate:
        return samples
    dt = np.diff(t, prepend=t[0] - (t[1] - t[0]))[:, None]
    return samples * dt


def convert_log(
    log: ImuLog,
    *,
    imu_frame: str | AxisMap = "rfu",
    gyro_units: str = "rad",
    accel_units: str = "m/s",
) -> ImuLog:
    """Return ``log`` in rotalign's layout (RFU increments, rad and m/s, theta CCW about up).

    Parameters
    ----------
    log : ImuLog
        Samples as read (columns in the log's own frame and units).
    imu_frame : str or AxisMap
        The log's axes: ``rfu``, ``frd``, ``flu`` or any right-handed mapping such as
        ``x=F,y=U,z=R`` (``rotalign.readers.axes``).
    gyro_units : str
        Unit of the gyro columns: increments ``rad``, ``deg`` or rates ``rad/s``, ``deg/s``,
        ``deg/h``.
    accel_units : str
        Unit of the accelerometer columns: increments ``m/s``, ``g*s`` or rates ``m/s2``, ``g``.

    Returns
    -------
    ImuLog
        The converted log; ``meta["converted_from"]`` records what was done.
    """
    axes = imu_frame if isinstance(imu_frame, AxisMap) else parse_axes(imu_frame, "imu frame")
    if gyro_units not in GYRO_UNITS:
        raise ConfigError(
            f"gyro units: expected one of {', '.join(GYRO_UNITS)}, got {gyro_units!r}"
        )
    if accel_units not in ACCEL_UNITS:
        raise ConfigError(
            f"accel units: expected one of {', '.join(ACCEL_UNITS)}, got {accel_units!r}"
        )
    if axes.is_identity and (gyro_units, accel_units) == ("rad", "m/s"):
        return log
    rot = axes.to_imu
    g_rate, g_scale = GYRO_UNITS[gyro_units]
    a_rate, a_scale = ACCEL_UNITS[accel_units]
    dtheta = _increments(log.dtheta * g_scale, log.t, g_rate) @ rot.T
    dv = _increments(log.dv * a_scale, log.t, a_rate) @ rot.T
    theta = None if log.theta is None else axes.theta_sign * log.theta
    meta = {
        **log.meta,
        "converted_from": {
            "imu_frame": axes.spec,
            "gyro_units": gyro_units,
            "accel_units": accel_units,
        },
    }
    return replace(log, dtheta=dtheta, dv=dv, theta=theta, meta=meta)
