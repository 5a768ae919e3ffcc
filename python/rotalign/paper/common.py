"""Shared pieces of the paper report: configuration, section results, sensors, seeds, figures.

API
---
PaperConfig
    Every setting of the report (the paper's parameters by default); ``.to_dict()``.
Section, Table, FigureSpec
    What a section module returns: lead text, tables (units in headers), figures, summary.
Context
    What a section module receives: the config and a progress reporter.
noise_free(spec), paper_sensor(), factor_sensor(update)
    Sensor variants (frozen ``SensorSpec`` objects).
sub_seed(seed, *path)
    A reproducible 63-bit seed for one draw of the report (numpy SeedSequence).
heading_error_arcsec(history, scheme, carrier_heading_deg)
    The IMU heading error along a filter history against the known truth.
wrap_arcsec(deg)
    An angle difference in deg wrapped to [-180, 180), in arcsec.
simulate_align(config, scheme, sensor, encoder=..., ...) -> AlignRun
    Simulate a still carrier and align it with the section 7 filter.
paper_monte_carlo(config, scheme, sensor, runs=..., seed=..., tuning=..., encoder=...)
    The report's Monte Carlo at the configuration's site, rate and window.
new_figure(width_in, height_in), style(), save_figure(fig, stem, directory)
    Print-sized matplotlib figures (Agg, no pyplot), the report's style, and deterministic
    PNG + SVG files.
SCHEMES, SCHEME_COLORS
    The five compared schemes with their labels, and the one colour of each in every figure.
clean(obj)
    Round floats for ``summary.json`` and refuse NaN/inf.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from rotalign.config import SensorSpec, load_sensor

__all__ = [
    "SCHEMES",
    "SCHEME_COLORS",
    "AlignRun",
    "Context",
    "FigureSpec",
    "PaperConfig",
    "Section",
    "Table",
    "clean",
    "factor_sensor",
    "heading_error_arcsec",
    "new_figure",
    "noise_free",
    "paper_sensor",
    "save_figure",
    "paper_monte_carlo",
    "simulate_align",
    "style",
    "sub_seed",
    "wrap_arcsec",
]

#: The five schemes of the paper's comparison, in display order, with their labels.
SCHEMES: tuple[tuple[str, str], ...] = (
    ("static", "single-position (static)"),
    ("two-position", "two-position (0/180 deg)"),
    ("continuous", "(a) continuous"),
    ("typical", "(b) typical"),
    ("improved", "(c) improved"),
)

#: One colour per scheme in every figure of the report (matplotlib's default cycle, fixed).
SCHEME_COLORS: dict[str, str] = {
    "static": "C0",
    "two-position": "C1",
    "continuous": "C2",
    "typical": "C3",
    "improved": "C4",
}


@dataclass(frozen=True)
class PaperConfig:
    """Settings of the paper report; the defaults are the paper's (docs/theory.md §7).

    Attributes
    ----------
    runs : int
        Monte Carlo runs per scheme (the paper simulated 10).
    seed : int
        Base seed of every random draw in the report.
    quick : bool
        Smaller rate/dwell sweep (for tests); the physics settings are unchanged.
    lat_deg, height_m : float
        Site: latitude, deg (the paper's Beijing 39.9), and height, m.
    duration_s : float
        Alignment window, s (8 min).
    rate_dps, dwell_s : float
        Cruise rate, deg/s, and dwell after each move, s (18 deg/s, Ts = 1 s).
    imu_rate_hz : float
        IMU output rate, Hz.
    sensor : str
        The simulated error set (``"paper"``: section 3.1.5 with docs/theory.md §5 accels).
    turn_on_gyro_dph, turn_on_accel_ug : float
        1-sigma turn-on spread added per run / per installation, deg/h and micro-g (equal to
        the filter's bias prior).
    mounting_level_arcsec, mounting_heading_arcsec : float
        1-sigma of the INS-case mounting error per installation in the turntable test, arcsec.
    table_tilt_arcsec : float
        1-sigma per horizontal axis of the turntable top's tilt from level per installation,
        arcsec (a level error fixed in the navigation frame).
    installations : int
        Installations of the turntable test (the paper: 3).
    table_headings_deg : tuple of float
        Turntable positions, deg (the paper: 0, 45, ..., 315).
    sweep_rates_dps, sweep_dwells_s : tuple of float
        Grid of the rate/dwell trade-off.
    sweep_runs : int
        Monte Carlo runs per grid point of the trade-off (the same seeds at every point; 12
        keeps the default report near 2 minutes on 2 cores: 45 points x 2 modes).
    """

    runs: int = 100
    seed: int = 1
    quick: bool = False
    lat_deg: float = 39.9
    height_m: float = 50.0
    duration_s: float = 480.0
    rate_dps: float = 18.0
    dwell_s: float = 1.0
    imu_rate_hz: float = 100.0
    sensor: str = "paper"
    turn_on_gyro_dph: float = 0.02
    turn_on_accel_ug: float = 50.0
    mounting_level_arcsec: float = 3.0
    mounting_heading_arcsec: float = 5.0
    table_tilt_arcsec: float = 3.0
    installations: int = 3
    table_headings_deg: tuple[float, ...] = (0.0, 45.0, 90.0, 135.0, 180.0, 225.0, 270.0, 315.0)
    sweep_rates_dps: tuple[float, ...] = (3.0, 6.0, 9.0, 12.0, 18.0, 24.0, 36.0, 48.0, 60.0)
    sweep_dwells_s: tuple[float, ...] = (0.5, 1.0, 2.0, 5.0, 10.0)
    sweep_runs: int = 12

    @classmethod
    def quick_config(cls, runs: int = 10, seed: int = 1) -> PaperConfig:
        """Return the quick configuration: the same physics on a 3 x 2 sweep grid."""
        return cls(
            runs=runs,
            seed=seed,
            quick=True,
            sweep_rates_dps=(6.0, 18.0, 48.0),
            sweep_dwells_s=(1.0, 5.0),
            sweep_runs=8,
        )

    def to_dict(self) -> dict[str, Any]:
        """Return every setting (lists for tuples)."""
        d = asdict(self)
        return {k: list(v) if isinstance(v, tuple) else v for k, v in d.items()}


@dataclass(frozen=True)
class Table:
    """An HTML table: a title, column headers (with units) and rows of display strings."""

    title: str
    columns: Sequence[str]
    rows: Sequence[Sequence[str]]
    note: str = ""
    #: Rendered folded (an HTML ``<details>`` element): the full version of a short table.
    collapsed: bool = False


@dataclass(frozen=True)
class FigureSpec:
    """A figure already written as ``<stem>.png`` and ``<stem>.svg``, with its caption."""

    stem: str
    caption: str


@dataclass
class Section:
    """One report section as the HTML builder renders it.

    Attributes
    ----------
    key : str
        ``"a"`` ... ``"f"``.
    title : str
        Heading.
    lead : str
        What the section shows and why (HTML-escaped by the builder; paragraphs split on
        blank lines).
    figures : list of FigureSpec
        Figures, in order.
    tables : list of Table
        Tables, in order.
    summary : dict
        Every number the section shows, for ``summary.json``.
    notes : list of str
        Findings, one line each (rendered as a list).
    """

    key: str
    title: str
    lead: str
    figures: list[FigureSpec] = field(default_factory=list)
    tables: list[Table] = field(default_factory=list)
    summary: dict[str, Any] = field(default_factory=dict)
    notes: list[str] = field(default_factory=list)


Progress = Callable[[str, int, int], None]


@dataclass(frozen=True)
class Context:
    """What a section module gets: the settings, where figures go, and a progress callback.

    ``progress(step, done, total)`` reports a step's advance (a no-op by default).
    """

    config: PaperConfig
    figures_dir: Path
    progress: Progress = lambda step, done, total: None


def paper_sensor(config: PaperConfig) -> SensorSpec:
    """Return the simulated error set of the report (default: the paper's)."""
    return load_sensor(config.sensor)


def noise_free(spec: SensorSpec) -> SensorSpec:
    """Return ``spec`` with every random term off (ARW, VRW, random walks, Markov, quantisation).

    What is left is the deterministic part of the error set.
    """
    g = spec.gyro.model_copy(
        update={
            "arw_dpsh": (0.0, 0.0, 0.0),
            "rrw_dph_per_sqrt_h": (0.0, 0.0, 0.0),
            "markov": None,
            "quantization_arcsec": 0.0,
        }
    )
    a = spec.accel.model_copy(
        update={
            "vrw_ug_per_sqrt_hz": (0.0, 0.0, 0.0),
            "random_walk_ug_per_sqrt_h": (0.0, 0.0, 0.0),
            "markov": None,
            "quantization_mps": 0.0,
        }
    )
    return spec.model_copy(update={"gyro": g, "accel": a})


def factor_sensor(description: str, gyro: dict[str, Any]) -> SensorSpec:
    """Return a sensor with only the given gyro terms (datasheet units), everything else off."""
    return SensorSpec.model_validate({"description": description, "gyro": gyro})


def sub_seed(seed: int, *path: int) -> int:
    """Return a 63-bit seed for one draw, derived from the report seed and a path of integers.

    Independent streams for every (section, item) from one base seed (numpy SeedSequence).
    """
    state = np.random.SeedSequence([seed, *path]).generate_state(2, dtype=np.uint32)
    return (int(state[0]) << 31) ^ int(state[1])


def wrap_arcsec(deg: np.ndarray | float) -> np.ndarray:
    """Return an angle difference given in deg, wrapped to [-180, 180) deg, in arcsec."""
    return ((np.asarray(deg, dtype=float) + 180.0) % 360.0 - 180.0) * 3600.0


def heading_error_arcsec(
    t_s: np.ndarray, heading_deg: np.ndarray, theta_rad: np.ndarray, carrier_heading_deg: float
) -> np.ndarray:
    """Return the IMU heading error (estimate minus truth, clockwise +) along a history, arcsec.

    The IMU's true heading is the carrier heading minus the encoder angle (theta is
    counter-clockwise, heading clockwise).

    Parameters
    ----------
    t_s : numpy.ndarray
        (m,) times, s (only for the shape check).
    heading_deg : numpy.ndarray
        (m,) estimated IMU heading, deg.
    theta_rad : numpy.ndarray
        (m,) true encoder angle at the same times, rad.
    carrier_heading_deg : float
        The carrier's true heading, deg.

    Returns
    -------
    numpy.ndarray
        (m,) error, arcsec.
    """
    if t_s.shape != heading_deg.shape or t_s.shape != theta_rad.shape:
        raise ValueError("t_s, heading_deg and theta_rad must have one shape")
    truth = carrier_heading_deg - np.degrees(theta_rad)
    return wrap_arcsec(heading_deg - truth)


# Print size: a 7 inch column at 9 pt reads at A4/Letter width.
# Typed loosely: matplotlib's stubs key rcParams by literal names.
_RC: Any = {
    "font.size": 9.0,
    "axes.titlesize": 9.5,
    "axes.labelsize": 9.0,
    "legend.fontsize": 7.5,
    "xtick.labelsize": 8.0,
    "ytick.labelsize": 8.0,
    "lines.linewidth": 1.3,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "svg.hashsalt": "rotalign-paper",
    "svg.fonttype": "path",
}
PNG_DPI = 150


def new_figure(width_in: float = 7.0, height_in: float = 3.6) -> Any:
    """Return a matplotlib ``Figure`` (no pyplot, so no global state and no GUI backend)."""
    import matplotlib

    matplotlib.use("Agg", force=True)
    from matplotlib.figure import Figure

    with matplotlib.rc_context(_RC):
        fig = Figure(figsize=(width_in, height_in), layout="constrained")
    return fig


def style() -> Any:
    """Return a context manager applying the report's matplotlib style (use while drawing)."""
    import matplotlib

    return matplotlib.rc_context(_RC)


def _write_bytes(data: bytes, fh: Any) -> None:
    fh.write(data)


def save_figure(fig: Any, stem: str, directory: Path) -> None:
    """Write ``<stem>.png`` and ``<stem>.svg`` atomically, without dates (deterministic bytes)."""
    import io

    import matplotlib

    from rotalign.io import atomic_write

    with matplotlib.rc_context(_RC):
        for fmt, meta in (("png", {"Software": None}), ("svg", {"Date": None})):
            buf = io.BytesIO()
            fig.savefig(buf, format=fmt, dpi=PNG_DPI, metadata=meta)
            atomic_write(
                directory / f"{stem}.{fmt}", functools.partial(_write_bytes, buf.getvalue())
            )


def clean(obj: Any, digits: int = 7) -> Any:
    """Return ``obj`` with floats rounded to ``digits`` significant digits; refuse NaN and inf.

    Tuples become lists and numpy scalars/arrays plain Python values, so ``json.dumps`` with
    sorted keys gives the same bytes for the same numbers.
    """
    if isinstance(obj, dict):
        return {str(k): clean(v, digits) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [clean(v, digits) for v in obj]
    if isinstance(obj, np.ndarray):
        return clean(obj.tolist(), digits)
    if isinstance(obj, (bool, np.bool_)):
        return bool(obj)
    if isinstance(obj, (int, np.integer)):
        return int(obj)
    if isinstance(obj, (float, np.floating)):
        x = float(obj)
        if not math.isfinite(x):
            raise ValueError(f"summary: expected finite numbers, got {x!r}")
        if x == 0.0:
            return 0.0
        return float(f"{x:.{digits}g}")
    return obj


@dataclass(frozen=True)
class AlignRun:
    """One simulated alignment: the answer and its heading-error history.

    Attributes
    ----------
    result : rotalign.align.AlignResult
        The alignment result.
    t_s : numpy.ndarray
        (m,) history times, s.
    heading_error_arcsec : numpy.ndarray
        (m,) IMU heading error along the history (estimate minus truth, clockwise +), arcsec.
    heading_sigma_arcsec : numpy.ndarray
        (m,) the filter's heading 1-sigma, arcsec.
    """

    result: Any
    t_s: np.ndarray
    heading_error_arcsec: np.ndarray
    heading_sigma_arcsec: np.ndarray

    @property
    def final_error_arcsec(self) -> float:
        """Final IMU heading error, arcsec."""
        return float(self.heading_error_arcsec[-1])

    @property
    def final_sigma_arcsec(self) -> float:
        """Final heading 1-sigma, arcsec."""
        return float(self.heading_sigma_arcsec[-1])


def paper_monte_carlo(
    config: PaperConfig,
    scheme: Any,
    sensor: SensorSpec,
    *,
    runs: int,
    seed: int,
    tuning: Any,
    encoder: str,
    turn_on: bool = False,
    progress: Callable[[int, int], None] | None = None,
) -> Any:
    """Run the report's Monte Carlo of one scheme at the configuration's site, rate and window.

    Parameters
    ----------
    config : PaperConfig
        Site, window, IMU rate and the turn-on spread.
    scheme : SchemeSpec
        The rotation scheme.
    sensor : SensorSpec
        The simulated errors.
    runs, seed : int
        Number of runs and the base seed.
    tuning : rotalign.align.Tuning
        The filter's sensor model.
    encoder : str
        ``"off"`` or ``"heading"``.
    turn_on : bool
        Draw fresh biases per run from the configuration's turn-on spread (deg/h, ug).
    progress : callable, optional
        ``progress(done, total)`` after each batch of runs.

    Returns
    -------
    rotalign.montecarlo.McResult
        The runs.
    """
    from rotalign.align import AlignOptions
    from rotalign.montecarlo import monte_carlo

    return monte_carlo(
        scheme,
        runs=runs,
        seed=seed,
        lat_deg=config.lat_deg,
        height_m=config.height_m,
        rate_hz=config.imu_rate_hz,
        duration_s=config.duration_s,
        sensor=sensor,
        tuning=tuning,
        options=AlignOptions(encoder=encoder),
        turn_on_gyro_dph=config.turn_on_gyro_dph if turn_on else 0.0,
        turn_on_accel_ug=config.turn_on_accel_ug if turn_on else 0.0,
        progress=progress,
    )


def simulate_align(
    config: PaperConfig,
    scheme: Any,
    sensor: SensorSpec,
    *,
    encoder: str,
    tuning: Any = None,
    seed: int = 0,
    heading_deg: float = 0.0,
    pitch_deg: float = 0.0,
    roll_deg: float = 0.0,
    imu_rate_hz: float | None = None,
) -> AlignRun:
    """Simulate the carrier and align it with the section 7 filter; return the run.

    Parameters
    ----------
    config : PaperConfig
        Site, window and IMU rate.
    scheme : SchemeSpec
        The rotation scheme.
    sensor : SensorSpec
        The simulated errors.
    encoder : str
        ``"off"`` or ``"heading"`` (the encoder heading-constancy aid).
    tuning : rotalign.align.Tuning, optional
        The filter's sensor model (default ``Tuning.navigation_grade()``).
    seed : int
        Seed of the random terms.
    heading_deg, pitch_deg, roll_deg : float
        The simulated carrier attitude, deg.
    imu_rate_hz : float, optional
        IMU rate, Hz (default the config's).

    Returns
    -------
    AlignRun
        The result and its heading-error history against the simulated carrier.
    """
    from rotalign.align import AlignOptions, Tuning, align
    from rotalign.schemes import build_scheme
    from rotalign.sim import simulate

    log = simulate(
        scheme,
        lat_deg=config.lat_deg,
        height_m=config.height_m,
        heading_deg=heading_deg,
        pitch_deg=pitch_deg,
        roll_deg=roll_deg,
        rate_hz=imu_rate_hz or config.imu_rate_hz,
        duration_s=config.duration_s,
        sensor=sensor,
        seed=seed,
    )
    res = align(
        log,
        lat_deg=config.lat_deg,
        height_m=config.height_m,
        tuning=tuning or Tuning.navigation_grade(),
        options=AlignOptions(encoder=encoder),
        check=False,
    )
    h = res.history
    sch = build_scheme(scheme, duration_s=config.duration_s)
    err = heading_error_arcsec(h.t_s, h.attitude_deg[:, 0], sch.theta(h.t_s), heading_deg)
    return AlignRun(res, h.t_s, err, h.sigma_arcsec[:, 0])
