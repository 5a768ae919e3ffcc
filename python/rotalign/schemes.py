"""Rotation schemes: build the core's schedules from specs, and describe their kinematics.

The IMU turns about the carrier's up axis by the encoder angle theta (rad, counter-clockwise
seen from above). Schemes come from the core (``rotalign._core.Scheme``): theta(t), rate(t),
accel(t) are exact, piece by piece.

API
---
Scheme
    The core class (``.theta(t)``, ``.rate(t)``, ``.accel(t)``, ``.period``, ...).
SchemeInfo, builtin_schemes()
    The built-in schemes with their aliases and one-line descriptions.
build_scheme(spec, duration_s=None)
    A ``Scheme`` from a ``SchemeSpec``, a built-in name or a schedule-file path.
window_stats(scheme, ta, tb)
    Schedule statistics over a window (the core's modulation module).
travel(scheme, ta, tb), mean_abs_rate(scheme, ta, tb)
    Angle travelled (rad) and mean abs(d theta/dt) (rad/s) over [ta, tb].
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from rotalign import _core
from rotalign import units as u
from rotalign._errors import ConfigError
from rotalign.config import SchemeSpec, load_schedule, validate

Scheme = _core.Scheme

__all__ = [
    "Scheme",
    "SchemeInfo",
    "build_scheme",
    "builtin_schemes",
    "mean_abs_rate",
    "travel",
    "window_stats",
]


@dataclass(frozen=True)
class SchemeInfo:
    """A built-in scheme: its CLI name, aliases and a one-line description."""

    name: str
    aliases: tuple[str, ...]
    description: str


def builtin_schemes() -> list[SchemeInfo]:
    """Return the built-in schemes in display order.

    Returns
    -------
    list of SchemeInfo
        One entry per scheme.
    """
    return [SchemeInfo(n, tuple(a), d) for n, a, d in _core.list_schemes()]


def _schedule(spec: SchemeSpec) -> Scheme:
    sched = load_schedule(spec.name)
    steps: list[tuple[str, float] | tuple[str, float, float | None]] = []
    for s in sched.steps:
        if s.move_deg is not None:
            rate = None if s.rate_dps is None else s.rate_dps * u.DEG_PER_S
            steps.append(("move", s.move_deg * u.DEG, rate))
        else:
            steps.append(("dwell", float(s.dwell_s or 0.0)))
    rate_dps = spec.rate_dps if spec.rate_dps is not None else sched.rate_dps
    given = any(v is not None for v in (spec.accel_dps2, spec.inertia_kgm2, spec.torque_nm))
    accel = spec.accel_radps2 if given else sched.accel_radps2
    start = spec.theta0_deg if spec.theta0_deg is not None else sched.start_deg
    return Scheme.custom(
        sched.name, start * u.DEG, steps, sched.repeat, rate_dps * u.DEG_PER_S, accel
    )


def build_scheme(spec: SchemeSpec | str, *, duration_s: float | None = None) -> Scheme:
    """Build a scheme.

    Parameters
    ----------
    spec : SchemeSpec or str
        A spec, or a built-in name/alias or schedule-file path with default parameters.
    duration_s : float, optional
        Length of the alignment window, s. Two-position without ``index_time_s``/``dwell_s``
        needs it to centre its move in the window.

    Returns
    -------
    Scheme
        The core scheme.
    """
    if isinstance(spec, str):
        spec = validate(SchemeSpec, {"name": spec}, "scheme")
    if spec.is_schedule_file:
        return _schedule(spec)
    rate = (spec.rate_dps if spec.rate_dps is not None else 18.0) * u.DEG_PER_S
    dwell = spec.dwell_s if spec.dwell_s is not None else spec.index_time_s
    theta0 = (spec.theta0_deg or 0.0) * u.DEG
    kw: dict[str, Any] = dict(
        rate=rate,
        accel=spec.accel_radps2,
        theta_start=theta0,
        sense=spec.sense,
        second_azimuth=spec.second_azimuth_deg * u.DEG,
        positions=spec.positions,
    )
    if dwell is None:
        probe = Scheme.builtin(spec.name, dwell=0.0, **kw)
        if probe.kind == "two-position":
            move = probe.move_duration(spec.second_azimuth_deg * u.DEG) or 0.0
            if duration_s is None:
                raise ConfigError(
                    "scheme two-position: expected index_time_s (or a window "
                    "duration to centre the move in)"
                )
            dwell = (duration_s - move) / 2.0
            if dwell < 0.0:
                raise ConfigError(
                    f"scheme two-position: the {move:.3f} s move does not fit in "
                    f"the {duration_s:g} s window"
                )
        else:
            dwell = 1.0
    return Scheme.builtin(spec.name, dwell=dwell, **kw)


def window_stats(scheme: Scheme, ta: float, tb: float) -> dict[str, Any]:
    """Schedule statistics over [ta, tb] from the core (exact to round-off).

    Parameters
    ----------
    scheme : Scheme
        The scheme.
    ta, tb : float
        Window, s (0 <= ta < tb).

    Returns
    -------
    dict
        ``mean_cos``, ``mean_sin`` (1), ``first_moment`` (s), ``second_moment`` (s^2),
        ``mean_rate``, ``mean_abs_rate`` (rad/s), ``net_angle``, ``travel`` (rad), ``moves``
        (moves overlapping the window), ``theta_start``, ``theta_end`` (rad) ...
    """
    return dict(_core.window_stats(scheme, float(ta), float(tb)))


def travel(scheme: Scheme, ta: float, tb: float) -> float:
    """Angle travelled by the IMU over [ta, tb]: the integral of abs(d theta/dt), rad.

    Parameters
    ----------
    scheme : Scheme
        The scheme.
    ta, tb : float
        Window, s (0 <= ta < tb).

    Returns
    -------
    float
        Travel, rad.
    """
    return float(window_stats(scheme, ta, tb)["travel"])


def mean_abs_rate(scheme: Scheme, ta: float, tb: float) -> float:
    """Mean abs(d theta/dt) over [ta, tb], rad/s (the rotation-axis asymmetry's multiplier).

    Parameters
    ----------
    scheme : Scheme
        The scheme.
    ta, tb : float
        Window, s (0 <= ta < tb).

    Returns
    -------
    float
        Mean absolute rate, rad/s.
    """
    return float(window_stats(scheme, ta, tb)["mean_abs_rate"])
