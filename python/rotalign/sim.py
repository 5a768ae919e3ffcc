"""Simulation: a still carrier, an IMU turning on its azimuth axis, a sensor error set.

API
---
simulate(scheme, *, lat_deg, height_m, heading_deg, pitch_deg, roll_deg, rate_hz, duration_s,
         sensor, seed) -> ImuLog
    Exact increments from the core's truth model plus the sensor model, with metadata.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

from rotalign import __version__, _core
from rotalign import units as u
from rotalign._errors import ConfigError
from rotalign.config import SchemeSpec, SensorSpec, load_sensor
from rotalign.io import ImuLog
from rotalign.schemes import build_scheme

__all__ = ["simulate"]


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

    Returns
    -------
    ImuLog
        Samples with the encoder angle ``theta`` and metadata (seed, versions, scheme, sensor,
        site, attitude).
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
    lever = list(sens.mounting.lever_arm_m)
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
    }
    return ImuLog(
        t=d["t"], dtheta=d["dtheta"], dv=d["dv"], theta=d["theta"], meta=meta, source="simulation"
    )
