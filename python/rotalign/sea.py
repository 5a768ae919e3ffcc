"""Sea states: a moored ship's pitch, roll and yaw sway and its surge, sway and heave.

A sea state is a set of sinusoids a*sin(360 t / T + phase) per motion (angles in deg,
displacements in m, periods in s, phases in deg), read from a preset (``calm``, ``moderate``,
``rough``, ``anchor``) or a TOML/JSON file with the same fields. In a file, a motion may instead
be a table giving its spectrum (``spectrum = "jonswap"`` or ``"pierson-moskowitz"``, the
significant amplitude, the peak period; see ``rotalign.wavespectrum``), drawn into sinusoids
when the file is read. Pitch is about the ship's right
axis, roll about its bow axis, yaw counter-clockwise seen from above (heading = -yaw); surge is
along the bow, sway to the right, heave up, in the mean heading's frame.

API
---
SeaSpec, AngularWave, LinearWave
    The validated sea state; ``.to_core(lever_arm_m)`` gives the binding's SI dict.
AngularSpectrum, LinearSpectrum
    A motion given by its spectrum; ``.waves()`` draws its sinusoids.
load_sea(spec)
    A ``SeaSpec`` from itself, a preset name or a file.
SEA_PRESETS
    Names of the packaged sea states.
SEA_PHASES, check_sea_phases(value)
    How a Monte Carlo draws the sea's phases, and the check of that choice.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Annotated, Any, ClassVar, Literal

from pydantic import BaseModel, ConfigDict, PlainValidator, StrictStr, model_validator
from pydantic_core import PydanticCustomError

from rotalign import units as u
from rotalign._errors import ConfigError
from rotalign.config import _ERR, Finite, _scalar, _show, read_table, validate
from rotalign.sensor_values import packaged_table
from rotalign.wavespectrum import draw_lines

__all__ = [
    "SEA_PHASES",
    "SEA_PRESETS",
    "AngularSpectrum",
    "AngularWave",
    "LinearSpectrum",
    "LinearWave",
    "SeaSpec",
    "check_sea_phases",
    "load_sea",
]

SEA_PRESETS: tuple[str, ...] = ("calm", "moderate", "rough", "anchor")
#: A Monte Carlo's sea: "random" draws every line's phase per run (the sea as a random process),
#: "fixed" repeats the file's one realisation in every run.
SEA_PHASES: tuple[str, ...] = ("random", "fixed")


def check_sea_phases(value: object) -> str:
    """Return ``value`` if it is one of ``SEA_PHASES``, else raise ``ConfigError`` naming it."""
    if value not in SEA_PHASES:
        raise ConfigError(f"sea_phases: expected random or fixed, got {_show(value)}")
    return str(value)


# The core's limits, stated here too so that a file's error names its field and line.
AngleAmp = Annotated[float, _scalar("an amplitude in [0, 30] deg", lambda x: 0.0 <= x <= 30.0)]
LinearAmp = Annotated[float, _scalar("an amplitude in [0, 20] m", lambda x: 0.0 <= x <= 20.0)]
Period = Annotated[
    float, _scalar("a period >= 1 s (ship motion, not vibration)", lambda x: x >= 1.0)
]
# A spectrum's significant amplitude (2 sigma): its sinusoids add up to about 2 sigma at most
# times, so the limits are below a single line's.
SignificantAngle = Annotated[
    float, _scalar("a significant amplitude in [0, 20] deg", lambda x: 0.0 <= x <= 20.0)
]
SignificantLinear = Annotated[
    float, _scalar("a significant amplitude in [0, 10] m", lambda x: 0.0 <= x <= 10.0)
]
PeakPeriod = Annotated[float, _scalar("a peak period in [2, 3600] s", lambda x: 2.0 <= x <= 3600.0)]
Gamma = Annotated[float, _scalar("a peak enhancement gamma in [1, 10]", lambda x: 1.0 <= x <= 10.0)]


def _whole(expected: str, lo: int, hi: int) -> PlainValidator:
    """Check a whole number in [lo, hi] (a float such as 40.0 is refused: counts are exact)."""

    def check(v: object) -> int:
        if isinstance(v, bool) or not isinstance(v, int) or not lo <= v <= hi:
            raise PydanticCustomError(
                _ERR, "expected {expected}, got {got}", {"expected": expected, "got": _show(v)}
            )
        return v

    return PlainValidator(check)


MOTIONS: tuple[str, ...] = ("pitch", "roll", "yaw", "surge", "sway", "heave")
ANGULAR: tuple[str, ...] = ("pitch", "roll", "yaw")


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


class _Spectrum(_Model):
    """A motion's spectrum: shape, peak period, line count and seed (amplitude in subclasses)."""

    spectrum: Literal["pierson-moskowitz", "jonswap"]
    peak_period_s: PeakPeriod
    gamma: Gamma = 3.3
    components: Annotated[int, _whole("a whole number of sinusoids in [4, 400]", 4, 400)] = 40
    seed: Annotated[int, _whole("a whole-number seed in [0, 2**63)", 0, 2**63 - 1)] = 0

    @model_validator(mode="after")
    def _gamma_only_for_jonswap(self) -> _Spectrum:
        # A gamma beside Pierson-Moskowitz would be silently ignored: say so instead.
        if self.spectrum != "jonswap" and "gamma" in self.model_fields_set:
            raise PydanticCustomError(
                _ERR, 'gamma: JONSWAP\'s peak enhancement; give spectrum = "jonswap" or drop it'
            )
        return self

    #: The significant amplitude's unit, for the record's text.
    _UNIT: ClassVar[str] = ""

    def _significant(self) -> float:
        raise NotImplementedError

    def _wave(
        self, amplitude: float, period_s: float, phase_deg: float
    ) -> AngularWave | LinearWave:
        raise NotImplementedError

    def waves(self) -> tuple[AngularWave | LinearWave, ...]:
        """Return the drawn sinusoids."""
        # gamma = 1 is Pierson-Moskowitz, whatever the shape's name.
        gamma = self.gamma if self.spectrum == "jonswap" else 1.0
        lines = draw_lines(
            self.spectrum,
            self._significant(),
            self.peak_period_s,
            gamma,
            self.components,
            self.seed,
        )
        return tuple(self._wave(a, t, p) for a, t, p in lines)

    def summary(self) -> str:
        """Return a short text: shape, significant amplitude, peak, lines, seed."""
        gamma = f" gamma {self.gamma:g}" if self.spectrum == "jonswap" else ""
        return (
            f"{self._significant():g} {self._UNIT} significant, {self.spectrum}{gamma}, "
            f"peak {self.peak_period_s:g} s, {self.components} lines, seed {self.seed}"
        )


