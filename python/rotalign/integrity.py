"""Integrity warnings: the core's findings worded as the likely cause and the option that fixes it.

The core measures (``rotalign-core`` ``checks``, the innovation monitors); this module words
each finding once. A warning is one line, printed on stderr by ``rotalign align`` and stored in
the result JSON as ``{"code", "message", ...values}``; ``--strict`` exits with status 3 when
there is any. Clean logs raise none.

API
---
CODES
    Every stable code, mapped to its message template.
IntegrityWarning
    One warning: ``code``, ``message``, ``values`` (SI, names carry units), ``intervals`` (s).
from_finding(finding)
    Word one core finding (``{"code", "values", "intervals"}``).
warning(code, **values)
    A warning raised on the Python side (``short_window``).
check_time_base(log)
    Refuse a log whose sample interval no IMU has (time in ms or us): ``LogError``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from rotalign import units as u
from rotalign._errors import LogError

if TYPE_CHECKING:
    from rotalign.io import ImuLog

__all__ = [
    "CODES",
    "IMU_RATE_HZ",
    "IntegrityWarning",
    "check_time_base",
    "from_finding",
    "from_reader",
    "warning",
]

#: Plausible IMU output rates, Hz (the core's ``checks::IMU_RATE_HZ``).
IMU_RATE_HZ = (5.0, 1e5)

_DEG, _DPH, _UG = u.DEG, u.DEG_PER_HOUR, u.MICRO_G


def _deg(v: dict[str, float], k: str) -> str:
    return f"{v.get(k, math.nan) / _DEG:.3f} deg"


def _encoder_sense(v: dict[str, float]) -> str:
    return (
        f"the encoder angle runs opposite to the z gyro (ratio {v.get('ratio', math.nan):.6g}): "
        "reversed encoder sense (or a z gyro sign flipped)? use --theta-sign -1"
    )


def _encoder_units(v: dict[str, float]) -> str:
    r = abs(v.get("ratio", math.nan))
    # Degrees read as radians make the angle 57.3 times the gyro's; radians read as degrees 1/57.3.
    # (NaN, a ratio not computed, reads as the common case: degrees.)
    unit, option = ("radians where degrees were declared", "rad") if r < 1.0 else ("degrees", "deg")
    return (
        f"the encoder angle is {r:.6g} times the z-gyro angle: encoder in {unit}? "
        f"use --theta-units {option}"
    )


def _encoder_scale(v: dict[str, float]) -> str:
    r, s = v.get("ratio", math.nan), v.get("ratio_sigma", math.nan)
    if abs(r) < 0.01:
        return (
            f"the encoder angle barely moves ({r:.3g} times the z-gyro angle) while the IMU "
            "turns: a stuck or wrong theta column? --theta-scale cannot fix that; check the "
            "column, or drop it (without theta only the IMU attitude is reported)"
        )
    if abs(r) > 10.0:
        # Far from 1: a column in counts (or another unit), stated as the counts a turn.
        return (
            f"the encoder angle is {r:.8g} (1-sigma {s:.2g}) times the z-gyro angle, "
            f"{abs(r) * 2.0 * math.pi:.6g} counts a turn: encoder logged in counts? use "
            f"--theta-scale {1.0 / abs(r):.8g}" + (" --theta-sign -1" if r < 0 else "")
        )
    return (
        f"the encoder angle is {r:.8g} (1-sigma {s:.2g}) times the z-gyro angle: encoder scale "
        f"error (use --theta-scale {1.0 / r:.8g}), or a z-gyro scale factor beyond the "
        "tuning's (a lower grade: use --sensor, with its gyro scale_factor_ppm)?"
    )


def _encoder_latency(v: dict[str, float]) -> str:
    t, s = v.get("latency_s", math.nan), v.get("latency_sigma_s", math.nan)
    return (
        f"the encoder lags the gyros by {t * 1e3:.4g} ms (1-sigma {s * 1e3:.2g} ms): encoder "
        f"latency? use --encoder-latency-s auto (or {t:.6g})"
    )


def _records_lost(v: dict[str, float]) -> str:
    lost, rep = v.get("lost", 0.0), v.get("repeated", 0.0)
    first = v.get("first_s", math.nan)
    end = f"--end-s {max(first - 1.0, 0.0):.6g} (before the first)" if math.isfinite(first) else ""
    instants = v.get("instants", lost + rep)
    # A gap over the start or end of a turntable ramp: the rate inside it is not known, so the
    # count is the range the rates around it allow (from rest: at least, since records lost at
    # rest carry no turn).
    if v.get("lost_unbounded", 0.0) > 0.0:
        count = f"at least {lost:.0f} record(s) lost (a gap from rest: those at rest carry no turn)"
    elif v.get("lost_max", lost) > lost:
        count = (
            f"{lost:.0f} to {v['lost_max']:.0f} records lost (the gap holds a change of the "
            "table's acceleration, so its rate is known only within that range)"
        )
    else:
        count = f"{lost:.0f} record(s) lost"
    return (
        f"the z gyro against the encoder steps by whole samples' turns at {instants:.0f} "
        f"instant(s), first at {first:.6g} s: {count} and {rep:.0f} repeated "
        "(time stamps made from a counter hide them; each shifts the gyro against the encoder "
        "and the carrier heading by that turn): re-export the log with its real time stamps, "
        f"or use {end or '--start-s/--end-s around them'}"
    )


def _encoder_held(v: dict[str, float]) -> str:
    n = v.get("hold_samples", math.nan)
    stale = v.get("stale_end_rad", math.nan) / _DEG
    end = v.get("last_still_s")
    fix = (
        f"use --end-s {end:.6g} (in the last still stretch, where the reading is fresh)"
        if end is not None
        else "log the encoder at the IMU rate"
    )
    return (
        f"the encoder column holds each reading for {n:.3g} samples while the table turns (an "
        f"encoder read slower than the IMU): the carrier heading takes the last reading, up to "
        f"{stale:.3g} deg stale here, and --encoder-latency-s cannot undo a hold; {fix}"
    )


def _latitude(v: dict[str, float]) -> str:
    return (
        f"the Earth rate says latitude {_deg(v, 'lat_estimate_rad')} (1-sigma "
        f"{_deg(v, 'lat_sigma_rad')}), not the given {_deg(v, 'lat_given_rad')}: wrong "
        "latitude or its sign, a flipped gyro axis, or gyro biases beyond the tuning's prior? "
        "fix --lat-deg, the axes (--imu-frame/--imu-axes) or the tuning (--sensor)"
    )


def _imu_axes(v: dict[str, float]) -> str:
    return (
        f"the gyros' Earth rate and the accelerometers' up agree only with the x, y axes of one "
        f"triad negated (latitude {_deg(v, 'lat_estimate_rad')} as read, "
        f"{_deg(v, 'lat_flipped_rad')} with the flip, 1-sigma {_deg(v, 'lat_sigma_rad')}; "
        f"given {_deg(v, 'lat_given_rad')}): gyro and accelerometer axes disagree, the heading "
        "is then 180 deg off. Negate x, y of the wrong triad: accelerometers --accel-axes "
        "x=L,y=B,z=U, or gyros --imu-axes x=L,y=B,z=U --accel-axes rfu (for an rfu log; "
        "compose with your --imu-axes otherwise)"
    )


def _gyro_units(v: dict[str, float]) -> str:
    r = v.get("earth_rate_ratio", math.nan)
    where = "the still IMU's gyros" if v.get("still", 0.0) else "the x/y gyros between turns"
    if r < 1.0:
        return (
            f"{where} read {r:.3g} times the Earth rate: gyros in radians declared as degrees? "
            "use --gyro-units rad (increments) or rad/s (rates)"
        )
    return (
        f"{where} read {r:.3g} times the Earth rate (degrees read as radians give 57.3): gyro "
        "units? use --gyro-units deg (increments) or deg/s (rates); the encoder and latitude "
        "checks wait for it"
    )


def _gravity(v: dict[str, float]) -> str:
    g, e = v.get("gravity_mps2", math.nan), v.get("expected_mps2", math.nan)
    return (
        f"mean |f| = {g:.6g} m/s^2, normal gravity at the site is {e:.6g} m/s^2: accelerometer "
        "units or scale, or the height? check --accel-units and --height-m; or accelerometers "
        "of a lower grade than the tuning (bias, scale factor): use --sensor"
    )


def _axis(v: dict[str, float]) -> str:
    up, turn = v.get("up_tilt_rad", math.nan), v.get("turn_axis_tilt_rad", math.nan)
    seen = (
        f"gravity is {_deg(v, 'up_tilt_rad')} from the IMU's +z axis and the turning "
        f"{_deg(v, 'turn_axis_tilt_rad')} from z"
    )
    near = math.radians(30.0)  # the check's own limit (checks.rs MAX_AXIS_TILT)
    # Which of the two disagrees with z says which mapping is wrong (NaN: neither is known).
    if turn <= near and up >= math.pi - near:
        cause = "the IMU's z axis points down (FRD read as RFU)? use --imu-frame frd"
    elif turn <= near:
        cause = (
            "the table turns about z but gravity is not along it: the accelerometers mounted "
            "in other axes than the gyros? map them with --accel-axes"
        )
    elif up <= near:
        cause = (
            "gravity is along z but the table turns about another axis: the gyros mounted in "
            "other axes than the accelerometers? map the gyros with --imu-axes and the "
            "accelerometers with --accel-axes"
        )
    else:
        cause = "the IMU's up axis is another sensor axis? map it to U with --imu-axes"
    return f"{seen}: {cause}"


def _time_base(v: dict[str, float]) -> str:
    return (
        f"the sample rate is {v.get('imu_rate_hz', math.nan):.6g} Hz, implausible for an IMU: "
        "time in ms or us? use --time-units"
    )


def _not_turning(v: dict[str, float]) -> str:
    return (
        f"the IMU never turns (z gyro {_deg(v, 'gyro_range_rad')}) though the encoder moves "
        f"{_deg(v, 'encoder_range_rad')}: the heading is bias-limited; check the turntable and "
        "the encoder column"
    )


def _bias(v: dict[str, float]) -> str:
    axis = "xyz"[int(v.get("axis", 0)) % 3]
    if "gyro_bias_radps" in v:
        size = f"gyro {axis} bias {v['gyro_bias_radps'] / _DPH:.4g} deg/h"
        prior = f"{v.get('prior_sigma_radps', math.nan) / _DPH:.3g} deg/h"
        opt = "--gyro-bias-dph"
    else:
        size = f"accelerometer {axis} bias {v.get('accel_bias_mps2', math.nan) / _UG:.4g} ug"
        prior = f"{v.get('prior_sigma_mps2', math.nan) / _UG:.3g} ug"
        opt = "--accel-bias-ug"
    return (
        f"estimated {size} is beyond 5 sigma of its prior {prior}: wrong tuning or units "
        f"(or the height)? use --sensor or {opt}"
    )


def _bias_not_stationary(v: dict[str, float]) -> str:
    d = v.get("heading_difference_rad", math.nan) / u.ARCSEC
    s = v.get("sigma_rad", math.nan) / u.ARCSEC
    b = v.get("east_gyro_bias_change_radps", math.nan) / _DPH
    half = v.get("half_s", math.nan)
    return (
        f"the gyro bias was not constant over the log: the headings of its two {half:.0f} s "
        f"halves differ by {d:.0f} arcsec (+- {s:.0f}, {abs(d / s):.1f} sigma): the east gyro "
        f"bias of the first half exceeds the second's by {b:.3g} deg/h, a warm-up or drift the "
        "tuning does not model, so the heading may be off beyond its sigma; give the sensor's "
        "warm-up to the tuning (a --sensor file with gyro.warmup), or log after the IMU has "
        "warmed up (drop the start with --start-s)"
    )


def _coarse(v: dict[str, float]) -> str:
    s = v.get("sigma_heading_rad", math.nan)
    # Beyond half a turn a linearised sigma is no angle: it says only that the window left the
    # heading open.
    sigma = f"{s / _DEG:.3g} deg" if s <= math.pi else "beyond 180 deg"
    if v.get("whole_circle", 0.0) > 0.0:
        # The Gaussian sum searched the whole circle: the coarse window's length no longer
        # matters, and the answer's sigma is what the log allows.
        return (
            f"the coarse heading 1-sigma ({sigma}) is beyond the linearised fine filter's range: "
            "the whole circle was searched (a Gaussian sum of the filter) and the answer's sigma "
            "is what this log allows; a scheme that turns (the x/y gyro biases then cancel), "
            "a longer log while it turns, or a better gyro narrows it"
        )
    return (
        f"the coarse heading 1-sigma ({sigma}) is too large for the linearised fine "
        "filter: log too short or latitude too high? use a longer log or --coarse-s"
    )


def _heading_prior_tight(v: dict[str, float]) -> str:
    p = v.get("prior_rad", math.nan) / _DEG
    c = v.get("coarse_sigma_heading_rad", math.nan) / _DEG
    used = v.get("used_rad", math.nan) / _DEG
    return (
        f"the heading prior ({p:.3g} deg) is tighter than the coarse stage's own 1-sigma "
        f"({c:.3g} deg) the filter starts from; {used:.3g} deg was used instead: drop "
        "--heading-prior-deg (or give one >= the coarse sigma; a longer --coarse-s tightens it)"
    )


def _tuning_mismatch(v: dict[str, float]) -> str:
    # The advised density is the larger of the log's white estimate and its one-sample scatter
    # (the scale the check judges), so following it silences the check.
    parts = []
    # A gyro whose noise is not white plus round-off (an undithered pulse counter, a rocking
    # vehicle: the cluster line's misfit) has no ARW to tune by: --tune auto and the
    # --arw-dpsh advice would book the pulses or the vibration as attitude random walk and
    # widen sigma for nothing (the real PSINS RLG log: 2,254" against 324"). Only the sensor's
    # own file (its pulse as quantization_arcsec) is advised there.
    gyro_white = v.get("log_gyro_white_fits", 1.0) > 0.0
    accel_white = v.get("log_accel_white_fits", 1.0) > 0.0
    white = gyro_white and accel_white
    if v.get("gyro_mismatch", 1.0) > 0.0:
        k = u.DEG_PER_SQRT_HOUR
        g = v.get("log_gyro_white_rad_per_sqrt_s", math.nan) / k
        gs = v.get("log_gyro_white_sigma_rad_per_sqrt_s", math.nan) / k
        advice = max(g, v.get("log_gyro_scatter_rad_per_sqrt_s", math.nan) / k)
        t = v.get("tuning_gyro_white_rad_per_sqrt_s", math.nan) / k
        if gyro_white:
            parts.append(
                f"gyro white noise {g:.3g} +- {gs:.2g} deg/sqrt(h) against the tuning's {t:.3g} "
                f"(use --arw-dpsh {advice:.3g})"
            )
        else:
            scatter = v.get("log_gyro_scatter_rad_per_sqrt_s", math.nan) / k
            misfit = v.get("log_gyro_misfit", math.nan)
            parts.append(
                f"gyro scatter {scatter:.3g} deg/sqrt(h) against the tuning's {t:.3g}, and not "
                f"white noise (cluster misfit chi2/dof {misfit:.3g}: a pulse counter's "
                "quantisation or a vibration)"
            )
    if v.get("accel_mismatch", 0.0) > 0.0:
        k = u.MICRO_G_PER_SQRT_HZ
        a = v.get("log_accel_white_m_per_s_per_sqrt_s", math.nan) / k
        a_s = v.get("log_accel_white_sigma_m_per_s_per_sqrt_s", math.nan) / k
        advice = max(a, v.get("log_accel_scatter_m_per_s_per_sqrt_s", math.nan) / k)
        t = v.get("tuning_accel_white_m_per_s_per_sqrt_s", math.nan) / k
        if accel_white:
            parts.append(
                f"accelerometer white noise {a:.3g} +- {a_s:.2g} ug/sqrt(Hz) against the "
                f"tuning's {t:.3g} (use --vrw-ugrthz {advice:.3g})"
            )
        else:
            scatter = v.get("log_accel_scatter_m_per_s_per_sqrt_s", math.nan) / k
            misfit = v.get("log_accel_misfit", math.nan)
            parts.append(
                f"accelerometer scatter {scatter:.3g} ug/sqrt(Hz) against the tuning's {t:.3g}, "
                f"and not white noise (cluster misfit chi2/dof {misfit:.3g}: a vibration)"
            )
    if white:
        fix = "give its --sensor file or use --tune auto"
    else:
        # --tune auto would take what is not white noise for an ARW/VRW and widen sigma for
        # nothing; a vibration the accelerometers see is the base's, not the sensor's.
        fixes = []
        if v.get("gyro_mismatch", 1.0) > 0.0:
            fixes.append(
                "give its --sensor file (the gyro's pulse as quantization_arcsec)"
                if not gyro_white
                else "give its --sensor file"
            )
        if v.get("accel_mismatch", 0.0) > 0.0 and not accel_white:
            fixes.append("the accelerometers see the base vibrate: align with the carrier still")
        fix = "; ".join(fixes) + " (not --tune auto: it would book this as white noise)"
    # A vibration alone is the base's motion, not a quieter sensor's tuning.
    sensor = white or v.get("gyro_mismatch", 1.0) > 0.0
    lead = "the tuning is for a quieter sensor, so the sigma" if sensor else "the sigma"
    return f"the log's own {'; '.join(parts)}: {lead} is too small and the monitors cry wolf; {fix}"


def _coning(v: dict[str, float]) -> str:
    return (
        "the rotation per sample is too large even for the best coning correction (residual "
        "above 0.1 sigma): raise the IMU rate"
    )


def _innovation_velocity(v: dict[str, float]) -> str:
    # On a still base the innovation is the accelerometer noise of one filter step (the
    # tuning's VRW) and the base's micro-motion (sigma_v, read from the log): mean NIS 1.
    k, n = v.get("windows_flagged", math.nan), v.get("windows", math.nan)
    where = f" in {k:.0f} of {n:.0f} windows" if math.isfinite(k) and math.isfinite(n) else ""
    nis = v.get("mean_nis", math.nan)
    level = f" (mean NIS {nis:.3g}, 1 on a still base)" if math.isfinite(nis) else ""
    return (
        f"zero-velocity innovations are outside their chi-square band{where}{level}: the base "
        "moved there (intervals listed), or, throughout, the accelerometers or the base are "
        "noisier than the tuning's VRW and sigma_v say (use --vrw-ugrthz or --sigma-v-mps)"
    )


def _innovation_encoder(v: dict[str, float]) -> str:
    return (
        "encoder innovations are outside their chi-square band: encoder fault or axis tilt? "
        "check the encoder options, or --encoder off"
    )


def _axis_tilt(v: dict[str, float]) -> str:
    t = v.get("tilt_rad", math.nan) / _DEG * 3600.0
    return (
        f"the x/y gyros see {t:.3g} arcsec of the turning rate, more than the tuning's "
        "misalignment allows: gyros misaligned to the axis (a level error of about that size; "
        "give misalignment_arcsec in the --sensor file) or the IMU tilted on its table (the "
        "carrier attitude through the encoder is off by it: calibrate the installation)"
    )


def _disturbance(v: dict[str, float]) -> str:
    n = v.get("bursts", math.nan)
    count = f"{n:.0f} burst(s)" if math.isfinite(n) else "bursts"
    return (
        f"the carrier was disturbed in {count}: the filter absorbed them as velocity steps or "
        "attitude noise and down-weighted them (intervals listed)"
    )


def _base_swaying(v: dict[str, float]) -> str:
    lines = [
        f"{n} {v[f'{n}_amplitude_deg']:.2g} deg/{v[f'{n}_period_s']:.0f} s"
        for n in ("pitch", "roll", "yaw")
        if f"{n}_amplitude_deg" in v
    ]
    if "heave_amplitude_m" in v:
        lines.append(f"heave {v['heave_amplitude_m']:.2g} m/{v['heave_period_s']:.0f} s")
    seen = f" ({', '.join(lines)})" if lines else ""
    return (
        f"the base sways{seen} and the log has no encoder angle: the swaying-base model needs "
        "it to tell the carrier's rate from the table's, so this attitude and its sigma come "
        "from the still-base filter and are not valid (a moored ship's sway puts them "
        "thousands of arcsec off); log the encoder angle (theta), or align with the carrier "
        "still; --base still only if the motion is not the carrier's"
    )


def _short_window(v: dict[str, float]) -> str:
    return (
        f"coarse window shortened to {v.get('coarse_s', math.nan):g} s (half of the "
        f"{v.get('duration_s', math.nan):g} s log)"
    )


#: Every stable code and its wording (the contract of issue #7).
CODES: dict[str, Any] = {
    "encoder_sense": _encoder_sense,
    "encoder_units": _encoder_units,
    "encoder_scale": _encoder_scale,
    "encoder_latency": _encoder_latency,
    "encoder_held": _encoder_held,
    "records_lost": _records_lost,
    "latitude_mismatch": _latitude,
    "imu_axes_mismatch": _imu_axes,
    "gyro_units": _gyro_units,
    "gravity_magnitude": _gravity,
    "axis_not_up": _axis,
    "time_base": _time_base,
    "not_turning": _not_turning,
    "bias_outside_prior": _bias,
    "bias_not_stationary": _bias_not_stationary,
    "coarse_sigma_large": _coarse,
    "heading_prior_tight": _heading_prior_tight,
    "tuning_mismatch": _tuning_mismatch,
    "coning": _coning,
    "innovation_velocity": _innovation_velocity,
    "innovation_encoder": _innovation_encoder,
    "disturbance": _disturbance,
    "short_window": _short_window,
    "axis_tilt": _axis_tilt,
    "base_swaying": _base_swaying,
}


@dataclass(frozen=True)
class IntegrityWarning:
    """One integrity warning.

    Attributes
    ----------
    code : str
        Stable code (a key of ``CODES``).
    message : str
        One line: what was seen, the likely cause and the option that fixes it.
    values : dict of str to float
        The statistics behind it (SI; each name carries its unit; a reader's note may carry
        lists, e.g. time spans).
    intervals : list of tuple of float
        Time intervals it refers to, s.
    """

    code: str
    message: str
    values: dict[str, Any] = field(default_factory=dict)
    intervals: list[tuple[float, float]] = field(default_factory=list)

    def to_dict(self) -> dict[str, Any]:
        """Return the JSON object ``{"code", "message", ...values, "intervals"?}``."""
        d: dict[str, Any] = {"code": self.code, "message": self.message, **self.values}
        if self.intervals:
            d["intervals"] = [list(iv) for iv in self.intervals]
        return d


def warning(
    code: str, intervals: list[tuple[float, float]] | None = None, **values: float
) -> IntegrityWarning:
    """Return the warning of ``code`` with ``values`` (SI), worded.

    Parameters
    ----------
    code : str
        A key of ``CODES``.
    intervals : list of tuple of float, optional
        Time intervals, s.
    **values : float
        The statistics behind it.

    Returns
    -------
    IntegrityWarning
        The warning.
    """
    words = CODES.get(code)
    message = words(values) if words is not None else f"integrity finding {code}"
    return IntegrityWarning(code, message, dict(values), list(intervals or []))


def from_reader(code: str, message: str, values: dict[str, Any]) -> IntegrityWarning:
    """Carry a reader's note as a warning, worded by the reader.

    The notes of ``rotalign.readers`` (``IoWarning``): gaps filled, header defaults, columns
    ignored, disturbance bursts.
    """
    return IntegrityWarning(code, message, dict(values))


def from_finding(finding: dict[str, Any]) -> IntegrityWarning:
    """Word one core finding ``{"code", "values", "intervals"}``."""
    ivs = [(float(a), float(b)) for a, b in finding.get("intervals", [])]
    values = {str(k): float(v) for k, v in finding.get("values", {}).items()}
    return warning(str(finding["code"]), ivs, **values)


def check_time_base(log: ImuLog) -> None:
    """Refuse a log whose median sample interval is implausible for an IMU.

    Time in ms or us makes every interval 1000 or 10^6 times too long: the Earth rate, gravity
    and every rate would then be read wrong by that factor, so the log is refused before any
    other check (whose messages would name the wrong cause).

    Parameters
    ----------
    log : ImuLog
        The samples.

    Raises
    ------
    LogError
        One line naming the file, column t, the rate found and the plausible range.
    """
    if len(log) < 2:
        return
    dt = float(np.median(np.diff(log.t)))
    if dt <= 0.0:
        return  # validate_log names the non-increasing time stamps
    rate = 1.0 / dt
    lo, hi = IMU_RATE_HZ
    if not lo <= rate <= hi:
        raise LogError(
            f"{log.source or 'log'}: column t: median sample interval {dt:.6g} s = {rate:.6g} Hz "
            f"(expected an IMU rate of {lo:g} Hz to {hi:g} Hz; time_base: time in ms or us? "
            "use --time-units)"
        )
