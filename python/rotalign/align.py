"""Alignment of an IMU log: coarse (inertial-frame or analytic), then the fine Kalman filter.

API
---
Tuning
    The filter's sensor specification in datasheet units (deg/sqrt(h), ug/sqrt(Hz), deg/h, ug,
    ppm, arcsec): ``Tuning.default()`` (used when none is given: the §7 tuning
    ``Tuning.navigation_grade()`` plus the typical FOG terms, considered), ``Tuning.from_sensor``
    (from a sensor spec or file), ``.with_overrides``.
AlignOptions
    Everything else the aligner can be told: filter step, coarse method and window, encoder
    aid, optional state blocks, passes, priors, measurement noise, history interval.
align(log, lat_deg=..., ...)
    Run it on an ``ImuLog`` or a log file; returns an ``AlignResult``.
AlignResult
    ``imu`` and ``carrier`` (``AttitudeResult``: heading/pitch/roll in deg with 1-sigma in
    arcsec), ``estimates`` (sensor errors in user units with 1-sigma), ``coarse``,
    ``history`` (``AlignHistory`` arrays), ``config``, ``warnings``; ``.to_dict()`` is the
    result JSON of ``rotalign align``.
core_config(lat_deg, height_m, tuning, options, has_theta, sway=None)
    The core's configuration for a tuning and options (also used by ``rotalign.montecarlo``).

Conventions: headings clockwise from true north in [0, 360) deg; errors are estimate minus
truth, and a heading error is +phi_U (docs/theory.md §0). The carrier attitude is
C_b^n = C_p^n Rz(theta)^T at the last sample and needs the encoder column; its heading sigma
adds the encoder error.
"""

from __future__ import annotations

import math
import os
import sys
import types
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from rotalign import __version__, _core
from rotalign import units as u
from rotalign._errors import ConfigError, RotalignError
from rotalign.base import GROSS_FAULTS, BaseMotion, base_warnings, fit_to_base, resolve_base
from rotalign.encoder import EncoderCorrection, correct_encoder
from rotalign.integrity import IntegrityWarning, check_time_base, from_finding, warning
from rotalign.io import ImuLog, validate_log
from rotalign.readers import read_log
from rotalign.schema import SCHEMA_VERSION
from rotalign.sensor_values import k_a_ppm, sensor_values, triad_si, triad_values

if TYPE_CHECKING:
    from rotalign.config import SensorSpec

__all__ = [
    "AlignHistory",
    "AlignOptions",
    "AlignResult",
    "AttitudeResult",
    "Tuning",
    "align",
]

Vec3 = tuple[float, float, float]

#: Optional state blocks of the fine filter (docs/theory.md §2.3), by configuration name.
OPTIONAL_STATES: tuple[str, ...] = (
    "gyro_scale_z",
    "gyro_asymmetry_z",
    "gyro_axis_misalignment",
    "gyro_markov",
    "lever_arm",
    "gyro_scale_xy",
    "gyro_asymmetry_xy",
    "gyro_cross_misalignment",
    "gyro_drift",
    "accel_drift",
)

# Floors keep a filter tuned from an ideal sensor well posed (a zero process noise or prior
# would claim perfect knowledge): 1 % of the navigation-grade default.
_FLOOR = {"arw": 1e-5, "vrw": 0.1, "gyro_bias": 2e-4, "accel_bias": 0.5}


#: The specification terms the default tuning considers (datasheet units, a sensor file's
#: ``gyro`` table). Only the terms a turntable turns into attitude error are worth their states:
#: the x/y gyros' share of the rotation rate M_xz, M_yz times 18 deg/s tilts the IMU by up to
#: 2|M| (20 arcsec covers typical FOG triads, the paper's 10 arcsec among them), and the z scale
#: factor and asymmetry drive the heading through the turns. A FOG's bias also settles after
#: turn-on (the paper's 0.005 deg/h over the first 200 s): a two-position log reads the change
#: between its positions as heading (up to 28 arcsec at 45 deg N against a 63 arcsec sigma;
#: left out, RMS/sigma was 1.08 over 1,000 runs), so the ramp is considered too. The x/y scale
#: factors and the other misalignments see only the Earth rate (20 ppm of 15 deg/h is 3e-4
#: deg/h, 1/60 of the bias prior) and are left out.
DEFAULT_FOG_SPEC: dict[str, Any] = {
    "gyro": {
        "scale_factor_ppm": (0.0, 0.0, 20.0),
        "asymmetry_ppm": (0.0, 0.0, 10.0),
        "misalignment_arcsec": {"xz": 20.0, "yz": 20.0},
        "ramp": {"delta_dph": (0.005, 0.005, 0.005), "duration_s": 200.0},
    },
    "accel": {},
}


def _three(v: list[float] | tuple[float, ...]) -> Vec3:
    return (v[0], v[1], v[2])


def _sensor_values(sensor: SensorSpec | str | Path) -> dict[str, Any]:
    """Return the sensor's full value dict (config validates a table that is not plain)."""
    if isinstance(sensor, (str, Path)):
        values = sensor_values(sensor)
        if values is not None:
            return values
    from rotalign.config import load_sensor

    return load_sensor(sensor).model_dump()


def _triad(kind: str, data: dict[str, Any]) -> dict[str, Any]:
    """Return a ``Tuning.spec`` triad's full value dict (config validates one not plain)."""
    values = triad_values(kind, data)
    if values is not None:
        return values
    from rotalign.config import AccelSpec, GyroSpec

    return (GyroSpec if kind == "gyro" else AccelSpec)(**data).model_dump()


