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
travel(scheme, ta, tb)
    Angle travelled, integral of abs(theta rate) over [ta, tb], rad (exact).
moves_started(scheme, ta, tb)
    Number of rest-to-rest moves that start in [ta, tb).
mean_abs_rate(scheme, ta, tb)
    Mean abs(d theta/dt) over [ta, tb], rad/s.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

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
    "moves_started",
    "travel",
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
    kw = dict(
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


def travel(scheme: Scheme, ta: float, tb: float) -> float:
    """Angle travelled by the IMU over [ta, tb]: the integral of abs(d theta/dt), rad.

    Exact: on each piece the rate is linear in t, so the integral of its absolute value is a
    trapezoid, split where the rate crosses zero.

    Parameters
    ----------
    scheme : Scheme
        The scheme.
    ta, tb : float
        Window, s (0 <= ta <= tb).

    Returns
    -------
    float
        Travel, rad.
    """
    total = 0.0
    for a, b, _, r0, acc in scheme.pieces(ta, tb):
        r1 = r0 + acc * (b - a)
        if r0 * r1 >= 0.0:
            total += 0.5 * abs(r0 + r1) * (b - a)
        else:
            tz = -r0 / acc
            total += 0.5 * abs(r0) * tz + 0.5 * abs(r1) * (b - a - tz)
    return total


def moves_started(scheme: Scheme, ta: float, tb: float) -> int:
    """Count the rest-to-rest moves (and spin-ups) that start in [ta, tb).

    Parameters
    ----------
    scheme : Scheme
        The scheme.
    ta, tb : float
        Window, s.

    Returns
    -------
    int
        Number of moves.
    """
    p = scheme.pieces(ta, tb)
    if len(p) == 0:
        return 0
    starts = (p[:, 3] == 0.0) & (p[:, 4] != 0.0) & (p[:, 0] >= ta) & (p[:, 0] < tb)
    return int(np.count_nonzero(starts))


def mean_abs_rate(scheme: Scheme, ta: float, tb: float) -> float:
    """Mean abs(d theta/dt) over [ta, tb], rad/s (the rotation-axis asymmetry's multiplier).

    Parameters
    ----------
    scheme : Scheme
        The scheme.
    ta, tb : float
        Window, s (tb > ta).

    Returns
    -------
    float
        Mean absolute rate, rad/s.
    """
    if not (math.isfinite(ta) and math.isfinite(tb) and tb > ta):
        raise ConfigError(f"window: expected finite times with tb > ta, got [{ta}, {tb}]")
    return travel(scheme, ta, tb) / (tb - ta)
