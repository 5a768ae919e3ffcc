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
fit_to_base(base, options, has_theta)
    The aligner options and the swaying-base model for the base.
base_warnings(base, warnings)
    On a swaying base the still-base checks are dropped; ``base_swaying`` only where the
    swaying-base model cannot be used (no encoder angle).
"""

from __future__ import annotations

import math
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
    "STILL_BASE_CHECKS",
    "SWAY_LEVER_SIGMA_M",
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

#: Prior 1-sigma of each component of the lever arm from the ship's centre of rotation, m (a
#: ship's IMU sits within tens of metres of it; the sway makes it observable).
SWAY_LEVER_SIGMA_M: float = 10.0

#: The data checks built for a still base (checks.rs: the mean Earth rate for the latitude, the
#: x/y share of the turning rate for the axis tilt, the encoder against the z gyro). On a
#: swaying base they see the sway and would name a wrong cause, so they are not reported there;
#: the swaying-base filter's own innovation monitors stay.
STILL_BASE_CHECKS: tuple[str, ...] = (
    "axis_tilt",
    "latitude_mismatch",
    "encoder_scale",
    "encoder_latency",
)

_MODEL_TEXT = "swaying-base model (lever arm to the centre of rotation, linear-motion states"

#: Coarse window on a swaying base, s: its heading lives in the velocity integral's Earth-rate
#: share (g Omega cos L t^2/2), which grows fourfold from 60 s to 120 s against a bounded sway
#: velocity (measured: moderate sea 15,600" at 60 s, 2,500" at 120 s, inside the fine
#: filter's linear range).
SWAY_COARSE_S: float = 120.0


def fit_to_base(
    base: BaseMotion, options: Any, has_theta: bool = True, duration_s: float = math.inf
) -> tuple[BaseMotion, Any, dict[str, Any] | None]:
    """Return the base, the aligner options and the swaying-base model for the core.

    A swaying base with the encoder angle is aligned with the swaying-base model (the core's
    ``align::sway``: the lever arm to the centre of rotation, the linear motion, and with the
    encoder aid the carrier's yaw as states). The aid's three-axis mode is reduced to heading
    (the carrier pitches and rolls). A heading that only swings slowly (``slow_yaw_only``: a
    ship at anchor, periods beyond the log) cannot be told from a heading error by the aid,
    so the aid is turned off, even when asked for (measured, 60 runs: RMS/sigma of heading
    1.35 with it, 1.03 without). Without the encoder angle the carrier's rate cannot be told from
    the table's and the model is not used (``base_warnings`` then warns).

    Parameters
    ----------
    base : BaseMotion
        The base model.
    options : AlignOptions
        The aligner options (``encoder`` is read).
    has_theta : bool
        Whether the log has the encoder angle.
    duration_s : float
        The log's length, s (the coarse window is widened to ``SWAY_COARSE_S`` when the log
        holds twice that).

    Returns
    -------
    tuple
        ``(base, options, sway)``: the base with ``handled_by`` set when the model or the
        options changed, and the core's sway dict (None on a still base).
    """
    if not base.swaying or not has_theta:
        return base, options, None
    notes = []
    if base.slow_yaw_only and options.encoder != "off":
        notes.append("encoder aid off: a slow swing looks like a heading error to it")
        options = replace(options, encoder="off")
    elif options.encoder == "attitude":
        notes.append("encoder aid reduced to heading: the carrier pitches and rolls")
        options = replace(options, encoder="heading")
    if options.coarse_s < SWAY_COARSE_S <= duration_s / 2.0:
        notes.append(f"coarse window {SWAY_COARSE_S:.0f} s")
        options = replace(options, coarse_s=SWAY_COARSE_S)
    aid = options.encoder != "off"
    text = _MODEL_TEXT + (", carrier yaw)" if aid else ")")
    base = replace(base, handled_by="; ".join([text, *notes]))
    return base, options, {"lever_sigma": SWAY_LEVER_SIGMA_M}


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
    if base.handled_by.startswith(_MODEL_TEXT):
        # The swaying-base model accounted for the sway; the still-base data checks saw only
        # the sway. gyro_units reads large x/y rates between turns as degrees: a sway gives
        # them too, and the encoder agreeing with the z gyro (the detector's yaw channel)
        # says the gyros are in radians.
        dropped = STILL_BASE_CHECKS + (("gyro_units",) if base.yaw is not None else ())
        return [w for w in warnings if w.code not in dropped]
    # gyro_units reads large x/y rates between turns as degrees: a sway gives them too. When
    # the encoder agrees with the z gyro (the detector's yaw channel exists), the gyros are in
    # radians and the sway explains it; without an encoder it stays a gross fault.
    # Without an encoder, pitch or roll lines at a ship's periods (3-60 s, not the table's
    # turn) say the same: a unit error scales the Earth rate seen through the turn instead.
    ship_lines = any(
        line is not None and line.swaying and 3.0 <= line.period_s <= 60.0
        for line in (base.pitch, base.roll)
    )
    units_explained = base.yaw is not None or ship_lines
    sway_explains = SWAY_EXPLAINS + (("gyro_units",) if units_explained else ())
    gross = GROSS_FAULTS + (("gyro_units",) if not units_explained else ())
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