def _vec3(v: float | tuple[float, ...] | list[float], name: str) -> Vec3:
    xs = [float(v)] * 3 if isinstance(v, (int, float)) else [float(x) for x in v]
    if len(xs) != 3 or not all(math.isfinite(x) and x >= 0.0 for x in xs):
        raise ConfigError(f"{name}: expected one or three finite numbers >= 0, got {v!r}")
    return (xs[0], xs[1], xs[2])


@dataclass(frozen=True)
class Tuning:
    """The filter's model of the sensor, in datasheet units.

    Attributes
    ----------
    name : str
        Where the values come from (recorded in the result's config).
    arw_dpsh : tuple of float
        Gyro angle random walk per axis, deg/sqrt(h).
    vrw_ug_per_sqrt_hz : tuple of float
        Accelerometer velocity random walk per axis, ug/sqrt(Hz).
    gyro_bias_dph : tuple of float
        1-sigma of the gyro biases at turn-on, deg/h.
    accel_bias_ug : tuple of float
        1-sigma of the accelerometer biases, ug.
    gyro_rrw_dph_per_sqrt_h : tuple of float
        Gyro bias random walk, deg/h/sqrt(h).
    accel_rw_ug_per_sqrt_h : tuple of float
        Accelerometer bias random walk, ug/sqrt(h).
    gyro_markov_dph : tuple of float or None
        Gauss-Markov gyro bias sigma, deg/h (adds the ``gyro_markov`` states).
    gyro_markov_tau_s : float
        Its correlation time, s.
    gyro_scale_z_ppm, gyro_asymmetry_z_ppm : float
        Priors of the rotation-axis gyro scale factor and asymmetry states, ppm.
    axis_misalignment_arcsec : float
        Prior of the x/y gyros' sensitivity to the rotation rate, arcsec.
    lever_arm_m : tuple of float
        Known offset of the accelerometers from the rotation axis (IMU frame), m; compensated.
    lever_arm_sigma_m : float
        Prior of the lever-arm states, m.
    spec : dict or None
        The sensor file's scale factors, asymmetries, misalignments and drift terms (its
        ``gyro`` and ``accel`` tables, datasheet units). Every non-zero term the filter does not
        estimate is carried as a considered (Schmidt) state, so the reported 1-sigma covers it.
    """

    name: str
    arw_dpsh: Vec3
    vrw_ug_per_sqrt_hz: Vec3
    gyro_bias_dph: Vec3
    accel_bias_ug: Vec3
    gyro_rrw_dph_per_sqrt_h: Vec3 = (0.0, 0.0, 0.0)
    accel_rw_ug_per_sqrt_h: Vec3 = (0.0, 0.0, 0.0)
    gyro_markov_dph: Vec3 | None = None
    gyro_markov_tau_s: float = 0.0
    gyro_scale_z_ppm: float = 20.0
    gyro_asymmetry_z_ppm: float = 10.0
    axis_misalignment_arcsec: float = 20.0
    lever_arm_m: tuple[float, float, float] = (0.0, 0.0, 0.0)
    lever_arm_sigma_m: float = 0.01
    spec: dict[str, Any] | None = None

    @classmethod
    def navigation_grade(cls) -> Tuning:
        """Return the docs/theory.md §7 tuning: a navigation-grade FOG, no specification terms.

        ARW 0.001 deg/sqrt(h), VRW 10 ug/sqrt(Hz), gyro bias 0.02 deg/h, accel bias 50 ug.
        The 12-state filter of the theory's tables; ``Tuning.default()`` adds the terms a
        real FOG has.
        """
        return cls(
            name="navigation-grade FOG default (ARW 0.001 deg/sqrt(h), VRW 10 ug/sqrt(Hz), "
            "gyro bias 0.02 deg/h, accel bias 50 ug)",
            arw_dpsh=(0.001,) * 3,
            vrw_ug_per_sqrt_hz=(10.0,) * 3,
            gyro_bias_dph=(0.02,) * 3,
            accel_bias_ug=(50.0,) * 3,
        )

    @classmethod
    def default(cls) -> Tuning:
        """Return the tuning used when none is given.

        ``navigation_grade()`` and, considered so that the 1-sigma covers them
        (``DEFAULT_FOG_SPEC``), the typical FOG terms that reach the attitude on a turntable:
        the x/y gyros' sensitivity to the rotation rate (20 arcsec), the rotation-axis scale
        factor and asymmetry (20, 10 ppm) and the bias's settling after turn-on (a 0.005 deg/h
        ramp over the first 200 s).
        """
        return replace(
            cls.navigation_grade(),
            name="navigation-grade FOG default (ARW 0.001 deg/sqrt(h), VRW 10 ug/sqrt(Hz), "
            "gyro bias 0.02 deg/h, accel bias 50 ug; considers 20 arcsec x/y-to-z "
            "misalignment, 20 ppm / 10 ppm z scale factor / asymmetry, a 0.005 deg/h "
            "gyro bias ramp over 200 s)",
            spec=DEFAULT_FOG_SPEC,
        )

    @classmethod
    def from_sensor(cls, sensor: SensorSpec | str | Path, name: str | None = None) -> Tuning:
        """Tune the filter from a sensor specification.

        Noise densities and bias random walks are taken as they are; the constant biases are
        read as the 1-sigma turn-on repeatability; scale factor, asymmetry and misalignment of
        the rotation axis set the priors of the optional states; a Gauss-Markov term adds the
        ``gyro_markov`` states; the mounting lever arm is compensated. Zero noise or bias
        values are floored at 1 % of the navigation-grade default.

        Parameters
        ----------
        sensor : SensorSpec or str or pathlib.Path
            A spec, ``"ideal"``, ``"paper"`` or a sensor file.
        name : str, optional
            Name to record (default: the preset name or file path).

        Returns
        -------
        Tuning
            The tuning.
        """
        values = _sensor_values(sensor)
        g, a = values["gyro"], values["accel"]

        def floored(v: list[float], floor: float) -> Vec3:
            return (max(abs(v[0]), floor), max(abs(v[1]), floor), max(abs(v[2]), floor))

        m = g["misalignment_arcsec"]
        # A constant accelerometer scale factor, asymmetry or misalignment times gravity is a
        # constant bias in the IMU frame at rest (f^p ~ g z): it widens the bias prior.
        am = a["misalignment_arcsec"]
        mis_ug = (
            am["xz"] * u.ARCSEC / u.MICRO_G * u.STANDARD_GRAVITY,
            am["yz"] * u.ARCSEC / u.MICRO_G * u.STANDARD_GRAVITY,
            (abs(a["scale_factor_ppm"][2]) + abs(k_a_ppm(a)[2]))
            * u.PPM
            / u.MICRO_G
            * u.STANDARD_GRAVITY,
        )
        accel_bias = tuple(math.hypot(b, x) for b, x in zip(a["bias_ug"], mis_ug, strict=True))
        gyro_spec = (
            "scale_factor_ppm",
            "asymmetry_ppm",
            "asymmetry_datasheet_ppm",
            "misalignment_arcsec",
            "drift_linear_dph_per_s",
            "drift_quadratic_dph_per_s2",
            "ramp",
            "warmup",
            "quantization_arcsec",
        )
        accel_spec = ("drift_linear_ug_per_s", "drift_quadratic_ug_per_s2", "ramp", "warmup")
        spec_terms = {
            "gyro": {k: v for k, v in g.items() if k in gyro_spec and v is not None},
            "accel": {k: v for k, v in a.items() if k in accel_spec and v is not None},
        }
        markov = g["markov"]
        return cls(
            name=name
            if name is not None
            else (str(sensor) if isinstance(sensor, (str, Path)) else "spec"),
            arw_dpsh=floored(g["arw_dpsh"], _FLOOR["arw"]),
            vrw_ug_per_sqrt_hz=floored(a["vrw_ug_per_sqrt_hz"], _FLOOR["vrw"]),
            gyro_bias_dph=floored(g["bias_dph"], _FLOOR["gyro_bias"]),
            accel_bias_ug=floored(list(accel_bias), _FLOOR["accel_bias"]),
            gyro_rrw_dph_per_sqrt_h=_three(g["rrw_dph_per_sqrt_h"]),
            accel_rw_ug_per_sqrt_h=_three(a["random_walk_ug_per_sqrt_h"]),
            gyro_markov_dph=_three(markov["sigma_dph"]) if markov else None,
            gyro_markov_tau_s=markov["tau_s"] if markov else 0.0,
            gyro_scale_z_ppm=max(abs(g["scale_factor_ppm"][2]), 1.0),
            gyro_asymmetry_z_ppm=max(abs(k_a_ppm(g)[2]), 1.0),
            axis_misalignment_arcsec=max(abs(m["xz"]), abs(m["yz"]), 1.0),
            lever_arm_m=_three(values["mounting"]["lever_arm_m"]),
            spec=spec_terms,
        )

    def with_log_noise(self, noise: dict[str, list[float]]) -> Tuning:
        """Return a copy whose noise terms are the log's own (``_core.estimate_noise``).

        Two IEEE-952 terms, each with its 1-sigma: the white rate noise (ARW, the x/y gyros'
        cluster slope; the rotation axis's second differences carry the turntable's
        accelerations) on all three axes, and the bounded angle noise sigma_a (quantisation,
        dither, vibration: the cluster line's intercept), booked as the quantisation step
        sqrt(12) sigma_a. That term does not accumulate: it enters the heading as a
        measurement-like noise of the increments, (Q/sqrt(6))/(Omega cos L T), and the
        expected one-sample scatter of the tuning check, never the ARW. Where the gyro noise
        is not white plus round-off (the cluster line's misfit beyond the core's gate: an
        undithered pulse counter, a rocking vehicle) the slope is no ARW; the larger of it
        and the one-sample scatter is taken there, which only widens sigma. The VRW is all
        three accelerometers' (the larger of white estimate and scatter); their bounded
        velocity noise is the zero-velocity measurement's, which the core takes from the log.

        Parameters
        ----------
        noise : dict
            ``{"gyro_white": [rad/sqrt(s), 1-sigma], "gyro_angle": [rad, 1-sigma],
            "accel_white": [m/s/sqrt(s), 1-sigma], "gyro_white_fits": [1 or 0, 0], ...}``.

        Returns
        -------
        Tuning
            The tuning, named with the estimates and their 1-sigma.
        """
        g, gs = noise["gyro_white"]
        angle, angle_s = noise["gyro_angle"]
        a, a_s = noise["accel_white"]
        fits = noise["gyro_white_fits"][0] > 0.0
        # Not the model: the scatter bounds the per-sample noise from above (conservative).
        g = g if fits else max(g, noise["gyro_scatter"][0])
        # The accelerometers' scatter is the scale the core's tuning check judges them at.
        a = max(a, noise["accel_scatter"][0])
        arw, arw_s = g / u.DEG_PER_SQRT_HOUR, gs / u.DEG_PER_SQRT_HOUR
        vrw, vrw_s = a / u.MICRO_G_PER_SQRT_HZ, a_s / u.MICRO_G_PER_SQRT_HZ
        # An ideal log has no noise: keep the floors that keep the filter well posed.
        arw, vrw = max(arw, _FLOOR["arw"]), max(vrw, _FLOOR["vrw"])
        name = f"{self.name} with the log's own noise (ARW {arw:.3g} +- {arw_s:.2g} deg/sqrt(h)"
        spec = self.spec
        if fits:
            # The step of a uniform round-off with the log's sigma_a (estimate + 3 sigma, as
            # the core floors its own), unless the tuning's own step is larger.
            gyro = dict((spec or {}).get("gyro", {}))
            step = math.sqrt(12.0) * (angle + 3.0 * angle_s) / u.ARCSEC
            gyro["quantization_arcsec"] = max(float(gyro.get("quantization_arcsec", 0.0)), step)
            spec = {**(spec or {"accel": {}}), "gyro": gyro}
            name += (
                f", angle noise {angle / u.ARCSEC:.3g} +- {angle_s / u.ARCSEC:.2g} arcsec "
                f"as quantisation {step:.3g} arcsec, not ARW"
            )
        else:
            name += " (the gyro noise is not white plus round-off: its scatter taken)"
        return replace(
            self,
            name=f"{name}, VRW {vrw:.3g} +- {vrw_s:.2g} ug/sqrt(Hz))",
            arw_dpsh=(arw,) * 3,
            vrw_ug_per_sqrt_hz=(vrw,) * 3,
            spec=spec,
        )

    def with_overrides(
        self,
        *,
        arw_dpsh: float | None = None,
        vrw_ug_per_sqrt_hz: float | None = None,
        gyro_bias_dph: float | None = None,
        accel_bias_ug: float | None = None,
    ) -> Tuning:
        """Return a copy with the given values on all three axes (None keeps the value)."""
        changes: dict[str, Any] = {}
        for key, value in (
            ("arw_dpsh", arw_dpsh),
            ("vrw_ug_per_sqrt_hz", vrw_ug_per_sqrt_hz),
            ("gyro_bias_dph", gyro_bias_dph),
            ("accel_bias_ug", accel_bias_ug),
        ):
            if value is not None:
                changes[key] = _vec3(value, key)
        if changes:
            changes["name"] = (
                self.name + " with " + ", ".join(f"{k} = {changes[k][0]:g}" for k in changes)
            )
        return replace(self, **changes)


