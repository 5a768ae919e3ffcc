"""Simulation: a still carrier, an IMU turning on its azimuth axis, a sensor error set.

API
---
simulate(scheme, *, lat_deg, height_m, heading_deg, pitch_deg, roll_deg, rate_hz, duration_s,
         sensor, seed, encoder, axis_tilt_arcsec, sea, lever_arm_to_motion_centre_m) -> ImuLog
    Exact increments from the core's truth model plus the sensor model, the encoder's errors
    and the IMU's installation tilt, on a still or a swaying carrier (a sea state), with
    metadata (including the truth at the last sample).
EncoderErrors
    The encoder's error set: sense, scale, latency (s), LSB (arcsec), offset (arcsec).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

from rotalign import __version__, _core
from rotalign import units as u
from rotalign._errors import ConfigError
from rotalign.config import SchemeSpec, SensorSpec, load_sensor
from rotalign.io import ImuLog
from rotalign.schemes import build_scheme
from rotalign.sea import SeaSpec, lever_arm, load_sea

__all__ = ["EncoderErrors", "simulate"]


@dataclass(frozen=True)
class EncoderErrors:
    """Errors of the logged encoder angle (the default is a perfect encoder).

    The log holds theta_log(t) = Q(sign * scale * theta(t - latency_s) + offset), with theta the
    true table angle (at rest at its start angle before t = 0) and Q rounding to whole LSB.

    Attributes
    ----------
    sign : int
        Sense, +1 or -1 (-1: the encoder counts the other way).
    scale : float
        Scale factor, 1 = exact (180/pi: an encoder logged in degrees).
    latency_s : float
        Latency, s: the logged angle is the true angle this long before (negative: it leads).
    lsb_arcsec : float
        Quantisation step, arcsec (0 = off).
    offset_arcsec : float
        Zero offset, arcsec.
    """

    sign: int = 1
    scale: float = 1.0
    latency_s: float = 0.0
    lsb_arcsec: float = 0.0
    offset_arcsec: float = 0.0

    def __post_init__(self) -> None:
        """Check every field, naming it."""
        if self.sign not in (1, -1) or isinstance(self.sign, bool):
            raise ConfigError(f"encoder_sign: expected +1 or -1, got {self.sign!r}")
        scale = float(self.scale)
        if not (math.isfinite(scale) and scale > 0.0):
            raise ConfigError(
                f"encoder_scale: expected a finite factor > 0 (1 = exact), got {self.scale!r}"
            )
        _finite("encoder_latency_s", self.latency_s, -10.0, 10.0)
        _finite("encoder_lsb_arcsec", self.lsb_arcsec, 0.0)
        _finite("encoder_offset_arcsec", self.offset_arcsec)

    def to_core(self) -> dict[str, float]:
        """Return the binding's SI dict (sign, scale, latency s, lsb rad, offset rad)."""
        return {
            "sign": float(self.sign),
            "scale": float(self.scale),
            "latency": float(self.latency_s),
            "lsb": self.lsb_arcsec * u.ARCSEC,
            "offset": self.offset_arcsec * u.ARCSEC,
        }


def _finite(name: str, value: float, lo: float = -math.inf, hi: float = math.inf) -> float:
    x = float(value)
    if not (math.isfinite(x) and lo <= x <= hi):
        rng = "" if math.isinf(lo) and math.isinf(hi) else f" in [{lo:g}, {hi:g}]"
        raise ConfigError(f"{name}: expected a finite number{rng}, got {value!r}")
    return x


