"""The user's axes and input description: what the log was, and estimates back in its frame.

``convert_log`` maps a foreign log into rotalign's right-front-up (RFU) axes once; everything
inside then works in RFU. The user, though, thinks in the axes of their own log. This module
records how the log was read (format, frame, axis mapping, units) and turns the vector
estimates (gyro and accelerometer biases, lever arm) back into the user's axes.

API
---
UserAxes
    The mapping ``v_rfu = M v_user`` of one log and the sign of its encoder angle, with
    ``to_user`` for values and ``sigma_to_user`` for 1-sigma.
user_axes(imu_frame="rfu")
    The mapping for the ``--imu-frame`` options; the one place a new axes option (an explicit
    axis list, say) adds its matrix.
input_record(path, axes, gyro_units=..., accel_units=...)
    The ``input`` object of the result JSON.
estimates_in_user_axes(estimates, axes)
    The ``estimates_user_axes`` object of the result JSON.
result_extras(result, log, path, axes, gyro_units=..., accel_units=...)
    Everything ``rotalign align`` adds to ``AlignResult.to_dict()``: ``input``,
    ``estimates_user_axes`` and, for a simulated log, ``truth``.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from rotalign.align import AlignResult
    from rotalign.io import ImuLog
    from rotalign.readers.axes import AxisMap

__all__ = ["UserAxes", "estimates_in_user_axes", "input_record", "result_extras", "user_axes"]


# Estimates that are vectors in the IMU axes (x, y, z). The others are scalars of the rotation
# axis or per-axis couplings that only mean something in rotalign's axes; they are not mapped.
_VECTOR_ESTIMATES = ("gyro_bias_dph", "accel_bias_ug", "gyro_markov_dph", "lever_arm_m")


@dataclass(frozen=True, eq=False)
class UserAxes:
    """How a log's axes map onto rotalign's right-front-up IMU axes.

    Attributes
    ----------
    name : str
        The frame's name as the user gave it (``rfu``, ``frd``, ``flu``).
    matrix : numpy.ndarray
        (3, 3) ``M`` with ``v_rfu = M v_user`` (rows: right, front, up).
    theta_sign : float
        +1 when the log's encoder angle is counter-clockwise about up, -1 when clockwise.
    axis_names : tuple of str
        What the user's x, y, z point at (``("front", "right", "down")``).
    """

    name: str
    matrix: np.ndarray
    theta_sign: float
    axis_names: tuple[str, str, str]

    def to_user(self, v_rfu: Any) -> np.ndarray:
        """Return a vector (or (n, 3) rows) given in RFU in the user's axes: ``M^T v``."""
        return np.asarray(v_rfu, dtype=float) @ self.matrix

    def sigma_to_user(self, sigma_rfu: Any) -> np.ndarray:
        """Return per-axis 1-sigma in the user's axes.

        Exact for the signed axis permutations the frames are (each user axis is one RFU axis
        up to sign); for a general rotation it assumes uncorrelated axes.
        """
        s = np.asarray(sigma_rfu, dtype=float)
        return np.sqrt((s**2) @ (self.matrix**2))

    def to_dict(self) -> dict[str, Any]:
        """Return the mapping for the result JSON."""
        return {
            "imu_frame": self.name,
            "axes": {"x": self.axis_names[0], "y": self.axis_names[1], "z": self.axis_names[2]},
            "rfu_from_user": self.matrix.tolist(),
            "theta_sign": self.theta_sign,
        }


def user_axes(imu_frame: str = "rfu") -> UserAxes:
    """Return the axis mapping of a log read with ``--imu-frame``/``--imu-axes imu_frame``.

    Parameters
    ----------
    imu_frame : str
        ``rfu`` (rotalign, PSINS), ``frd``, ``flu`` or any right-handed ``x=F,y=U,z=R``.

    Returns
    -------
    UserAxes
        The mapping (the same one the readers apply).
    """
    from rotalign.readers.axes import parse_axes

    return from_axis_map(parse_axes(imu_frame, "--imu-frame"), name=imu_frame)


_AXIS_WORDS = {"R": "right", "L": "left", "F": "front", "B": "back", "U": "up", "D": "down"}