@dataclass(frozen=True)
class AlignOptions:
    """Aligner settings besides the sensor tuning.

    Attributes
    ----------
    kf_dt_s : float
        Kalman step, s (decoupled from the IMU rate).
    coarse_method : str
        ``"inertial"`` (works while the IMU turns) or ``"analytic"`` (still IMU only).
    coarse_s : float
        Coarse window from the start of the log, s.
    encoder : str
        ``"auto"`` (heading constancy when the log has theta), ``"off"``, ``"heading"`` or
        ``"attitude"`` (all three axes).
    encoder_sigma_arcsec : float
        1-sigma of the encoder measurement, arcsec.
    states : tuple of str
        Optional state blocks (``OPTIONAL_STATES``); ``gyro_markov`` is added automatically
        when the tuning has a Gauss-Markov term.
    passes : int
        1, 3, 5 ...: forward, backward, forward ... over the stored data.
    level_prior_arcsec, velocity_prior_mps : float
        Initial 1-sigma of the level angles (arcsec) and the velocity (m/s).
    heading_prior_deg : float or None
        Initial heading 1-sigma of the fine filter, deg; None (default) = three times the
        coarse stage's own 1-sigma (the fine filter reads the coarse window again, so a 1-sigma
        prior would count it twice), whatever the window and latitude.
    velocity_noise_mps : float or None
        Zero-velocity measurement 1-sigma per update, m/s; None (default): the base's own
        micro-motion, read from the log (the accelerometers' bounded velocity noise, its
        estimate + 3 sigma, at least 1 um/s; 1 mm/s on a swaying base or a log too short to
        tell).
    compensation : str
        Attitude algorithm: ``"auto"`` (the turntable algorithm, exact for a steady rotation
        about z, when the IMU turns more than 0.02 rad per sample, else one-plus-previous),
        ``"one-plus-previous"``, ``"two-sample"``, ``"turntable"`` or ``"none"``.
    coriolis : bool
        Keep the Coriolis term of the velocity-error equation.
    history_every_s : float
        Interval of the history records, s (0: every filter step).
    tune : str
        ``"spec"`` (the tuning as given) or ``"auto"`` (its white noises replaced by the log's
        own, estimated with a 1-sigma: ``Tuning.with_log_noise``).
    """

    kf_dt_s: float = 0.1
    coarse_method: str = "inertial"
    coarse_s: float = 60.0
    encoder: str = "auto"
    encoder_sigma_arcsec: float = 2.0
    states: tuple[str, ...] = ()
    passes: int = 1
    level_prior_arcsec: float = 60.0
    heading_prior_deg: float | None = None
    velocity_prior_mps: float = 0.1
    velocity_noise_mps: float | None = None
    compensation: str = "auto"
    coriolis: bool = True
    history_every_s: float = 1.0
    tune: str = "spec"

    def __post_init__(self) -> None:
        """Check every field, naming it."""
        for name in ("kf_dt_s", "coarse_s", "encoder_sigma_arcsec", "velocity_noise_mps"):
            v = getattr(self, name)
            if v is None and name == "velocity_noise_mps":
                continue
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                raise ConfigError(f"{name}: expected a finite number > 0, got {v!r}")
        optional = ("heading_prior_deg",)
        for name in (
            "level_prior_arcsec",
            "heading_prior_deg",
            "velocity_prior_mps",
            "history_every_s",
        ):
            v = getattr(self, name)
            if v is None and name in optional:
                continue
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v >= 0):
                raise ConfigError(f"{name}: expected a finite number >= 0, got {v!r}")
        if self.coarse_method not in ("inertial", "analytic"):
            raise ConfigError(
                f"coarse_method: expected inertial or analytic, got {self.coarse_method!r}"
            )
        if self.tune not in ("spec", "auto"):
            raise ConfigError(f"tune: expected spec or auto, got {self.tune!r}")
        if self.encoder not in ("auto", "off", "heading", "attitude"):
            raise ConfigError(
                f"encoder: expected auto, off, heading or attitude, got {self.encoder!r}"
            )
        if self.compensation not in (
            "auto",
            "one-plus-previous",
            "two-sample",
            "turntable",
            "none",
        ):
            raise ConfigError(
                "compensation: expected auto, one-plus-previous, two-sample, turntable or none, "
                f"got {self.compensation!r}"
            )
        unknown = [s for s in self.states if s not in OPTIONAL_STATES]
        if unknown:
            raise ConfigError(
                f"states: expected names among {', '.join(OPTIONAL_STATES)}, got {unknown[0]!r}"
            )
        if not (isinstance(self.passes, int) and self.passes >= 1 and self.passes % 2 == 1):
            raise ConfigError(f"passes: expected an odd integer >= 1, got {self.passes!r}")

    def fitted_to(self, duration_s: float) -> tuple[AlignOptions, str | None]:
        """Return these options for a log of ``duration_s`` s, and a warning if changed.

        The coarse window is kept to at most half of the log (at least 5 s), so the fine
        filter always has data the coarse stage did not need to fit.
        """
        if self.coarse_s <= 0.5 * duration_s:
            return self, None
        coarse_s = max(5.0, 0.5 * duration_s)
        warning = f"coarse window shortened to {coarse_s:g} s (half of the {duration_s:g} s log)"
        return replace(self, coarse_s=coarse_s), warning