class AngularSpectrum(_Spectrum):
    """Pitch, roll or yaw by its spectrum: significant amplitude (deg, 2 sigma), peak (s)."""

    significant_amplitude_deg: SignificantAngle
    _UNIT: ClassVar[str] = "deg"

    def _significant(self) -> float:
        return self.significant_amplitude_deg

    def _wave(self, amplitude: float, period_s: float, phase_deg: float) -> AngularWave:
        return AngularWave(amplitude_deg=amplitude, period_s=period_s, phase_deg=phase_deg)


class LinearSpectrum(_Spectrum):
    """Surge, sway or heave by its spectrum: significant amplitude (m, 2 sigma), peak (s)."""

    significant_amplitude_m: SignificantLinear
    _UNIT: ClassVar[str] = "m"

    def _significant(self) -> float:
        return self.significant_amplitude_m

    def _wave(self, amplitude: float, period_s: float, phase_deg: float) -> LinearWave:
        return LinearWave(amplitude_m=amplitude, period_s=period_s, phase_deg=phase_deg)


def _draw_spectra(data: dict[str, Any], source: str) -> dict[str, Any]:
    """Replace every motion given as a spectrum table by its drawn sinusoids.

    The description gains one clause per drawn motion, so the record says where the lines
    came from; errors name the file and the field (``roll.peak_period_s``).
    """
    out = dict(data)
    drawn = []
    for name in MOTIONS:
        table = data.get(name)
        if not isinstance(table, dict):
            continue
        model: type[AngularSpectrum] | type[LinearSpectrum] = (
            AngularSpectrum if name in ANGULAR else LinearSpectrum
        )
        try:
            spec = validate(model, table, "")
        except ConfigError as err:
            raise ConfigError(f"{source}: {name}.{err}") from None
        out[name] = [w.model_dump() for w in spec.waves()]
        drawn.append(f"{name} {spec.summary()}")
    if drawn:
        text = str(data.get("description", "")).strip()
        out["description"] = "; ".join(([text] if text else []) + drawn)
    return out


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
        data = packaged_table("sea", spec)
        return validate(SeaSpec, _draw_spectra(data, f"sea {spec}"), f"sea {spec}")
    path = Path(spec)
    if not path.exists():
        raise ConfigError(
            f"{spec}: no such sea-state file or preset (presets: {', '.join(SEA_PRESETS)})"
        )
    return validate(SeaSpec, _draw_spectra(read_table(path), str(spec)), str(spec))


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
