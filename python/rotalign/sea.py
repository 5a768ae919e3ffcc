"""Sea states: a moored ship's pitch, roll and yaw sway and its surge, sway and heave.

A sea state is a set of sinusoids a*sin(360 t / T + phase) per motion (angles in deg,
displacements in m, periods in s, phases in deg), read from a preset (``calm``, ``moderate``,
``rough``, ``anchor``) or a TOML/JSON file with the same fields. Pitch is about the ship's right
axis, roll about its bow axis, yaw counter-clockwise seen from above (heading = -yaw); surge is
along the bow, sway to the right, heave up, in the mean heading's frame.

API
---
SeaSpec, AngularWave, LinearWave
    The validated sea state; ``.to_core(lever_arm_m)`` gives the binding's SI dict.
load_sea(spec)
    A ``SeaSpec`` from itself, a preset name or a file.
SEA_PRESETS
    Names of the packaged sea states.
"""

from __future__ import annotations

import math
from importlib import resources
from pathlib import Path
from typing import Annotated, Any

from pydantic import BaseModel, ConfigDict, StrictStr

from rotalign import units as u
from rotalign._errors import ConfigError
from rotalign.config import Finite, _scalar, read_table, validate
from rotalign.sensor_values import tomllib

__all__ = ["SEA_PRESETS", "AngularWave", "LinearWave", "SeaSpec", "load_sea"]

SEA_PRESETS: tuple[str, ...] = ("calm", "moderate", "rough", "anchor")

# The core's limits, stated here too so that a file's error names its field and line.
AngleAmp = Annotated[float, _scalar("an amplitude in [0, 30] deg", lambda x: 0.0 <= x <= 30.0)]
LinearAmp = Annotated[float, _scalar("an amplitude in [0, 20] m", lambda x: 0.0 <= x <= 20.0)]
Period = Annotated[
    float, _scalar("a period >= 1 s (ship motion, not vibration)", lambda x: x >= 1.0)
]


class _Model(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class AngularWave(_Model):
    """One angular sinusoid: amplitude (deg), period (s), phase at t = 0 (deg)."""

    amplitude_deg: AngleAmp
    period_s: Period
    phase_deg: Finite = 0.0

    def to_core(self) -> list[float]:
        """Return ``[amplitude rad, period s, phase rad]``."""
        return [self.amplitude_deg * u.DEG, self.period_s, self.phase_deg * u.DEG]


class LinearWave(_Model):
    """One displacement sinusoid: amplitude (m), period (s), phase at t = 0 (deg)."""

    amplitude_m: LinearAmp
    period_s: Period
    phase_deg: Finite = 0.0

    def to_core(self) -> list[float]:
        """Return ``[amplitude m, period s, phase rad]``."""
        return [self.amplitude_m, self.period_s, self.phase_deg * u.DEG]


class SeaSpec(_Model):
    """A sea state: lists of sinusoids per motion (every list may be empty)."""

    description: StrictStr = ""
    pitch: tuple[AngularWave, ...] = ()
    roll: tuple[AngularWave, ...] = ()
    yaw: tuple[AngularWave, ...] = ()
    surge: tuple[LinearWave, ...] = ()
    sway: tuple[LinearWave, ...] = ()
    heave: tuple[LinearWave, ...] = ()

    def to_core(self, lever_arm_m: tuple[float, float, float]) -> dict[str, Any]:
        """Return the binding's SI dict, with the IMU's axis point from the motion centre (m)."""
        d: dict[str, Any] = {
            k: [w.to_core() for w in getattr(self, k)]
            for k in ("pitch", "roll", "yaw", "surge", "sway", "heave")
        }
        d["lever_arm"] = [float(x) for x in lever_arm_m]
        return d

    def slow_yaw_only(self) -> bool:
        """Return True when only the heading swings, slower than a minute (a ship at anchor)."""
        angles = (*self.pitch, *self.roll)
        lines = (*self.surge, *self.sway, *self.heave)
        return (
            any(w.amplitude_deg > 0 for w in self.yaw)
            and all(w.period_s >= 60.0 for w in self.yaw if w.amplitude_deg > 0)
            and not any(w.amplitude_deg > 0 for w in angles)
            and not any(w.amplitude_m > 0 for w in lines)
        )

    @property
    def is_still(self) -> bool:
        """True when no motion has a non-zero amplitude."""
        waves: list[AngularWave | LinearWave] = [
            *self.pitch,
            *self.roll,
            *self.yaw,
            *self.surge,
            *self.sway,
            *self.heave,
        ]
        return all(
            (w.amplitude_deg if isinstance(w, AngularWave) else w.amplitude_m) == 0.0 for w in waves
        )


def load_sea(spec: SeaSpec | str | Path) -> SeaSpec:
    """Return a sea state from a spec, a preset name or a TOML/JSON file.

    Parameters
    ----------
    spec : SeaSpec or str or pathlib.Path
        A spec (returned as is), a preset (``calm``, ``moderate``, ``rough``, ``anchor``) or a
        file path.

    Returns
    -------
    SeaSpec
        The validated sea state.
    """
    if isinstance(spec, SeaSpec):
        return spec
    if isinstance(spec, str) and spec in SEA_PRESETS:
        res = resources.files("rotalign") / "data" / "sea" / f"{spec}.toml"
        return validate(SeaSpec, tomllib.loads(res.read_text(encoding="utf-8")), f"sea {spec}")
    path = Path(spec)
    if not path.exists():
        raise ConfigError(
            f"{spec}: no such sea-state file or preset (presets: {', '.join(SEA_PRESETS)})"
        )
    return validate(SeaSpec, read_table(path), str(spec))


def lever_arm(values: object) -> tuple[float, float, float]:
    """Check the IMU's position from the motion centre (m, ship frame), naming the option."""
    name = "--lever-arm-to-motion-centre-m"
    try:
        xs = [float(x) for x in values]  # type: ignore[attr-defined]
    except (TypeError, ValueError):
        raise ConfigError(f"{name}: expected three numbers (x right, y bow, z up), m") from None
    if len(xs) != 3 or not all(math.isfinite(x) and abs(x) <= 200.0 for x in xs):
        raise ConfigError(f"{name}: expected three finite numbers within +-200 m, got {values!r}")
    return (xs[0], xs[1], xs[2])