@dataclass(frozen=True)
class AttitudeResult:
    """An attitude with 1-sigma: heading clockwise from north, pitch, roll (PSINS Euler)."""

    heading_deg: float
    pitch_deg: float
    roll_deg: float
    heading_sigma_arcsec: float
    pitch_sigma_arcsec: float
    roll_sigma_arcsec: float

    @classmethod
    def _from_core(cls, d: dict[str, Any]) -> AttitudeResult:
        s = d["sigma"]
        return cls(
            heading_deg=math.degrees(d["heading"]),
            pitch_deg=math.degrees(d["pitch"]),
            roll_deg=math.degrees(d["roll"]),
            heading_sigma_arcsec=s[0] / u.ARCSEC,
            pitch_sigma_arcsec=s[1] / u.ARCSEC,
            roll_sigma_arcsec=s[2] / u.ARCSEC,
        )

    def to_dict(self) -> dict[str, float]:
        """Return the fields as a dict (the result JSON's ``imu``/``carrier`` object)."""
        return asdict(self)


@dataclass(frozen=True, eq=False)
class AlignHistory:
    """The filter's history, one row per record.

    Attributes
    ----------
    t_s : numpy.ndarray
        (m,) time, s.
    attitude_deg : numpy.ndarray
        (m, 3) IMU heading, pitch, roll, deg.
    sigma_arcsec : numpy.ndarray
        (m, 3) their 1-sigma, arcsec.
    phi_sigma_arcsec : numpy.ndarray
        (m, 3) 1-sigma of phi (E, N, U), arcsec.
    innovation_velocity_mps : numpy.ndarray
        (m, 3) zero-velocity innovations (E, N, U), m/s.
    innovation_encoder_arcsec : numpy.ndarray
        (m,) encoder innovation, arcsec (NaN when unused).
    innovation_velocity_sigma_mps : numpy.ndarray
        (m, 3) 1-sigma of the zero-velocity innovations (the model's h P h^T + r), m/s.
    innovation_encoder_sigma_arcsec : numpy.ndarray
        (m,) 1-sigma of the encoder innovation, arcsec (NaN when unused).
    """

    t_s: np.ndarray
    attitude_deg: np.ndarray
    sigma_arcsec: np.ndarray
    phi_sigma_arcsec: np.ndarray
    innovation_velocity_mps: np.ndarray
    innovation_encoder_arcsec: np.ndarray
    innovation_velocity_sigma_mps: np.ndarray
    innovation_encoder_sigma_arcsec: np.ndarray

    COLUMNS = (
        "t_s",
        "heading_deg",
        "pitch_deg",
        "roll_deg",
        "heading_sigma_arcsec",
        "pitch_sigma_arcsec",
        "roll_sigma_arcsec",
        "phi_e_sigma_arcsec",
        "phi_n_sigma_arcsec",
        "phi_u_sigma_arcsec",
        "innovation_ve_mps",
        "innovation_vn_mps",
        "innovation_vu_mps",
        "innovation_encoder_arcsec",
        "innovation_ve_sigma_mps",
        "innovation_vn_sigma_mps",
        "innovation_vu_sigma_mps",
        "innovation_encoder_sigma_arcsec",
    )

    def __repr__(self) -> str:
        """Return one line (record count, time span); the arrays are the attributes."""
        from rotalign.views import history_repr

        return history_repr(self)

    def to_dataframe(self) -> Any:
        """Return the history as a pandas DataFrame, one row per record, ``COLUMNS`` named."""
        from rotalign.views import history_dataframe

        return history_dataframe(self)

    def table(self) -> np.ndarray:
        """Return the history as one (m, 18) array in the order of ``COLUMNS``."""
        return np.column_stack(
            [
                self.t_s,
                self.attitude_deg,
                self.sigma_arcsec,
                self.phi_sigma_arcsec,
                self.innovation_velocity_mps,
                self.innovation_encoder_arcsec,
                self.innovation_velocity_sigma_mps,
                self.innovation_encoder_sigma_arcsec,
            ]
        )