def simulate(
    scheme: SchemeSpec | str,
    *,
    lat_deg: float = 39.9,
    height_m: float = 50.0,
    heading_deg: float = 0.0,
    pitch_deg: float = 0.0,
    roll_deg: float = 0.0,
    rate_hz: float = 100.0,
    duration_s: float = 480.0,
    sensor: SensorSpec | str | Path = "ideal",
    seed: int = 0,
    encoder: EncoderErrors | None = None,
    axis_tilt_arcsec: tuple[float, float] = (0.0, 0.0),
    sea: SeaSpec | str | Path | None = None,
    lever_arm_to_motion_centre_m: tuple[float, float, float] = (0.0, 0.0, 0.0),
) -> ImuLog:
    """Simulate an IMU log for a still carrier with the IMU turning by ``scheme``.

    Parameters
    ----------
    scheme : SchemeSpec or str
        Rotation scheme (spec, built-in name, or schedule-file path).
    lat_deg : float
        Geodetic latitude, deg.
    height_m : float
        Height above the WGS-84 ellipsoid, m.
    heading_deg : float
        Carrier heading, deg, clockwise from true north.
    pitch_deg, roll_deg : float
        Carrier pitch and roll, deg (PSINS Euler convention).
    rate_hz : float
        IMU output rate, Hz.
    duration_s : float
        Log length, s.
    sensor : SensorSpec or str or pathlib.Path
        Sensor errors: a spec, ``"ideal"``, ``"paper"`` or a sensor file.
    seed : int
        Seed of every random error term (recorded in ``meta``).
    encoder : EncoderErrors, optional
        Errors of the logged encoder angle (default: exact).
    axis_tilt_arcsec : tuple of float
        Installation tilt of the IMU on the table (about x, then y), arcsec:
        C_p^b = Rz(theta) Rx(tilt_x) Ry(tilt_y); within +-3600 arcsec.
    sea : SeaSpec or str or pathlib.Path, optional
        The carrier's sway about its given attitude (a spec, a preset ``calm``, ``moderate``,
        ``rough``, ``anchor``, or a sea-state file); None: a still carrier.
    lever_arm_to_motion_centre_m : tuple of float
        The IMU's rotation-axis point from the ship's centre of rotation, m, in the ship frame
        (x right, y bow, z up).

    Returns
    -------
    ImuLog
        Samples with the encoder angle ``theta`` (as logged) and metadata: seed, versions,
        scheme, sensor, site, attitude, ``encoder``, ``axis_tilt_arcsec``, ``sea`` (the sway
        and the lever arm, or None) and ``truth`` (the true IMU and carrier attitude, table
        angle, deg, and the IMU's velocity, m/s, at the last sample).
    """
    lat = _finite("lat_deg", lat_deg)
    if not abs(lat) < 90.0:
        # At a pole the Earth rate is vertical: heading is undefined (the core refuses it too).
        raise ConfigError(f"lat_deg: expected a latitude strictly between -90 and 90, got {lat:g}")
    height = _finite("height_m", height_m)
    heading = _finite("heading_deg", heading_deg)
    pitch = _finite("pitch_deg", pitch_deg, -89.9, 89.9)
    roll = _finite("roll_deg", roll_deg)
    rate = _finite("rate_hz", rate_hz)
    duration = _finite("duration_s", duration_s)
    if isinstance(seed, bool) or not isinstance(seed, int) or not 0 <= seed < 2**64:
        raise ConfigError(f"seed: expected an integer in [0, 2^64), got {seed!r}")
    spec = scheme if isinstance(scheme, SchemeSpec) else SchemeSpec(name=str(scheme))
    sch = build_scheme(spec, duration_s=duration)
    sens = load_sensor(sensor)
    enc = encoder or EncoderErrors()
    if len(axis_tilt_arcsec) != 2:
        raise ConfigError(f"axis_tilt_arcsec: expected (x, y) in arcsec, got {axis_tilt_arcsec!r}")
    tilt = [
        _finite(f"axis_tilt_{a}_arcsec", v, -3600.0, 3600.0)
        for a, v in zip("xy", axis_tilt_arcsec, strict=True)
    ]
    lever = list(sens.mounting.lever_arm_m)
    sea_spec = None if sea is None else load_sea(sea)
    arm = lever_arm(lever_arm_to_motion_centre_m)
    sea_core = None if sea_spec is None else sea_spec.to_core(arm)
    d = _core.simulate(
        sch,
        lat * u.DEG,
        height,
        heading * u.DEG,
        pitch * u.DEG,
        roll * u.DEG,
        rate,
        duration,
        lever,
        sens.to_core(),
        seed,
        enc.to_core(),
        [x * u.ARCSEC for x in tilt],
        sea_core,
    )
    h_end, p_end, r_end = (math.degrees(x) for x in d["imu_end"])
    hc, pc, rc = (math.degrees(x) for x in d["carrier_end"])
    sea_meta = (
        None
        if sea_spec is None
        else {
            "name": str(sea),
            **sea_spec.model_dump(mode="json"),
            "lever_arm_to_motion_centre_m": list(arm),
        }
    )
    meta: dict[str, Any] = {
        "seed": seed,
        "versions": {"rotalign": __version__},
        "scheme": {**spec.to_dict(), "name": sch.name, "kind": sch.kind, "period_s": sch.period},
        "sensor": sens.model_dump(mode="json"),
        "site": {"lat_deg": lat, "height_m": height},
        "carrier": {"heading_deg": heading, "pitch_deg": pitch, "roll_deg": roll},
        "imu_rate_hz": rate,
        "duration_s": duration,
        "frames": "IMU right-front-up, n East-North-Up, theta counter-clockwise about up",
        "encoder": asdict(enc),
        "axis_tilt_arcsec": {"x": tilt[0], "y": tilt[1]},
        "sea": sea_meta,
        "truth": {
            # The mean attitude; on a swaying carrier `carrier_end` is the instantaneous one.
            "carrier": {"heading_deg": heading, "pitch_deg": pitch, "roll_deg": roll},
            "carrier_end": {"heading_deg": hc, "pitch_deg": pc, "roll_deg": rc},
            "velocity_end_mps": [float(x) for x in d["velocity_end"]],
            "imu_end": {
                "t_s": float(d["t"][-1]),
                "heading_deg": h_end,
                "pitch_deg": p_end,
                "roll_deg": r_end,
            },
            "theta_end_deg": math.degrees(d["theta_end"]),
        },
    }
    return ImuLog(
        t=d["t"], dtheta=d["dtheta"], dv=d["dv"], theta=d["theta"], meta=meta, source="simulation"
    )