def from_axis_map(axis_map: AxisMap, name: str | None = None) -> UserAxes:
    """Return the ``UserAxes`` of a reader's axis mapping (``--imu-axes``/``--imu-frame``).

    Parameters
    ----------
    axis_map : rotalign.readers.axes.AxisMap
        The sensor-to-IMU rotation the reader applied (``x=F,y=R,z=D`` and its matrix).
    name : str, optional
        The name to record (default ``rfu`` for the identity, else the mapping's spec).

    Returns
    -------
    UserAxes
        The same mapping, named by its spec (``rfu`` for the identity).
    """
    names = tuple(
        _AXIS_WORDS.get(part.split("=")[1].strip().upper()[-1:], part)
        for part in axis_map.spec.split(",")
    )
    if len(names) != 3:
        names = ("x", "y", "z")
    return UserAxes(
        name=name or ("rfu" if axis_map.is_identity else axis_map.spec),
        matrix=np.asarray(axis_map.to_imu, dtype=float).copy(),
        theta_sign=float(axis_map.theta_sign),
        axis_names=(names[0], names[1], names[2]),
    )


def _log_format(path: Path) -> str:
    name = path.name.lower()
    for fmt in (".csv.gz", ".txt.gz", ".csv", ".txt", ".npz"):
        if name.endswith(fmt):
            return fmt[1:]
    return path.suffix.lstrip(".").lower()


def input_record(
    path: str | Path,
    axes: UserAxes,
    *,
    gyro_units: str = "rad",
    accel_units: str = "m/s",
    fmt: str | None = None,
) -> dict[str, Any]:
    """Return how the log was read: the ``input`` object of the result JSON.

    Parameters
    ----------
    path : str or pathlib.Path
        The log file.
    axes : UserAxes
        Its axis mapping.
    gyro_units, accel_units : str
        Units of its gyro and accelerometer columns (increments or rates).
    fmt : str, optional
        The format the reader used (default: from the file name).

    Returns
    -------
    dict
        ``file``, ``format``, ``frame`` (``UserAxes.to_dict``), ``units`` (time, gyro, accel,
        theta).
    """
    p = Path(path)
    return {
        "file": str(p),
        "format": fmt or _log_format(p),
        "frame": axes.to_dict(),
        "units": {"time": "s", "gyro": gyro_units, "accel": accel_units, "theta": "rad"},
    }


def estimates_in_user_axes(
    estimates: dict[str, dict[str, list[float]]], axes: UserAxes
) -> dict[str, Any]:
    """Return the vector estimates (biases, lever arm) in the user's axes.

    Parameters
    ----------
    estimates : dict
        ``AlignResult.estimates`` (RFU, user units).
    axes : UserAxes
        The log's axis mapping.

    Returns
    -------
    dict
        ``{"frame": name, name: {"value": [...], "sigma": [...]}}`` for each vector estimate;
        scalar estimates of the rotation axis are only in rotalign's axes.
    """
    out: dict[str, Any] = {"frame": axes.name, "axes": list(axes.axis_names)}
    for name in _VECTOR_ESTIMATES:
        if name in estimates:
            e = estimates[name]
            out[name] = {
                "value": axes.to_user(e["value"]).tolist(),
                "sigma": axes.sigma_to_user(e["sigma"]).tolist(),
            }
    return out


def result_extras(
    result: AlignResult,
    log: ImuLog,
    path: str | Path,
    axes: UserAxes,
    *,
    gyro_units: str = "rad",
    accel_units: str = "m/s",
    fmt: str | None = None,
) -> dict[str, Any]:
    """Return what the result JSON records beyond ``AlignResult.to_dict()``.

    Parameters
    ----------
    result : AlignResult
        The alignment.
    log : ImuLog
        The log as aligned (converted to rotalign's layout; its metadata as read).
    path : str or pathlib.Path
        The log file.
    axes : UserAxes
        The log's axis mapping.
    gyro_units, accel_units : str
        Units of the log's sensor columns.

    Returns
    -------
    dict
        ``input``, ``estimates_user_axes`` and, when the log carries its simulation truth,
        ``truth`` (``rotalign.truth.truth_errors``).
    """
    from rotalign.truth import truth_errors

    extras: dict[str, Any] = {
        "input": input_record(path, axes, gyro_units=gyro_units, accel_units=accel_units, fmt=fmt),
        "estimates_user_axes": estimates_in_user_axes(result.estimates, axes),
    }
    theta_end = None if log.theta is None else float(log.theta[-1])
    truth = truth_errors(result, log.meta, theta_end)
    if truth is not None:
        extras["truth"] = truth
    return extras