# Sensor-error estimates: core block name -> (user name, SI value of one user unit).
_ESTIMATE_UNITS: dict[str, tuple[str, float]] = {
    "gyro_bias": ("gyro_bias_dph", u.DEG_PER_HOUR),
    "accel_bias": ("accel_bias_ug", u.MICRO_G),
    "gyro_scale_z": ("gyro_scale_z_ppm", u.PPM),
    "gyro_asymmetry_z": ("gyro_asymmetry_z_ppm", u.PPM),
    "gyro_axis_misalignment": ("gyro_axis_misalignment_arcsec", u.ARCSEC),
    "gyro_markov": ("gyro_markov_dph", u.DEG_PER_HOUR),
    "lever_arm": ("lever_arm_m", 1.0),
    "gyro_scale_xy": ("gyro_scale_xy_ppm", u.PPM),
    "gyro_asymmetry_xy": ("gyro_asymmetry_xy_ppm", u.PPM),
    "gyro_cross_misalignment": ("gyro_cross_misalignment_arcsec", u.ARCSEC),
    "gyro_drift": ("gyro_drift_amplitude", 1.0),
    "accel_drift": ("accel_drift_amplitude", 1.0),
    "sway_lever_arm": ("lever_arm_to_motion_centre_m", 1.0),
}


