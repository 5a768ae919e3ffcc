"""Is the base still or swaying? Read from the log itself (the core's ``base::detect``).

The 1 s block means of the gyros and of the specific-force magnitude are fitted with what a
still base gives while the IMU turns (the Earth rate seen through the turn, the turning rate's
share in each gyro, biases); a channel whose residual is well above the noise the log's own
sample scatter predicts sways. Each swaying channel is summarised by its dominant line.

API
---
BaseMotion, SwayLine
    The answer: ``model`` (``"still"`` or ``"swaying"``), pitch/roll/yaw/heave lines.
detect_base(log)
    Classify a log's base.
resolve_base(log, base)
    The base for ``--base auto|still|swaying``.
base_warnings(base, warnings)
    A swaying base's warning in place of the still-base checks it explains.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any

from rotalign import _core
from rotalign import units as u
from rotalign._errors import ConfigError
from rotalign.integrity import IntegrityWarning, warning
from rotalign.io import ImuLog

__all__ = [
    "BASE_CHOICES",
    "GROSS_FAULTS",
    "SWAY_EXPLAINS",
    "BaseMotion",
    "SwayLine",
    "base_warnings",
    "detect_base",
    "resolve_base",
]


@dataclass(frozen=True)
class SwayLine:
    """One channel after the still-base fit.

    Attributes
    ----------
    swaying : bool
        Residual above 3x the predicted noise and the absolute floor.
    rms : float
        Residual RMS: deg/s (pitch, roll, yaw rates) or ug (specific-force magnitude).
    noise : float
        The predicted noise of the same block means, same unit.
    period_s : float
        Period of the dominant line, s.
    amplitude : float
        Its amplitude: deg (angles) or m (heave).
    """

    swaying: bool
    rms: float
    noise: float
    period_s: float
    amplitude: float

    @classmethod
    def _from_core(cls, d: dict[str, Any], angular: bool) -> SwayLine:
        scale = u.DEG if angular else u.MICRO_G
        amp = d["amplitude"] / u.DEG if angular else d["amplitude"]
        return cls(
            swaying=bool(d["swaying"]),
            rms=d["rms"] / scale,
            noise=d["noise"] / scale,
            period_s=float(d["period"]),
            amplitude=float(amp),
        )

    def to_dict(self, angular: bool) -> dict[str, Any]:
        """Return the JSON object (units in the names)."""
        unit = "dps" if angular else "ug"
        return {
            "swaying": self.swaying,
            f"rms_{unit}": self.rms,
            f"noise_{unit}": self.noise,
            "period_s": self.period_s,
            ("amplitude_deg" if angular else "amplitude_m"): self.amplitude,
        }


@dataclass(frozen=True)
class BaseMotion:
    """The base's model and its sway.

    Attributes
    ----------
    model : str
        ``"still"`` or ``"swaying"``.
    source : str
        ``"detected"`` (from the log) or ``"given"`` (``--base still|swaying``).
    pitch, roll : SwayLine or None
        Carrier pitch and roll rate lines (None when the base was given, not detected).
    yaw : SwayLine or None
        Yaw (the z gyro less the encoder's turn); None without an encoder angle.
    heave : SwayLine or None
        Specific-force magnitude (heave and the lever arm's vertical acceleration).
    yaw_wander_arcsec, yaw_wander_noise_arcsec : float or None
        RMS of the detrended yaw angle (z gyro less encoder; a swing at anchor) and its
        still-base prediction, arcsec; None without an encoder angle.
    handled_by : str
        How the alignment accounted for the sway ("" when it did not).
    """

    model: str
    source: str = "detected"
    pitch: SwayLine | None = None
    roll: SwayLine | None = None
    yaw: SwayLine | None = None
    heave: SwayLine | None = None
    yaw_wander_arcsec: float | None = None
    yaw_wander_noise_arcsec: float | None = None
    handled_by: str = ""

    @property
    def swaying(self) -> bool:
        """True for a swaying base."""
        return self.model == "swaying"

    @property
    def slow_yaw_only(self) -> bool:
        """True when only the heading swings, slower than a minute (a ship at anchor)."""
        yaw = self.yaw
        others = (self.pitch, self.roll, self.heave)
        return (
            self.source == "detected"
            and yaw is not None
            and yaw.swaying
            and yaw.period_s >= 60.0
            and not any(line is not None and line.swaying for line in others)
        )

    def summary(self) -> str:
        """One line for the terminal: the model and the swaying channels' lines."""
        if not self.swaying:
            what = "detected" if self.source == "detected" else "given"
            return f"base: still ({what}: no motion above the sensor noise)"
        if self.source != "detected":
            return "base: swaying (given)"
        parts = [
            f"{name} {line.amplitude:.2g} deg/{line.period_s:.0f} s"
            for name, line in (("pitch", self.pitch), ("roll", self.roll), ("yaw", self.yaw))
            if line is not None and line.swaying and line.period_s < 60.0
        ]
        if self.yaw is not None and self.yaw.swaying and self.yaw.period_s >= 60.0:
            parts.append(f"slow yaw swing, {self.yaw_wander_arcsec or 0.0:.0f} arcsec RMS")
        if self.heave is not None and self.heave.swaying:
            parts.append(f"heave {self.heave.amplitude:.2g} m/{self.heave.period_s:.0f} s")
        line = "base: swaying (detected: " + ", ".join(parts) + ")"
        return f"{line}; {self.handled_by}" if self.handled_by else line

    def to_dict(self) -> dict[str, Any]:
        """Return the JSON object ``{model, source, pitch, roll, yaw, heave}``."""
        d: dict[str, Any] = {"model": self.model, "source": self.source}
        for name, line, angular in (
            ("pitch", self.pitch, True),
            ("roll", self.roll, True),
            ("yaw", self.yaw, True),
            ("heave", self.heave, False),
        ):
            d[name] = None if line is None else line.to_dict(angular)
        d["handled_by"] = self.handled_by or None
        d["yaw_wander_arcsec"] = self.yaw_wander_arcsec
        d["yaw_wander_noise_arcsec"] = self.yaw_wander_noise_arcsec
        return d


def detect_base(log: ImuLog) -> BaseMotion:
    """Classify the base of a log as still or swaying.

    Parameters
    ----------
    log : ImuLog
        At least 60 s of samples.

    Returns
    -------
    BaseMotion
        The model with each channel's residual, noise and dominant line.
    """
    t_start = float(log.t[0] - (log.t[1] - log.t[0])) if len(log) > 1 else 0.0
    d = _core.detect_base(log.t, log.dtheta, log.dv, log.theta, t_start)
    yaw = d["yaw"]
    wander, wander_noise = d["yaw_wander"], d["yaw_wander_noise"]
    return BaseMotion(
        model=str(d["model"]),
        pitch=SwayLine._from_core(d["pitch"], True),
        roll=SwayLine._from_core(d["roll"], True),
        yaw=None if yaw is None else SwayLine._from_core(yaw, True),
        heave=SwayLine._from_core(d["heave"], False),
        yaw_wander_arcsec=None if wander is None else wander / u.ARCSEC,
        yaw_wander_noise_arcsec=None if wander_noise is None else wander_noise / u.ARCSEC,
    )


#: The ``--base`` choices.
BASE_CHOICES: tuple[str, ...] = ("auto", "still", "swaying")

#: Checks built for a still base whose findings a swaying base explains: on a swaying log they
#: would name a wrong cause (calibrate the installation, fix the latitude ...), so the
#: ``base_swaying`` warning replaces them and lists them. A reversed encoder sense, wrong units,
#: gravity or the up axis are not sway effects and stay.
SWAY_EXPLAINS: tuple[str, ...] = (
    "axis_tilt",
    "latitude_mismatch",
    "innovation_velocity",
    "innovation_encoder",
    "encoder_scale",
    "encoder_latency",
    "bias_outside_prior",
    "bias_not_stationary",
    "disturbance",
    "coarse_sigma_large",
)


#: Faults of the log itself (axes, units, time base, the encoder column, lost records) under
#: which the detector's still-base form does not hold: a swaying verdict then says nothing,
#: and their own warnings name the fix.
GROSS_FAULTS: tuple[str, ...] = (
    "axis_not_up",
    "gravity_magnitude",
    "time_base",
    "encoder_sense",
    "encoder_units",
    "encoder_held",
    "records_lost",
)


def resolve_base(log: ImuLog, base: str = "auto") -> BaseMotion:
    """Return the base model: detected from the log (``auto``) or as given.

    Parameters
    ----------
    log : ImuLog
        The samples.
    base : str
        ``"auto"`` (detect; a log under 62 s is not checked and taken as still), ``"still"``
        or ``"swaying"``.

    Returns
    -------
    BaseMotion
        The model and, when detected, the sway's lines.
    """
    if base in ("still", "swaying"):
        return BaseMotion(model=base, source="given")
    if base != "auto":
        raise ConfigError(f"base: expected one of {', '.join(BASE_CHOICES)}, got {base!r}")
    # The core needs 60 whole 1 s blocks after the first sample.
    if log.duration_s < 62.0:
        return BaseMotion(model="still", source="not checked (log shorter than 62 s)")
    return detect_base(log)


#: What the encoder's heading-constancy aid assumes (a constant carrier heading) is what a slow
#: swing breaks; the checks that compare the encoder with the z gyro see the same swing.
_YAW_EXPLAINS: tuple[str, ...] = ("innovation_encoder", "encoder_scale", "encoder_latency")


def fit_to_base(base: BaseMotion, options: Any) -> tuple[BaseMotion, Any]:
    """Return the base and the aligner options adapted to it.

    A heading that only swings slowly (``slow_yaw_only``: a ship at anchor) breaks nothing but
    the encoder heading-constancy aid, which assumes a constant carrier heading; the gyros
    follow the swing. With ``encoder="auto"`` the aid is then turned off (measured: RMS/sigma
    of heading 15 with it, 0.98 without, 60 runs). Anything else is left to ``base_warnings``.

    Parameters
    ----------
    base : BaseMotion
        The base model.
    options : AlignOptions
        The aligner options (``encoder`` is read).

    Returns
    -------
    tuple
        ``(base, options)``, the base with ``handled_by`` set when the options changed.
    """
    if base.slow_yaw_only and options.encoder == "auto":
        base = replace(base, handled_by="encoder aid off: it assumes a constant carrier heading")
        options = replace(options, encoder="off")
    return base, options


def base_warnings(base: BaseMotion, warnings: list[IntegrityWarning]) -> list[IntegrityWarning]:
    """Return the warnings with a swaying base's own warning in place of those it explains.

    Parameters
    ----------
    base : BaseMotion
        The base model.
    warnings : list of IntegrityWarning
        The checks' and monitors' warnings of the still-base run.

    Returns
    -------
    list of IntegrityWarning
        Unchanged for a still base or a log with a gross fault (``GROSS_FAULTS``: its own
        warning names the fix); otherwise ``base_swaying`` first (naming the checks the
        sway tripped), then the warnings the sway does not explain.
    """
    if not base.swaying:
        return warnings
    if base.handled_by:
        # The alignment accounted for the swing; the encoder's own checks saw only the swing,
        # and so does the latitude check's vertical share (z gyro less encoder: the swing's
        # mean yaw rate, 2 deg over 480 s, is a fifth of the Earth's) when its latitude
        # estimate itself is within 3 sigma of the given one.
        def by_swing(w: IntegrityWarning) -> bool:
            if w.code in _YAW_EXPLAINS:
                return True
            if w.code != "latitude_mismatch":
                return False
            v = w.values
            est, given, sig = (
                v.get(k) for k in ("lat_estimate_rad", "lat_given_rad", "lat_sigma_rad")
            )
            if est is None or given is None or sig is None:
                return False
            return bool(abs(est - given) < 3.0 * sig)

        return [w for w in warnings if not by_swing(w)]
    # gyro_units reads large x/y rates between turns as degrees: a sway gives them too. When
    # the encoder agrees with the z gyro (the detector's yaw channel exists), the gyros are in
    # radians and the sway explains it; without an encoder it stays a gross fault.
    sway_explains = SWAY_EXPLAINS + (("gyro_units",) if base.yaw is not None else ())
    gross = GROSS_FAULTS + (("gyro_units",) if base.yaw is None else ())
    if any(w.code in gross for w in warnings):
        # The log's axes, units or time base are wrong: no sway can be judged from it.
        return warnings
    explained = [w.code for w in warnings if w.code in sway_explains]
    values: dict[str, float] = {}
    for name, line in (("pitch", base.pitch), ("roll", base.roll), ("yaw", base.yaw)):
        if line is not None and line.swaying:
            values[f"{name}_amplitude_deg"] = line.amplitude
            values[f"{name}_period_s"] = line.period_s
    if base.heave is not None and base.heave.swaying:
        values["heave_amplitude_m"] = base.heave.amplitude
        values["heave_period_s"] = base.heave.period_s
    w = warning("base_swaying", None, **values)
    if explained:
        w = replace(w, message=f"{w.message}; checks the sway tripped: {', '.join(explained)}")
    return [w, *(x for x in warnings if x.code not in sway_explains)]
