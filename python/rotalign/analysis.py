"""Scheme analysis: schedule kinematics plus the core's modulation analysis, in user units.

What a rotation scheme does to each sensor error over an alignment window: the error's mean
over one period and over the window (carrier frame b and navigation frame n), the predicted
heading and level errors after alignment, and the white-noise heading bound. The numbers come
from the core (``rotalign._core.analyze``); this module converts units and formats.

Heading errors are estimate minus truth, clockwise positive (= +phi_U); level errors are
[phi_E, phi_N]; both in arcsec.

API
---
analyze(scheme, *, window_s, lat_deg, height_m, heading_deg, pitch_deg, roll_deg, sensor)
    Returns an ``Analysis`` (``.to_dict()`` for JSON).
print_analysis(analysis, console=None)
    Terminal tables (rich).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

from rich.console import Console
from rich.markup import escape
from rich.table import Table

from rotalign import _core
from rotalign import units as u
from rotalign._errors import ConfigError
from rotalign.config import SchemeSpec, SensorSpec, load_sensor
from rotalign.fmt import no_negative_zero
from rotalign.schemes import build_scheme

__all__ = ["Analysis", "TermEffect", "analyze", "print_analysis"]

#: Longest window analysed, s (the integrals visit every piece of the schedule: 10 days of
#: 18 deg/s moves are about 150,000 pieces).
MAX_WINDOW_S = 864_000.0

#: User unit and SI value of one unit, per triad.
_TRIAD_UNIT = {"gyro": ("deg/h", u.DEG_PER_HOUR), "accel": ("ug", u.MICRO_G)}


def _scaled(v: list[float] | None, k: float) -> list[float] | None:
    return None if v is None else [x / k for x in v]


@dataclass(frozen=True)
class TermEffect:
    """One sensor error term under the scheme (means in deg/h for gyros, micro-g for accels).

    Attributes
    ----------
    triad, term, label : str
        Which sensor, which error term, which part of it.
    unit : str
        Unit of the means (``deg/h`` or ``ug``).
    period_mean_b : list of float or None
        Mean equivalent error over one whole period, carrier frame [x right, y front, z up].
    window_mean_b, window_mean_n : list of float
        Mean over the window in b, and in n [E, N, U].
    heading_arcsec : float or None
        Predicted heading error after alignment (clockwise positive), arcsec.
    heading_open_loop_arcsec : float or None
        Open-loop heading change over the window from this term, arcsec.
    level_arcsec : list of float or None
        Predicted level errors [phi_E, phi_N], arcsec.
    why : str
        One-line reason for the prediction.
    """

    triad: str
    term: str
    label: str
    unit: str
    period_mean_b: list[float] | None
    window_mean_b: list[float]
    window_mean_n: list[float]
    heading_arcsec: float | None
    heading_open_loop_arcsec: float | None
    level_arcsec: list[float] | None
    why: str


@dataclass(frozen=True)
class Analysis:
    """A scheme's kinematics and its effect on a sensor error set over a window.

    Attributes
    ----------
    scheme : dict
        Name, kind and the spec's values.
    window_s : float
        Alignment window [0, window_s], s.
    site, carrier : dict
        ``lat_deg``, ``height_m``; ``heading_deg`` (clockwise from north), ``pitch_deg``,
        ``roll_deg``.
    sensor : str
        The sensor set's description.
    schedule : dict
        Kinematics: ``period_s`` (None if aperiodic), ``lead_s``, ``rate_dps``,
        ``accel_dps2``, ``accel_time_s``, ``move_180_s``, ``mean_abs_rate_*_dps``,
        ``travel_window_deg``, ``moves_in_window``, ``net_angle_window_deg``,
        ``periods_in_window``, ``window_end_after_boundary_s``,
        ``windows_on_period_boundaries_s``, ``period_window_s``.
    terms : list of TermEffect
        One entry per active deterministic error term.
    heading_arcsec : float
        Sum of the terms' predicted headings (the rules are linear), arcsec.
    level_arcsec : list of float
        Sum of the predicted levels [phi_E, phi_N], arcsec.
    noise : dict
        ``heading_bound_arcsec`` (sigma_psi >= N/(Omega cos L sqrt(T))),
        ``heading_end_point_bound_arcsec`` (vertical gyro bias free), ``arw_eff_dpsh``.
    not_covered : list of str
        Active terms the analysis does not cover, with the reason.
    """

    scheme: dict[str, Any]
    window_s: float
    site: dict[str, float]
    carrier: dict[str, float]
    sensor: str
    schedule: dict[str, Any]
    terms: list[TermEffect] = field(default_factory=list)
    heading_arcsec: float = 0.0
    level_arcsec: list[float] = field(default_factory=lambda: [0.0, 0.0])
    noise: dict[str, float] = field(default_factory=dict)
    not_covered: list[str] = field(default_factory=list)

    def to_dict(self) -> dict[str, Any]:
        """Return a JSON-serialisable dict of every field."""
        return asdict(self)


def _schedule(sch: _core.Scheme, core: dict[str, Any], window_s: float) -> dict[str, Any]:
    ws = core["window_stats"]
    ps = core["period_stats"]
    period = sch.period
    lead = sch.lead_duration
    rate, accel = sch.rate_limit, sch.accel_limit
    out: dict[str, Any] = {
        "period_s": period,
        "lead_s": lead,
        "rate_dps": None if rate is None else rate / u.DEG_PER_S,
        "accel_dps2": None if accel is None else accel / u.DEG_PER_S2,
        "accel_time_s": None if not (rate and accel) else rate / accel,
        "move_180_s": sch.move_duration(math.pi),
        "mean_abs_rate_window_dps": ws["mean_abs_rate"] / u.DEG_PER_S,
        "mean_abs_rate_period_dps": None if ps is None else ps["mean_abs_rate"] / u.DEG_PER_S,
        "travel_window_deg": ws["travel"] / u.DEG,
        "net_angle_window_deg": ws["net_angle"] / u.DEG,
        "moves_in_window": ws["moves"],
        "period_window_s": core["period"],
        "periods_in_window": None,
        "window_end_after_boundary_s": None,
        "windows_on_period_boundaries_s": None,
    }
    if period:
        whole = math.floor((window_s - lead) / period)
        out["periods_in_window"] = (window_s - lead) / period
        out["window_end_after_boundary_s"] = window_s - lead - whole * period
        out["windows_on_period_boundaries_s"] = [lead + whole * period, lead + (whole + 1) * period]
    return out


def analyze(
    scheme: SchemeSpec | str,
    *,
    window_s: float = 480.0,
    lat_deg: float = 39.9,
    height_m: float = 50.0,
    heading_deg: float = 0.0,
    pitch_deg: float = 0.0,
    roll_deg: float = 0.0,
    sensor: SensorSpec | str | Path = "paper",
) -> Analysis:
    """Analyse a scheme over the window [0, ``window_s``] for a sensor error set.

    Parameters
    ----------
    scheme : SchemeSpec or str
        Rotation scheme (spec, built-in name, or schedule-file path).
    window_s : float
        Alignment window, s.
    lat_deg, height_m : float
        Site latitude (deg) and height (m).
    heading_deg, pitch_deg, roll_deg : float
        Carrier attitude, deg (heading clockwise from north).
    sensor : SensorSpec or str or pathlib.Path
        Sensor error set (default the paper's).

    Returns
    -------
    Analysis
        Kinematics, per-term effects, totals and the noise bound.
    """
    for name, v in (
        ("window_s", window_s),
        ("lat_deg", lat_deg),
        ("height_m", height_m),
        ("heading_deg", heading_deg),
        ("pitch_deg", pitch_deg),
        ("roll_deg", roll_deg),
    ):
        if not math.isfinite(v):
            raise ConfigError(f"{name}: expected a finite number, got {v!r}")
    if not 0 < window_s <= MAX_WINDOW_S:
        raise ConfigError(
            f"window_s: expected a number in (0, {MAX_WINDOW_S:g}] s, got {window_s:g}"
        )
    spec = scheme if isinstance(scheme, SchemeSpec) else SchemeSpec(name=str(scheme))
    sch = build_scheme(spec, duration_s=window_s)
    sens = load_sensor(sensor)
    core = _core.analyze(
        sch,
        lat_deg * u.DEG,
        height_m,
        heading_deg * u.DEG,
        pitch_deg * u.DEG,
        roll_deg * u.DEG,
        sens.to_core(),
        0.0,
        float(window_s),
    )
    terms = []
    for r in core["rows"]:
        unit, k = _TRIAD_UNIT[r["triad"]]
        terms.append(
            TermEffect(
                triad=r["triad"],
                term=r["term"],
                label=r["label"],
                unit=unit,
                period_mean_b=_scaled(r["period_mean_b"], k),
                window_mean_b=_scaled(r["window_mean_b"], k) or [],
                window_mean_n=_scaled(r["window_mean_n"], k) or [],
                heading_arcsec=r["heading_arcsec"],
                heading_open_loop_arcsec=r["heading_open_loop_arcsec"],
                level_arcsec=None if r["level_arcsec"] is None else list(r["level_arcsec"]),
                why=r["why"],
            )
        )
    bound = core["noise"]["bound"]
    return Analysis(
        scheme={"name": sch.name, "kind": sch.kind, **spec.to_dict()},
        window_s=float(window_s),
        site={"lat_deg": lat_deg, "height_m": height_m},
        carrier={"heading_deg": heading_deg, "pitch_deg": pitch_deg, "roll_deg": roll_deg},
        sensor=sens.description,
        schedule=_schedule(sch, core, window_s),
        terms=terms,
        heading_arcsec=core["heading_arcsec"],
        level_arcsec=list(core["level_arcsec"]),
        noise={
            "heading_bound_arcsec": bound["heading_arcsec"],
            "heading_end_point_bound_arcsec": bound["heading_end_point_arcsec"],
            "arw_eff_dpsh": bound["arw_eff"] / u.DEG_PER_SQRT_HOUR,
        },
        not_covered=list(core["not_covered"]),
    )


def _f(v: Any, spec: str = ".6g", unit: str = "", tiny: float = 0.0) -> str:
    if v is None:
        return "-"
    if isinstance(v, (list, tuple)):
        inner = ", ".join(_f(x, spec, tiny=tiny) for x in v)
        return f"[{inner}]" + (f" {unit}" if unit else "")
    if isinstance(v, float) and abs(v) < tiny:
        return "0"
    if isinstance(v, int) and not isinstance(v, bool):
        return str(v)
    return no_negative_zero(f"{v:{spec}}") + (f" {unit}" if unit else "")


def _row(table: Table, *cells: str) -> None:
    # Cells are plain text: square brackets (vectors, [phi_E, phi_N]) are not rich markup.
    table.add_row(*(escape(c) for c in cells))


def print_analysis(a: Analysis, console: Console | None = None) -> None:
    """Print the analysis as terminal tables.

    Parameters
    ----------
    a : Analysis
        The result of ``analyze``.
    console : rich.console.Console, optional
        Where to print (default: stdout).
    """
    con = console or Console(highlight=False)
    s = a.schedule
    kin = Table(
        title=escape(f"scheme {a.scheme['name']} over a {a.window_s:g} s window"),
        show_header=False,
        box=None,
        title_justify="left",
    )
    kin.add_column("quantity", no_wrap=True)
    kin.add_column("value")
    period = "aperiodic" if s["period_s"] is None else _f(s["period_s"], ".6f", "s")
    for k, v in [
        ("period", period),
        ("one-off lead before the cycle", _f(s["lead_s"], ".6g", "s")),
        (
            "cruise rate / acceleration limit",
            f"{_f(s['rate_dps'], '.6g', 'deg/s')} / {_f(s['accel_dps2'], '.6g', 'deg/s^2')}",
        ),
        (
            "acceleration phase / 180 deg move",
            f"{_f(s['accel_time_s'], '.4f', 's')} / {_f(s['move_180_s'], '.4f', 's')}",
        ),
        (
            "mean |rate| over a period / the window",
            f"{_f(s['mean_abs_rate_period_dps'], '.4f')} / "
            f"{_f(s['mean_abs_rate_window_dps'], '.4f', 'deg/s')}",
        ),
        (
            "travel / net angle in the window",
            f"{_f(s['travel_window_deg'], '.1f')} / {_f(s['net_angle_window_deg'], '.1f', 'deg')}",
        ),
        ("moves in the window", _f(s["moves_in_window"])),
        ("periods in the window", _f(s["periods_in_window"], ".3f")),
        ("window end after a period boundary", _f(s["window_end_after_boundary_s"], ".3f", "s")),
        ("windows ending on a boundary", _f(s["windows_on_period_boundaries_s"], ".3f", "s")),
    ]:
        _row(kin, k, v)
    con.print(kin)
    if a.terms:
        t = Table(
            title=escape(
                f"sensor errors ({a.sensor or 'custom'}); heading + = clockwise = +phi_U, arcsec"
            ),
            title_justify="left",
        )
        for col in (
            "triad",
            "term",
            "part",
            "period mean (b)",
            "window mean (n: E,N,U)",
            'heading "',
            'level E,N "',
        ):
            t.add_column(col)
        for e in a.terms:
            _row(
                t,
                e.triad,
                e.term,
                e.label,
                # Means below 1e-12 of a unit are round-off of exact cancellations: shown as 0.
                _f(e.period_mean_b, ".3g", e.unit, 1e-12),
                _f(e.window_mean_n, ".3g", e.unit, 1e-12),
                _f(e.heading_arcsec, ".2f"),
                _f(e.level_arcsec, ".2f"),
            )
        con.print(t)
    tot = Table(show_header=False, box=None)
    tot.add_column("quantity", no_wrap=True)
    tot.add_column("value")
    _row(tot, "predicted heading error (sum of terms)", _f(a.heading_arcsec, ".2f", "arcsec"))
    _row(tot, "predicted level error [phi_E, phi_N]", _f(a.level_arcsec, ".2f", "arcsec"))
    _row(
        tot,
        "white-noise heading bound (1 sigma)",
        f"{_f(a.noise['heading_bound_arcsec'], '.2f', 'arcsec')} (ARW "
        f"{_f(a.noise['arw_eff_dpsh'], '.3g', 'deg/sqrt(h)')}); "
        f"{_f(a.noise['heading_end_point_bound_arcsec'], '.2f')} with the vertical "
        "gyro bias free",
    )
    for item in a.not_covered:
        _row(tot, "not covered", item)
    con.print(tot)