@dataclass(frozen=True, eq=False)
class AlignResult:
    """What an alignment found.

    Attributes
    ----------
    imu : AttitudeResult
        The IMU attitude at ``t_end_s``.
    carrier : AttitudeResult or None
        The carrier attitude (needs the encoder column).
    estimates : dict
        ``{name: {"value": [...], "sigma": [...]}}`` in the unit the name carries
        (``gyro_bias_dph``, ``accel_bias_ug``, ...).
    coarse : dict
        The coarse stage: method, window, its own 1-sigma estimate.
    history : AlignHistory
        The filter history of the last pass.
    config : dict
        Everything that was used: tuning, options, site, log (source, samples, rate, seed).
    t_end_s : float
        Time of the answer, s.
    theta_end_deg : float or None
        Encoder angle at the end, deg.
    warnings : list of IntegrityWarning
        Integrity warnings (code, one-line message naming cause and fix, values); none on a
        clean log.
    diagnostics : dict of str to float
        The statistics behind the integrity checks (SI, units in the names), always reported.
    base : BaseMotion or None
        The base model (still or swaying, detected or given) and the sway's lines.
    """

    imu: AttitudeResult
    carrier: AttitudeResult | None
    estimates: dict[str, dict[str, list[float]]]
    coarse: dict[str, Any]
    history: AlignHistory
    config: dict[str, Any]
    t_end_s: float
    theta_end_deg: float | None
    warnings: list[IntegrityWarning] = field(default_factory=list)
    diagnostics: dict[str, float] = field(default_factory=dict)
    base: BaseMotion | None = None

    def __repr__(self) -> str:
        """Return a few lines: the attitudes with 1-sigma; the data are the attributes."""
        from rotalign.views import align_result_repr

        return align_result_repr(self)

    def to_dict(self) -> dict[str, Any]:
        """Return the result JSON (docs/guide.md, "The result JSON"; ``rotalign schema align``).

        Keys: ``imu``, ``carrier`` (when known), ``t_end_s``, ``theta_end_deg``, ``estimates``,
        ``coarse``, ``config``, ``warnings`` (``[{code, message, ...values}]``),
        ``diagnostics``, ``conventions``, ``base`` (``{model, source, pitch, ...}``).
        """
        d: dict[str, Any] = {
            "schema_version": SCHEMA_VERSION,
            "imu": self.imu.to_dict(),
            "t_end_s": self.t_end_s,
            "theta_end_deg": self.theta_end_deg,
            "estimates": self.estimates,
            "coarse": self.coarse,
            "config": self.config,
            "warnings": [w.to_dict() for w in self.warnings],
            "diagnostics": dict(self.diagnostics),
            "conventions": (
                "heading clockwise from true north, deg; pitch/roll PSINS Euler "
                "(C_b^n = Rz(yaw) Rx(pitch) Ry(roll), heading = -yaw); sigmas 1-sigma in arcsec; "
                "a heading error (estimate minus truth, clockwise positive) is +phi_U"
            ),
        }
        if self.carrier is not None:
            d["carrier"] = self.carrier.to_dict()
        if self.base is not None:
            d["base"] = self.base.to_dict()
        return d


