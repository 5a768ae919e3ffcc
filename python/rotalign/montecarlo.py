"""Monte Carlo: N seeded simulate + align runs in the core (parallel), with statistics.

API
---
monte_carlo(scheme, runs=..., seed=..., ...)
    Run a study; returns an ``McResult``. Run i's sensor errors come from seed
    ``run_seed(seed, i)`` (core), so any subset of runs reproduces exactly.
McResult
    Per-run final errors and 1-sigma (heading, pitch, roll, arcsec), the RMS/sigma histories,
    ``summary()`` (RMS, RMS of sigma, their ratio and its two-sided 99 % chi-square band,
    the noise bound) and ``.to_dict()``.
chi_ratio_band(n, confidence)
    The chi-square band of RMS/sigma for n independent normal errors.
widened_by_turn_on(tuning, gyro_dph, accel_ug)
    A sensor-derived tuning with its bias priors widened by the turn-on spread (RSS).
with_drawn_couplings(sensor, sigma_arcsec, rng)
    A sensor with its six gyro cross-couplings drawn from N(0, sigma) (one unit of a batch).

Errors are estimate minus truth; heading clockwise positive (= +phi_U).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, replace
from pathlib import Path
from statistics import NormalDist
from typing import Any

import numpy as np

from rotalign import _core
from rotalign import units as u
from rotalign._errors import ConfigError
from rotalign.align import AlignOptions, Tuning, core_config
from rotalign.base import BaseMotion, SwayLine, fit_to_base
from rotalign.config import SchemeSpec, SensorSpec, load_sensor
from rotalign.schema import SCHEMA_VERSION
from rotalign.schemes import build_scheme
from rotalign.sea import SeaSpec, check_sea_phases, lever_arm, load_sea

__all__ = [
    "McResult",
    "biases_as_turn_on",
    "chi_ratio_band",
    "monte_carlo",
    "noise_bound_arcsec",
    "widened_by_turn_on",
    "with_drawn_couplings",
]


def noise_bound_arcsec(
    arw_x_dpsh: float, arw_y_dpsh: float, lat_deg: float, duration_s: float | np.ndarray
) -> Any:
    """Return the white-noise heading bound N_eff / (Omega cos L sqrt(T)), arcsec.

    N_eff = sqrt((N_x^2 + N_y^2) / 2) (the arithmetic mean, for planning with unequal
    horizontal ARW); computed by the core (``modulation::noise_bound``), the one place.

    Parameters
    ----------
    arw_x_dpsh, arw_y_dpsh : float
        Horizontal gyro ARW, deg/sqrt(h).
    lat_deg : float
        Latitude, deg.
    duration_s : float or numpy.ndarray
        Alignment time(s), s (an array gives the bound's curve).

    Returns
    -------
    float or numpy.ndarray
        The bound, arcsec.
    """
    at_1s = _core.noise_bound_arcsec(
        arw_x_dpsh * u.DEG_PER_SQRT_HOUR,
        arw_y_dpsh * u.DEG_PER_SQRT_HOUR,
        math.radians(lat_deg),
        1.0,
    )
    return at_1s / np.sqrt(duration_s)


def chi_ratio_band(n: int, confidence: float = 0.99) -> tuple[float, float]:
    """Two-sided band of RMS/sigma for n independent N(0, sigma^2) errors.

    Uses the Wilson-Hilferty approximation chi2_p = n (1 - 2/(9n) + z_p sqrt(2/(9n)))^3,
    good to < 0.5 % of the quantile for n >= 10.

    Parameters
    ----------
    n : int
        Number of runs.
    confidence : float
        Two-sided confidence, e.g. 0.99.

    Returns
    -------
    tuple of float
        (low, high) bounds of RMS/sigma.
    """
    z = NormalDist().inv_cdf(0.5 + confidence / 2.0)
    a = 2.0 / (9.0 * n)

    def q(zz: float) -> float:
        return n * max(1.0 - a + zz * math.sqrt(a), 0.0) ** 3

    return math.sqrt(q(-z) / n), math.sqrt(q(z) / n)


@dataclass(frozen=True, eq=False)
class McResult:
    """A Monte Carlo study's runs.

    Attributes
    ----------
    seeds : numpy.ndarray
        (N,) the seed of each run's sensor errors.
    error_arcsec : numpy.ndarray
        (N, 3) final IMU heading, pitch, roll error, arcsec.
    sigma_arcsec : numpy.ndarray
        (N, 3) the filter's final 1-sigma, arcsec.
    carrier_error_arcsec : numpy.ndarray or None
        (N, 3) final carrier error, arcsec (logs with theta).
    coarse_error_arcsec : numpy.ndarray
        (N, 3) coarse-stage error at the start of the log, arcsec.
    coarse_sigma_arcsec : numpy.ndarray
        (N, 3) the coarse stage's 1-sigma (heading, level, level), arcsec.
    history_t_s : numpy.ndarray
        (m,) history times, s.
    history_error_arcsec, history_sigma_arcsec : numpy.ndarray
        (N, m, 3) errors and 1-sigma along the history.
    config : dict
        Scenario, tuning, options and base seed.
    noise_bound_arcsec : float
        The white-noise heading bound N/(Omega cos L sqrt(T)) of the simulated gyro (arithmetic
        mean of the horizontal ARW), arcsec.
    """

    seeds: np.ndarray
    error_arcsec: np.ndarray
    sigma_arcsec: np.ndarray
    carrier_error_arcsec: np.ndarray | None
    coarse_error_arcsec: np.ndarray
    coarse_sigma_arcsec: np.ndarray
    history_t_s: np.ndarray
    history_error_arcsec: np.ndarray
    history_sigma_arcsec: np.ndarray
    config: dict[str, Any]
    noise_bound_arcsec: float

    def __repr__(self) -> str:
        """Return a few lines: runs, seed, final RMS against sigma; data are the attributes."""
        from rotalign.views import montecarlo_repr

        return montecarlo_repr(self)

    def to_dataframe(self) -> Any:
        """Return one row per run (seed, final errors and 1-sigma, arcsec) as a DataFrame."""
        from rotalign.views import montecarlo_dataframe

        return montecarlo_dataframe(self)

    @property
    def runs(self) -> int:
        """Number of runs."""
        return len(self.seeds)

    def rms_arcsec(self) -> np.ndarray:
        """RMS over runs of the final (heading, pitch, roll) errors, arcsec."""
        return np.sqrt(np.mean(self.error_arcsec**2, axis=0))

    def sigma_rms_arcsec(self) -> np.ndarray:
        """RMS over runs of the filter's final 1-sigma, arcsec."""
        return np.sqrt(np.mean(self.sigma_arcsec**2, axis=0))

    def history_rms_arcsec(self) -> np.ndarray:
        """(m, 3) RMS over runs of the error along the history, arcsec."""
        return np.sqrt(np.mean(self.history_error_arcsec**2, axis=0))

    def history_sigma_mean_arcsec(self) -> np.ndarray:
        """(m, 3) RMS over runs of the 1-sigma along the history, arcsec."""
        return np.sqrt(np.mean(self.history_sigma_arcsec**2, axis=0))

    def summary(self, confidence: float = 0.99) -> dict[str, Any]:
        """Return the final statistics: RMS, mean, sigma, RMS/sigma and its chi-square band."""
        lo, hi = chi_ratio_band(self.runs, confidence)
        rms, sig = self.rms_arcsec(), self.sigma_rms_arcsec()
        ratio = rms / sig
        names = ("heading", "pitch", "roll")
        out: dict[str, Any] = {
            "runs": self.runs,
            "confidence": confidence,
            "ratio_band": [lo, hi],
            "noise_bound_arcsec": self.noise_bound_arcsec,
        }
        for i, n in enumerate(names):
            out[n] = {
                "rms_arcsec": float(rms[i]),
                "mean_arcsec": float(np.mean(self.error_arcsec[:, i])),
                "std_arcsec": float(np.std(self.error_arcsec[:, i], ddof=1))
                if self.runs > 1
                else 0.0,
                "sigma_arcsec": float(sig[i]),
                "rms_over_sigma": float(ratio[i]),
                "consistent": bool(lo <= ratio[i] <= hi),
            }
        return out

    def to_dict(self) -> dict[str, Any]:
        """Return summary, per-run finals and the RMS/sigma history (``rotalign schema``)."""
        return {
            "schema_version": SCHEMA_VERSION,
            "summary": self.summary(),
            "config": self.config,
            "runs": {
                "seed": [int(s) for s in self.seeds],
                "error_arcsec": self.error_arcsec.tolist(),
                "sigma_arcsec": self.sigma_arcsec.tolist(),
            },
            "history": {
                "t_s": self.history_t_s.tolist(),
                "rms_arcsec": self.history_rms_arcsec().tolist(),
                "sigma_arcsec": self.history_sigma_mean_arcsec().tolist(),
            },
        }


def _rss(a: tuple[float, float, float], b: float) -> tuple[float, float, float]:
    x, y, z = (math.hypot(v, b) for v in a)
    return (x, y, z)


def widened_by_turn_on(tuning: Tuning, gyro_dph: float, accel_ug: float) -> Tuning:
    """Return the tuning derived from the simulated sensor with its bias priors widened.

    Parameters
    ----------
    tuning : Tuning
        Tuned from the simulated sensor.
    gyro_dph, accel_ug : float
        The turn-on spread (1-sigma per axis), deg/h and ug.

    Returns
    -------
    Tuning
        With gyro and accelerometer bias priors sqrt(b^2 + s^2) per axis.

    Notes
    -----
    The filter's bias prior must describe the biases the runs actually have. Run i's bias on
    an axis is b0 + s*n_i (b0 the sensor's constant bias, the same in every run; s the turn-on
    spread; n_i ~ N(0, 1)), so over the runs its mean square is b0^2 + s^2. The tuning derived
    from the sensor reads b0 as the 1-sigma prior, so the prior that matches the runs is the
    root-sum-square sqrt(b0^2 + s^2): with it the filter's sigma is the RMS error the study
    should see (it is what a linear filter's covariance predicts when P0 is the second moment
    of the initial state). A tuning the caller gives explicitly is the filter under study and
    is left alone (a mismatched tuning is a legitimate study).
    """
    if gyro_dph == 0.0 and accel_ug == 0.0:
        return tuning
    return replace(
        tuning,
        name=f"{tuning.name}; bias priors RSS-widened by the turn-on spread "
        f"({gyro_dph:g} deg/h, {accel_ug:g} ug)",
        gyro_bias_dph=_rss(tuning.gyro_bias_dph, gyro_dph),
        accel_bias_ug=_rss(tuning.accel_bias_ug, accel_ug),
    )


def biases_as_turn_on(sensor: SensorSpec | str) -> tuple[SensorSpec, float, float]:
    """Return a sensor without its constant biases, and those biases as a turn-on spread.

    A preset's constant biases are one draw, the same in every run of a Monte Carlo; studying
    whether sigma covers biases *of that size* needs them drawn afresh per run, with the preset's
    values as the 1-sigma (``monte_carlo(..., turn_on_gyro_dph=g, turn_on_accel_ug=a)``).

    Parameters
    ----------
    sensor : SensorSpec or str
        A sensor spec, preset name or sensor file, with the same bias on every axis.

    Returns
    -------
    tuple of (SensorSpec, float, float)
        The sensor with zero constant biases, the gyro bias (deg/h) and the accelerometer bias
        (ug).

    Raises
    ------
    ConfigError
        When a triad's bias differs between axes (a scalar spread cannot carry it).
    """
    s = load_sensor(sensor)
    g, a = s.gyro, s.accel
    for name, b in (("gyro.bias_dph", g.bias_dph), ("accel.bias_ug", a.bias_ug)):
        if len(set(b)) != 1:
            raise ConfigError(f"{name}: expected the same bias on every axis, got {list(b)}")
    spec = s.model_copy(
        update={
            "gyro": g.model_copy(update={"bias_dph": (0.0, 0.0, 0.0)}),
            "accel": a.model_copy(update={"bias_ug": (0.0, 0.0, 0.0)}),
        }
    )
    return spec, g.bias_dph[0], a.bias_ug[0]


def with_drawn_couplings(
    sensor: SensorSpec | str | Path,
    sigma_arcsec: float | Mapping[str, float],
    rng: np.random.Generator,
) -> SensorSpec:
    """Return the sensor with its six gyro cross-couplings drawn from N(0, sigma).

    A coupling is a constant of the instrument: the runs of one ``monte_carlo`` call repeat it,
    so their RMS/sigma does not test the sigma given for it. One call per drawn unit does.

    Parameters
    ----------
    sensor : SensorSpec or str or pathlib.Path
        The sensor (its other errors are kept).
    sigma_arcsec : float or mapping
        1-sigma of each coupling, arcsec: one for all six, or one per name (``xy``, ``xz``,
        ``yx``, ``yz``, ``zx``, ``zy``; every name given).
    rng : numpy.random.Generator
        The seeded stream to draw from.

    Returns
    -------
    SensorSpec
        The sensor with the drawn couplings.
    """
    d = load_sensor(sensor).model_dump()
    names = ("xy", "xz", "yx", "yz", "zx", "zy")
    sigma = (
        dict.fromkeys(names, sigma_arcsec)
        if isinstance(sigma_arcsec, float | int)
        else sigma_arcsec
    )
    d["gyro"]["misalignment_arcsec"] = {k: float(rng.normal(0.0, sigma[k])) for k in names}
    return SensorSpec.model_validate(d)


def monte_carlo(
    scheme: SchemeSpec | str,
    *,
    runs: int = 100,
    seed: int = 1,
    lat_deg: float = 39.9,
    height_m: float = 50.0,
    heading_deg: float = 0.0,
    pitch_deg: float = 0.0,
    roll_deg: float = 0.0,
    rate_hz: float = 100.0,
    duration_s: float = 480.0,
    sensor: SensorSpec | str | Path = "paper",
    tuning: Tuning | SensorSpec | str | Path | None = None,
    options: AlignOptions | None = None,
    turn_on_gyro_dph: float = 0.0,
    turn_on_accel_ug: float = 0.0,
    batch: int = 16,
    progress: Callable[[int, int], None] | None = None,
    jobs: int | None = None,
    first: int = 0,
    sea: SeaSpec | str | Path | None = None,
    lever_arm_to_motion_centre_m: tuple[float, float, float] = (0.0, 0.0, 0.0),
    base: str = "auto",
    sea_phases: str = "random",
) -> McResult:
    """Run N seeded simulate + align runs.

    Parameters
    ----------
    scheme : SchemeSpec or str
        Rotation scheme (spec, built-in name or schedule file).
    runs : int
        Number of runs.
    seed : int
        Base seed (recorded); run i uses the core's ``run_seed(seed, i)``.
    lat_deg, height_m : float
        Site, deg and m.
    heading_deg, pitch_deg, roll_deg : float
        Carrier attitude, deg (heading clockwise from north).
    rate_hz, duration_s : float
        IMU rate, Hz, and log length, s.
    sensor : SensorSpec or str or pathlib.Path
        The simulated IMU's errors.
    tuning : Tuning or SensorSpec or str or pathlib.Path, optional
        The filter's sensor model (default: tuned from ``sensor``, with the bias priors
        widened to the root-sum-square of the sensor's bias and the turn-on spread).
    options : AlignOptions, optional
        Aligner settings.
    turn_on_gyro_dph, turn_on_accel_ug : float
        1-sigma of a fresh constant bias drawn for every run (turn-on repeatability), added to
        the sensor's constant bias on each axis.
    batch : int
        Runs per call into the core (the progress callback fires between batches).
    progress : callable, optional
        ``progress(done, total)``.
    jobs : int, optional
        Threads of the core (default: all cores); a sweep worker passes its share.
    first : int
        Index of the first run (runs ``first .. first + runs - 1``; the seeds do not depend on
        how a study is split, so a sweep can run any range).
    sea : SeaSpec or str or pathlib.Path, optional
        The carrier's sway (a preset ``calm``, ``moderate``, ``rough``, ``anchor`` or a file);
        None: a still carrier. The errors are against the instantaneous truth at the end.
    lever_arm_to_motion_centre_m : tuple of float
        The IMU's rotation-axis point from the ship's centre of rotation, m (x right, y bow,
        z up).
    base : str
        ``"auto"`` (the swaying-base model when ``sea`` moves, as ``align`` does on a log it
        detects as swaying), ``"still"`` (the still-base filter whatever the sea) or
        ``"swaying"``.
    sea_phases : str
        ``"random"`` (default: each run draws every sinusoid's phase uniformly from its seed,
        the sea as a random process, which is what the filter's sigma describes) or ``"fixed"``
        (every run on the sea file's phases: one sea realisation repeated, so the RMS over the
        runs leaves that realisation's own error out).

    Returns
    -------
    McResult
        The runs and their statistics.
    """
    if not (isinstance(runs, int) and runs >= 1):
        raise ConfigError(f"runs: expected an integer >= 1, got {runs!r}")
    if not (jobs is None or (isinstance(jobs, int) and jobs >= 1)):
        raise ConfigError(f"jobs: expected an integer >= 1, got {jobs!r}")
    if not (isinstance(first, int) and first >= 0):
        raise ConfigError(f"first: expected an integer >= 0, got {first!r}")
    if not (isinstance(seed, int) and 0 <= seed < 2**64):
        raise ConfigError(f"seed: expected an integer in [0, 2^64), got {seed!r}")
    for name, v in (("turn_on_gyro_dph", turn_on_gyro_dph), ("turn_on_accel_ug", turn_on_accel_ug)):
        if not (math.isfinite(v) and v >= 0):
            raise ConfigError(f"{name}: expected a finite number >= 0, got {v!r}")
    spec = scheme if isinstance(scheme, SchemeSpec) else SchemeSpec(name=str(scheme))
    sch = build_scheme(spec, duration_s=duration_s)
    sens = load_sensor(sensor)
    tun = (
        widened_by_turn_on(
            Tuning.from_sensor(sens, name=str(sensor)), turn_on_gyro_dph, turn_on_accel_ug
        )
        if tuning is None
        else (tuning if isinstance(tuning, Tuning) else Tuning.from_sensor(tuning))
    )
    sea_spec = None if sea is None else load_sea(sea)
    arm = lever_arm(lever_arm_to_motion_centre_m)
    sea_core = None if sea_spec is None else sea_spec.to_core(arm)
    opts = options or AlignOptions()
    opts, _ = opts.fitted_to(duration_s)
    if base not in ("auto", "still", "swaying"):
        raise ConfigError(f"base: expected auto, still or swaying, got {base!r}")
    check_sea_phases(sea_phases)
    moving = sea_spec is not None and not sea_spec.is_still
    sway = None
    if base == "swaying" or (base == "auto" and moving):
        # The options align() takes for such a log (rotalign.base.fit_to_base).
        slow = sea_spec is not None and sea_spec.slow_yaw_only()
        motion = BaseMotion(
            model="swaying",
            yaw=SwayLine(True, 0.0, 0.0, 960.0 if slow else 20.0, 0.0),
        )
        motion = replace(motion, source="detected") if slow else motion
        _, opts, sway = fit_to_base(motion, opts, True, duration_s)
    cfg, mode = core_config(lat_deg, height_m, tun, opts, has_theta=True, sway=sway)
    turn_on = {
        "gyro_bias": [turn_on_gyro_dph * u.DEG_PER_HOUR] * 3,
        "accel_bias": [turn_on_accel_ug * u.MICRO_G] * 3,
    }
    parts: list[dict[str, Any]] = []
    done = 0
    while done < runs:
        n = min(batch, runs - done)
        parts.append(
            _core.montecarlo(
                sch,
                lat_deg * u.DEG,
                height_m,
                heading_deg * u.DEG,
                pitch_deg * u.DEG,
                roll_deg * u.DEG,
                rate_hz,
                duration_s,
                list(sens.mounting.lever_arm_m),
                sens.to_core(),
                turn_on,
                cfg,
                seed,
                first + done,
                n,
                jobs,
                sea_core,
                sea_phases == "random",
            )
        )
        done += n
        if progress is not None:
            progress(done, runs)

    def cat(key: str) -> np.ndarray:
        return np.concatenate([p[key] for p in parts])

    arc = u.ARCSEC
    carrier = (
        np.concatenate([p["carrier_error"] for p in parts]) / arc
        if all(p["carrier_error"] is not None for p in parts)
        else None
    )
    arw = sens.gyro.arw_dpsh
    bound = noise_bound_arcsec(arw[0], arw[1], lat_deg, duration_s)
    config = {
        "scheme": {**spec.to_dict(), "name": sch.name, "period_s": sch.period},
        "site": {"lat_deg": lat_deg, "height_m": height_m},
        "carrier": {"heading_deg": heading_deg, "pitch_deg": pitch_deg, "roll_deg": roll_deg},
        "imu_rate_hz": rate_hz,
        "duration_s": duration_s,
        "sensor": sens.model_dump(mode="json"),
        "turn_on": {"gyro_dph": turn_on_gyro_dph, "accel_ug": turn_on_accel_ug},
        "tuning": {k: v for k, v in tun.__dict__.items()},
        "options": {**opts.__dict__, "encoder_used": mode},
        "seed": seed,
        "runs": runs,
        "base": "still" if sway is None else "swaying",
        "sea_phases": sea_phases,
        "sea": None
        if sea_spec is None
        else {
            "name": str(sea),
            **sea_spec.model_dump(mode="json"),
            "lever_arm_to_motion_centre_m": list(arm),
        },
    }
    return McResult(
        seeds=cat("seed"),
        error_arcsec=cat("imu_error") / arc,
        sigma_arcsec=cat("imu_sigma") / arc,
        carrier_error_arcsec=carrier,
        coarse_error_arcsec=cat("coarse_error") / arc,
        # The core gives (level, heading): one level sigma serves pitch and roll.
        coarse_sigma_arcsec=cat("coarse_sigma")[:, [1, 0, 0]] / arc,
        history_t_s=np.asarray(parts[0]["history_t"]),
        history_error_arcsec=cat("history_error") / arc,
        history_sigma_arcsec=cat("history_sigma") / arc,
        config=config,
        noise_bound_arcsec=bound,
    )