def core_config(
    lat_deg: float,
    height_m: float,
    tuning: Tuning,
    options: AlignOptions,
    has_theta: bool,
    sway: dict[str, Any] | None = None,
) -> tuple[dict[str, Any], str]:
    """Return the binding's SI configuration dict and the encoder mode used.

    The one translation of a tuning and options into the core's configuration, shared by
    ``align`` and ``rotalign.montecarlo``.

    Parameters
    ----------
    lat_deg, height_m : float
        Site: geodetic latitude, deg; height above WGS-84, m.
    tuning : Tuning
        The filter's noise model and priors (datasheet units).
    options : AlignOptions
        Filter options.
    has_theta : bool
        Whether the log has the encoder column (``encoder="auto"`` then means heading aid).
    sway : dict, optional
        The swaying-base model (``rotalign.base.fit_to_base``); None on a still base.

    Returns
    -------
    tuple of (dict, str)
        The configuration (SI) and the encoder mode used (``off``, ``heading``, ``attitude``).
    """
    dph, ug = u.DEG_PER_HOUR, u.MICRO_G
    mode = options.encoder
    if mode == "auto":
        mode = "heading" if has_theta else "off"
    if mode != "off" and not has_theta:
        raise ConfigError(
            f"encoder: expected a log with the encoder column theta for --encoder {mode} "
            "(the log has none; use --encoder off or auto)"
        )
    states = list(options.states)
    if tuning.gyro_markov_dph is not None and "gyro_markov" not in states:
        states.append("gyro_markov")
    if "gyro_markov" in states and tuning.gyro_markov_dph is None:
        raise ConfigError(
            "states: gyro_markov needs a Gauss-Markov term (gyro.markov) in the sensor tuning"
        )
    fine: dict[str, Any] = {
        "kf_dt": options.kf_dt_s,
        "compensation": options.compensation,
        "coriolis": options.coriolis,
        "sigma_level": options.level_prior_arcsec * u.ARCSEC,
        # None: the core takes the coarse stage's own heading 1-sigma.
        "sigma_heading": None
        if options.heading_prior_deg is None
        else options.heading_prior_deg * u.DEG,
        "sigma_velocity": options.velocity_prior_mps,
        "sigma_gyro_bias": [x * dph for x in tuning.gyro_bias_dph],
        "sigma_accel_bias": [x * ug for x in tuning.accel_bias_ug],
        "sigma_gyro_scale_z": tuning.gyro_scale_z_ppm * u.PPM,
        "sigma_gyro_asymmetry_z": tuning.gyro_asymmetry_z_ppm * u.PPM,
        "sigma_axis_misalignment": tuning.axis_misalignment_arcsec * u.ARCSEC,
        "sigma_lever_arm": tuning.lever_arm_sigma_m,
        "gyro_white": [x * u.DEG_PER_SQRT_HOUR for x in tuning.arw_dpsh],
        "accel_white": [x * u.MICRO_G_PER_SQRT_HZ for x in tuning.vrw_ug_per_sqrt_hz],
        "gyro_bias_walk": [
            x * u.DEG_PER_HOUR_PER_SQRT_HOUR for x in tuning.gyro_rrw_dph_per_sqrt_h
        ],
        "accel_bias_walk": [x * u.MICRO_G_PER_SQRT_HOUR for x in tuning.accel_rw_ug_per_sqrt_h],
        # None: the core takes the base's own from the log.
        "velocity_noise": options.velocity_noise_mps,
        "optional": states,
        "lever_arm": list(tuning.lever_arm_m),
        "encoder": {"mode": mode, "sigma": options.encoder_sigma_arcsec * u.ARCSEC},
        "passes": options.passes,
        "history_every": options.history_every_s,
    }
    if sway is not None:
        fine["sway"] = sway
    if tuning.spec is not None:
        spec = tuning.spec
        fine["spec"] = {k: triad_si(k, _triad(k, spec.get(k, {}))) for k in ("gyro", "accel")}
    if tuning.gyro_markov_dph is not None:
        fine["gyro_markov"] = {
            "sigma": [x * dph for x in tuning.gyro_markov_dph],
            "tau": tuning.gyro_markov_tau_s,
        }
    coarse = {
        "method": options.coarse_method,
        "duration": options.coarse_s,
        "gyro_white": max(tuning.arw_dpsh) * u.DEG_PER_SQRT_HOUR,
        "accel_white": max(tuning.vrw_ug_per_sqrt_hz) * u.MICRO_G_PER_SQRT_HZ,
        "gyro_bias": max(tuning.gyro_bias_dph[:2]) * dph,
        "accel_bias": max(tuning.accel_bias_ug[:2]) * ug,
        "gyro_misalignment": tuning.axis_misalignment_arcsec * u.ARCSEC,
    }
    return {"lat": lat_deg * u.DEG, "height": height_m, "coarse": coarse, "fine": fine}, mode


def _sway_run(log: ImuLog, t_start: float, cfg: dict[str, Any]) -> dict[str, Any] | None:
    """Return the core's swaying-base answer, or None when the log has a gross fault.

    A fault of the log itself (``GROSS_FAULTS``: gyros in deg/s read as rad/s, swapped axes,
    a broken encoder column) makes the detector see "sway"; the swaying-base model then has no
    valid answer (its coarse stage may refuse), and the still-base run names the fault.
    """
    try:
        raw = _core.align_arrays(log.t, log.dtheta, log.dv, log.theta, t_start, cfg)
    except (_core.InputError, RotalignError):
        return None
    if any(f["code"] in GROSS_FAULTS for f in raw["findings"]):
        return None
    return raw


def _estimates(items: list[dict[str, Any]]) -> dict[str, dict[str, list[float]]]:
    out: dict[str, dict[str, list[float]]] = {}
    for e in items:
        name, scale = _ESTIMATE_UNITS[e["name"]]
        out[name] = {
            "value": [v / scale for v in e["value"]],
            "sigma": [s / scale for s in e["sigma"]],
        }
    return out


def _history(h: dict[str, Any]) -> AlignHistory:
    return AlignHistory(
        t_s=np.asarray(h["t"]),
        attitude_deg=np.degrees(h["attitude"]),
        sigma_arcsec=np.asarray(h["sigma"]) / u.ARCSEC,
        phi_sigma_arcsec=np.asarray(h["phi_sigma"]) / u.ARCSEC,
        innovation_velocity_mps=np.asarray(h["innovation_velocity"]),
        innovation_encoder_arcsec=np.asarray(h["innovation_encoder"]) / u.ARCSEC,
        innovation_velocity_sigma_mps=np.asarray(h["innovation_velocity_sigma"]),
        innovation_encoder_sigma_arcsec=np.asarray(h["innovation_encoder_sigma"]) / u.ARCSEC,
    )


def align(
    log: ImuLog | str | os.PathLike[str],
    *,
    lat_deg: float,
    height_m: float = 0.0,
    tuning: Tuning | SensorSpec | str | Path | None = None,
    options: AlignOptions | None = None,
    check: bool = True,
    encoder_correction: EncoderCorrection | None = None,
    base: str = "auto",
) -> AlignResult:
    """Align a still carrier's IMU log: coarse, then fine; IMU and carrier attitude with 1-sigma.

    Parameters
    ----------
    log : ImuLog or path
        The samples (increments in the IMU frame, SI), or a ``.csv``/``.npz`` log file.
    lat_deg : float
        Geodetic latitude of the site, deg.
    height_m : float
        Height above the WGS-84 ellipsoid, m.
    tuning : Tuning or SensorSpec or str or pathlib.Path, optional
        The filter's sensor model: a ``Tuning``, or a sensor spec / ``"ideal"`` / ``"paper"``
        / sensor file to tune from. Default: ``Tuning.default()``.
    options : AlignOptions, optional
        Aligner settings (default ``AlignOptions()``).
    check : bool
        Validate the log first (``rotalign.io.validate_log``; refuses an implausible time base).
    encoder_correction : EncoderCorrection, optional
        Sense, units, scale and latency of the encoder column (``rotalign.encoder``).
    base : str
        ``"auto"`` (detect a swaying base from the log), ``"still"`` or ``"swaying"``. A
        swaying base is aligned with the swaying-base model (``rotalign.base.fit_to_base``;
        it needs the encoder angle, else ``base_swaying`` says the answer is not valid).

    Returns
    -------
    AlignResult
        The answer, its uncertainty, the estimated sensor errors and the history.
    """
    if not isinstance(log, ImuLog):
        log = read_log(log)
    if check:
        check_time_base(log)
        validate_log(log)
    opts = options or AlignOptions()
    if tuning is None:
        tun = Tuning.default()
    elif isinstance(tuning, Tuning):
        tun = tuning
    else:
        tun = Tuning.from_sensor(tuning)
    for name, v in (("lat_deg", lat_deg), ("height_m", height_m)):
        if not math.isfinite(v):
            raise ConfigError(f"{name}: expected a finite number, got {v!r}")
    t_start = float(log.t[0] - (log.t[1] - log.t[0])) if len(log) > 1 else 0.0
    if opts.tune == "auto":
        noise = _core.estimate_noise(log.t, log.dtheta, log.dv, t_start)
        if noise is None:
            raise ConfigError(
                f"--tune auto: the {log.duration_s:g} s log is too short to estimate its noise "
                "(at least 2,048 samples); give --sensor or --arw-dpsh"
            )
        tun = tun.with_log_noise(noise)
    warnings: list[IntegrityWarning] = []
    opts_used, shortened = opts.fitted_to(log.duration_s)
    if shortened:
        warnings.append(
            warning("short_window", coarse_s=opts_used.coarse_s, duration_s=log.duration_s)
        )
    base_motion = resolve_base(log, base)
    opts_still = opts_used
    base_motion, opts_used, sway = fit_to_base(
        base_motion, opts_used, log.theta is not None, log.duration_s
    )
    cfg, mode = core_config(lat_deg, height_m, tun, opts_used, log.theta is not None, sway)
    log, applied = correct_encoder(log, encoder_correction or EncoderCorrection(), cfg)
    raw = _sway_run(log, t_start, cfg) if sway is not None else None
    if raw is None:
        if sway is not None:
            # A gross fault of the log (axes, units, time base, the encoder column) poses as
            # sway: the still-base run's own findings name it (``base_warnings`` keeps them).
            base_motion = replace(base_motion, handled_by="")
            opts_used = opts_still
            cfg, mode = core_config(lat_deg, height_m, tun, opts_used, log.theta is not None)
        raw = _core.align_arrays(log.t, log.dtheta, log.dv, log.theta, t_start, cfg)
    carrier = AttitudeResult._from_core(raw["carrier"]) if raw["carrier"] is not None else None
    c = raw["coarse"]
    coarse = {
        "method": c["method"],
        "duration_s": c["duration"],
        "heading_sigma_arcsec": c["sigma_heading"] / u.ARCSEC,
        "level_sigma_arcsec": c["sigma_level"] / u.ARCSEC,
        "modulation_residual": c["modulation_residual"],
    }
    meta = log.meta or {}
    config = {
        "tuning": asdict(tun),
        "options": {
            **asdict(opts_used),
            "encoder_used": mode,
            "encoder_correction": asdict(encoder_correction or EncoderCorrection()),
        },
        "site": {"lat_deg": lat_deg, "height_m": height_m},
        "log": {
            "source": log.source,
            "samples": len(log),
            "duration_s": log.duration_s,
            "imu_rate_hz": (len(log) - 1) / (float(log.t[-1]) - float(log.t[0]))
            if len(log) > 1
            else None,
            "has_theta": log.theta is not None,
            "seed": meta.get("seed"),
        },
        "versions": {"rotalign": __version__},
        # The specification terms carried as considered (Schmidt) states: in every sigma.
        "considered": list(raw["considered"]),
    }
    theta_end = raw["theta_end"]
    warnings.extend(from_finding(f) for f in raw["findings"])
    warnings = base_warnings(base_motion, warnings)
    return AlignResult(
        imu=AttitudeResult._from_core(raw["imu"]),
        carrier=carrier,
        estimates=_estimates(raw["estimates"]),
        coarse=coarse,
        history=_history(raw["history"]),
        config=config,
        t_end_s=float(raw["t_end"]),
        theta_end_deg=math.degrees(theta_end) if theta_end is not None else None,
        warnings=warnings,
        diagnostics={**raw["diagnostics"], **applied},
        base=base_motion,
    )


class _CallableModule(types.ModuleType):
    """The module made callable: ``rotalign.align(log, ...)`` is ``rotalign.align.align``."""

    def __call__(self, *args: Any, **kwargs: Any) -> AlignResult:
        return align(*args, **kwargs)


# ``rotalign.align`` is both this module (``from rotalign.align import Tuning``) and, like
# ``rotalign.simulate``, the function users call; a module subclass serves both.
sys.modules[__name__].__class__ = _CallableModule
