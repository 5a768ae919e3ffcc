"""The sweep file: fixed values, axes, seeds and criterion; its design points and their keys.

A sweep file (TOML or JSON) has the tables ``[sweep]`` (``seeds``, ``seed``, ``batch``,
``history_step_s``), ``[base]`` (fixed values), ``[axes]`` (lists of values; the grid is their
Cartesian product), ``[criterion]`` (``kind``, ``target_arcsec``) and ``[plots]``
(``heatmap = [AXIS, AXIS]``). Keys of ``[base]`` and ``[axes]`` are the parameters in
``PARAMETERS`` or dotted overrides: ``sensor.gyro.asymmetry_ppm`` (any field of the simulated
sensor file), ``tune.arw_dpsh`` (any field of the filter tuning), ``align.encoder`` (any
aligner option).

A design point's key is a hash of everything that decides its runs (the resolved scheme,
sensor, tuning, options, site, attitude, log length and rate); with the run's seed it keys one
row of ``runs.parquet``.

API
---
SweepSpec, Criterion, Point, load_spec(path), PARAMETERS
"""

from __future__ import annotations

import dataclasses
import hashlib
import itertools
import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from rotalign._errors import ConfigError
from rotalign.align import AlignOptions, Tuning
from rotalign.config import (
    SCHEME_OPTIONS,
    SchemeSpec,
    SensorSpec,
    load_sensor,
    read_table,
    validate,
)
from rotalign.sea import SeaSpec, check_sea_phases, lever_arm, load_sea

__all__ = ["PARAMETERS", "Criterion", "Point", "SweepSpec", "load_spec"]

#: Scheme parameters (SchemeSpec fields; ``scheme`` is its name or a schedule file).
SCHEME_PARAMETERS = ("scheme", *SCHEME_OPTIONS)
#: Run parameters with their defaults (those of ``rotalign montecarlo``).
RUN_DEFAULTS: dict[str, Any] = {
    "duration_s": 480.0,
    "imu_rate_hz": 100.0,
    "lat_deg": 39.9,
    "height_m": 50.0,
    "heading_deg": 0.0,
    "pitch_deg": 0.0,
    "roll_deg": 0.0,
    "sensor": "paper",
    "tune": "sensor",
    "turn_on_gyro_dph": 0.0,
    "turn_on_accel_ug": 0.0,
    # A moored ship: a sea-state preset or file ("none": a still carrier), and the IMU's
    # position from the ship's centre of rotation, m.
    "sea": "none",
    "lever_arm_to_motion_centre_m": (0.0, 0.0, 0.0),
    # "random": each run draws the sway lines' phases (the sea as a random process); "fixed":
    # every run repeats the sea file's one realisation.
    "sea_phases": "random",
}
_NOT_NUMBERS = ("sensor", "tune", "sea", "lever_arm_to_motion_centre_m", "sea_phases")
PARAMETERS = SCHEME_PARAMETERS + tuple(RUN_DEFAULTS)
_PREFIXES = ("sensor.", "tune.", "align.")
_TUNE_FIELDS = {f.name for f in dataclasses.fields(Tuning)} - {"name"}
_ALIGN_FIELDS = {f.name for f in dataclasses.fields(AlignOptions)}
_VEC3_TUNE = {"arw_dpsh", "vrw_ug_per_sqrt_hz", "gyro_bias_dph", "accel_bias_ug"}
_VEC3_TUNE |= {"gyro_rrw_dph_per_sqrt_h", "accel_rw_ug_per_sqrt_h", "gyro_markov_dph"}
_VEC3_TUNE |= {"lever_arm_m"}
CRITERIA = ("rms_heading", "time_to_target")
_ASYMMETRY_PAIR = {"asymmetry_ppm": "asymmetry_datasheet_ppm"}
_ASYMMETRY_PAIR |= {v: k for k, v in _ASYMMETRY_PAIR.items()}


@dataclass(frozen=True)
class Criterion:
    """How the best design is chosen.

    Attributes
    ----------
    kind : str
        ``"rms_heading"``: the smallest RMS over seeds of the final heading error at the
        point's alignment time T; ``"time_to_target"``: the shortest time after which the RMS
        heading error stays at or below ``target_arcsec``.
    target_arcsec : float
        Target heading accuracy, arcsec (``time_to_target`` only).
    """

    kind: str = "rms_heading"
    target_arcsec: float = 60.0


@dataclass(frozen=True)
class Point:
    """One design point: its parameters (as given) and the resolved run settings.

    Attributes
    ----------
    key : str
        Hash of everything that decides its runs (16 hex digits).
    params : dict
        Flat parameters (base values and this point's axis values), JSON-safe scalars.
    scheme : SchemeSpec
        The rotation scheme.
    sensor : SensorSpec
        The simulated IMU.
    tuning : Tuning
        The filter's sensor model.
    options : AlignOptions
        Aligner settings.
    run : dict
        ``duration_s``, ``imu_rate_hz``, site, attitude, turn-on spreads (floats).
    index : tuple of int
        Position of each axis value in its axis.
    sea : SeaSpec or None
        The carrier's sway (None: still).
    motion_lever : tuple of float
        The IMU's position from the ship's centre of rotation, m.
    sea_phases : str
        ``"random"`` (each run draws the sway lines' phases) or ``"fixed"``.
    """

    key: str
    params: dict[str, Any]
    scheme: SchemeSpec
    sensor: SensorSpec
    tuning: Tuning
    options: AlignOptions
    run: dict[str, float]
    index: tuple[int, ...] = ()
    sea: SeaSpec | None = None
    motion_lever: tuple[float, float, float] = (0.0, 0.0, 0.0)
    sea_phases: str = "random"


@dataclass(frozen=True)
class SweepSpec:
    """A sweep: fixed values, axes, seeds per point, criterion.

    Attributes
    ----------
    base : dict
        Fixed parameters (``sensor`` may be a ``SensorSpec``, ``tune`` a ``Tuning``).
    axes : dict of str to list
        Values of each swept parameter, in order.
    seeds : int
        Runs per design point.
    seed : int
        Base seed: run i of every point uses the core's ``run_seed(seed, i)`` (common random
        numbers across points, so design differences are not masked by different noise).
    batch : int
        Runs of one point per task.
    history_step_s : float
        Spacing of the heading history kept per run (for the time-to-target criterion), s.
    criterion : Criterion
        How the best design is chosen.
    heatmap : tuple of str
        The two axes of the heat map (default the first two with several values).
    source : str
        Where the spec came from (named in error messages).
    root : pathlib.Path
        Directory that relative file names in the spec are read from.
    """

    base: dict[str, Any]
    axes: dict[str, list[Any]]
    seeds: int = 10
    seed: int = 1
    batch: int = 8
    history_step_s: float = 10.0
    criterion: Criterion = field(default_factory=Criterion)
    heatmap: tuple[str, ...] = ()
    source: str = "sweep"
    root: Path = field(default_factory=Path)

    def __post_init__(self) -> None:
        """Check the settings and every parameter name, naming the field."""
        src = self.source
        for name, v, lo in (("seeds", self.seeds, 1), ("batch", self.batch, 1)):
            if not (isinstance(v, int) and not isinstance(v, bool) and v >= lo):
                raise ConfigError(f"{src}: sweep.{name}: expected an integer >= {lo}, got {v!r}")
        if not (isinstance(self.seed, int) and 0 <= self.seed < 2**64):
            raise ConfigError(
                f"{src}: sweep.seed: expected an integer in [0, 2^64), got {self.seed!r}"
            )
        if not (_is_number(self.history_step_s) and self.history_step_s > 0):
            raise ConfigError(
                f"{src}: sweep.history_step_s: expected a number > 0, got {self.history_step_s!r}"
            )
        c = self.criterion
        if c.kind not in CRITERIA:
            raise ConfigError(
                f"{src}: criterion.kind: expected {' or '.join(CRITERIA)}, got {c.kind!r}"
            )
        if not (_is_number(c.target_arcsec) and c.target_arcsec > 0):
            raise ConfigError(
                f"{src}: criterion.target_arcsec: expected a number > 0, got {c.target_arcsec!r}"
            )
        for table, keys in (("base", self.base), ("axes", self.axes)):
            for k in keys:
                _check_name(f"{src}: {table}.{k}", k)
        for k, vals in self.axes.items():
            if not isinstance(vals, list) or not vals:
                raise ConfigError(f"{src}: axes.{k}: expected a non-empty list of values")
            if len({_canon(v) for v in vals}) != len(vals):
                raise ConfigError(f"{src}: axes.{k}: expected distinct values, got {vals!r}")
        both = set(self.base) & set(self.axes)
        if both:
            raise ConfigError(f"{src}: {sorted(both)[0]}: given in both [base] and [axes]")
        if self.heatmap and (
            len(self.heatmap) != 2 or any(a not in self.axes for a in self.heatmap)
        ):
            raise ConfigError(
                f"{src}: plots.heatmap: expected two names of [axes], got {list(self.heatmap)!r}"
            )

    @property
    def size(self) -> int:
        """Number of design points."""
        return math.prod(len(v) for v in self.axes.values())

    def points(self) -> list[Point]:
        """Return every design point, resolved and checked (axes vary last-fastest)."""
        names = list(self.axes)
        out = []
        ranges = [range(len(self.axes[n])) for n in names]
        for index in itertools.product(*ranges):
            values = [self.axes[n][i] for n, i in zip(names, index, strict=True)]
            params = {**self.base, **dict(zip(names, values, strict=True))}
            out.append(dataclasses.replace(self._resolve(params), index=index))
        return out

    def _resolve(self, params: dict[str, Any]) -> Point:
        where = ", ".join(f"{k} = {_show(params[k])}" for k in self.axes)
        src = f"{self.source}: design point ({where})" if where else self.source
        try:
            return _resolve(params, self.root)
        except ConfigError as e:
            raise ConfigError(f"{src}: {e}") from None


def _is_number(v: object) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def _check_name(where: str, name: str) -> None:
    if name in PARAMETERS:
        return
    if name.startswith("tune.") and name[5:] in _TUNE_FIELDS:
        return
    if name.startswith("align.") and name[6:] in _ALIGN_FIELDS:
        return
    if name.startswith("sensor.") and len(name) > 7:
        return  # checked against the sensor model when the point is resolved
    raise ConfigError(
        f"{where}: unknown parameter; expected one of {', '.join(PARAMETERS)}, "
        f"or sensor.<field>, tune.<{'|'.join(sorted(_TUNE_FIELDS))}>, align.<option>"
    )


def _show(v: Any) -> str:
    if isinstance(v, SensorSpec):
        return "<sensor>"
    if isinstance(v, Tuning):
        return "<tuning>"
    return json.dumps(v)


def _canon(v: Any) -> str:
    """Return the canonical JSON of a value: numbers as floats, so 18 and 18.0 are one."""
    return json.dumps(_normal(v), sort_keys=True, separators=(",", ":"))


def _normal(v: Any) -> Any:
    if isinstance(v, bool) or v is None or isinstance(v, str):
        return v
    if isinstance(v, (int, float)):
        return float(v)
    if isinstance(v, (list, tuple)):
        return [_normal(x) for x in v]
    if isinstance(v, dict):
        return {str(k): _normal(x) for k, x in v.items()}
    if isinstance(v, (SensorSpec, SchemeSpec, SeaSpec)):
        return _normal(v.model_dump(mode="json"))
    if isinstance(v, (Tuning, AlignOptions)):
        return _normal(dataclasses.asdict(v))
    return str(v)


def _set_path(d: dict[str, Any], path: list[str], value: Any, name: str) -> None:
    for p in path[:-1]:
        sub = d.get(p)
        if sub is None:
            sub = d[p] = {}
        if not isinstance(sub, dict):
            raise ConfigError(f"{name}: {p} is not a table")
        d = sub
    d[path[-1]] = value


def _file(value: Any, root: Path) -> Any:
    """Return a file name relative to the spec's directory; preset names stay as they are."""
    if isinstance(value, str) and Path(value).suffix.lower() in (".toml", ".json"):
        p = Path(value)
        return str(p if p.is_absolute() else root / p)
    return value


def _resolve(params: dict[str, Any], root: Path) -> Point:
    run = {**RUN_DEFAULTS, **{k: v for k, v in params.items() if k in RUN_DEFAULTS}}
    scheme_data = {k: params[k] for k in SCHEME_PARAMETERS if k in params}
    scheme_data["name"] = _file(scheme_data.pop("scheme", "improved"), root)
    scheme = validate(SchemeSpec, scheme_data, "scheme")
    sensor_in = run["sensor"]
    sensor = load_sensor(sensor_in if isinstance(sensor_in, SensorSpec) else _file(sensor_in, root))
    overrides = {k[7:]: v for k, v in params.items() if k.startswith("sensor.")}
    if overrides:
        data = sensor.model_dump(mode="json", exclude_none=True)
        for path, v in overrides.items():
            parts = path.split(".")
            # The two spellings of the asymmetry exclude each other: the override wins.
            other = _ASYMMETRY_PAIR.get(parts[-1])
            if other is not None and len(parts) == 2 and isinstance(data.get(parts[0]), dict):
                data[parts[0]].pop(other, None)
            _set_path(data, parts, v, f"sensor.{path}")
        sensor = validate(SensorSpec, data, "sensor")
    tuning = _tuning(run["tune"], sensor, params, root)
    opt_values = {k[6:]: v for k, v in params.items() if k.startswith("align.")}
    if isinstance(opt_values.get("states"), list):
        opt_values["states"] = tuple(opt_values["states"])
    options = AlignOptions(**opt_values)
    numbers = {}
    for k, v in run.items():
        if k in _NOT_NUMBERS:
            continue
        if not _is_number(v):
            raise ConfigError(f"{k}: expected a finite number, got {_show(v)}")
        numbers[k] = float(v)
    for k in ("duration_s", "imu_rate_hz"):
        if numbers[k] <= 0:
            raise ConfigError(f"{k}: expected a number > 0, got {numbers[k]!r}")
    for k in ("turn_on_gyro_dph", "turn_on_accel_ug"):
        if numbers[k] < 0:
            raise ConfigError(f"{k}: expected a number >= 0, got {numbers[k]!r}")
    sea = None if run["sea"] == "none" else load_sea(_file(run["sea"], root))
    arm = lever_arm(run["lever_arm_to_motion_centre_m"])
    phases = check_sea_phases(run["sea_phases"])
    identity: dict[str, Any] = {
        "scheme": scheme,
        "scheme_file": _file_digest(scheme.name) if scheme.is_schedule_file else None,
        "sensor": sensor,
        "tuning": tuning,
        "options": options,
        "run": numbers,
    }
    if sea is not None or arm != (0.0, 0.0, 0.0):
        # Only then: a still point keeps the key it had before sea states existed.
        identity["sea"] = sea
        identity["motion_lever"] = arm
        identity["sea_phases"] = phases
    key = hashlib.sha256(_canon(identity).encode()).hexdigest()[:16]
    shown = {k: _column_value(v) for k, v in params.items()}
    return Point(
        key,
        shown,
        scheme,
        sensor,
        tuning,
        options,
        numbers,
        sea=sea,
        motion_lever=arm,
        sea_phases=phases,
    )


def _file_digest(name: str) -> str:
    try:
        return hashlib.sha256(Path(name).read_bytes()).hexdigest()
    except OSError as e:
        raise ConfigError(f"scheme: cannot read {name} ({e.strerror or e})") from None


def _column_value(v: Any) -> Any:
    """Return a parameter as a table cell: floats, strings, the rest as JSON."""
    if isinstance(v, bool) or isinstance(v, str):
        return v
    if isinstance(v, (int, float)):
        return float(v)
    if isinstance(v, SensorSpec):
        return v.description or "sensor"
    if isinstance(v, Tuning):
        return v.name
    return _canon(v)


def _tuning(tune: Any, sensor: SensorSpec, params: dict[str, Any], root: Path) -> Tuning:
    if isinstance(tune, Tuning):
        t = tune
    elif tune == "sensor":
        t = Tuning.from_sensor(sensor, name="the simulated sensor")
    elif tune == "navigation-grade":
        t = Tuning.navigation_grade()
    elif isinstance(tune, str):
        t = Tuning.from_sensor(_file(tune, root))
    else:
        raise ConfigError(
            "tune: expected 'sensor', 'navigation-grade', 'ideal', 'paper' or a sensor file"
        )
    changes: dict[str, Any] = {}
    for k, v in params.items():
        if not k.startswith("tune."):
            continue
        name = k[5:]
        if name in _VEC3_TUNE and _is_number(v):
            v = (float(v),) * 3
        elif isinstance(v, list):
            v = tuple(float(x) for x in v)
        changes[name] = v
    return dataclasses.replace(t, **changes) if changes else t


def load_spec(path: str | Path) -> SweepSpec:
    """Read a sweep file (TOML or JSON).

    Parameters
    ----------
    path : str or pathlib.Path
        The sweep file.

    Returns
    -------
    SweepSpec
        The checked spec (every design point is resolved once, so a bad value fails here).
    """
    p = Path(path)
    data = read_table(p)
    name = str(p)
    allowed = {"sweep", "base", "axes", "criterion", "plots"}
    for k, v in data.items():
        if k not in allowed:
            raise ConfigError(f"{name}: {k}: unknown table; expected {', '.join(sorted(allowed))}")
        if not isinstance(v, dict):
            raise ConfigError(f"{name}: {k}: expected a table")
    sw = dict(data.get("sweep", {}))
    for k in sw:
        if k not in ("seeds", "seed", "batch", "history_step_s"):
            raise ConfigError(
                f"{name}: sweep.{k}: unknown field; expected seeds, seed, batch, history_step_s"
            )
    crit = dict(data.get("criterion", {}))
    for k in crit:
        if k not in ("kind", "target_arcsec"):
            raise ConfigError(f"{name}: criterion.{k}: unknown field; expected kind, target_arcsec")
    plots = dict(data.get("plots", {}))
    for k in plots:
        if k != "heatmap":
            raise ConfigError(f"{name}: plots.{k}: unknown field; expected heatmap")
    heat = plots.get("heatmap", [])
    if not isinstance(heat, list):
        raise ConfigError(f"{name}: plots.heatmap: expected a list of two axis names")
    spec = SweepSpec(
        base=dict(data.get("base", {})),
        axes=dict(data.get("axes", {})),
        seeds=sw.get("seeds", 10),
        seed=sw.get("seed", 1),
        batch=sw.get("batch", 8),
        history_step_s=sw.get("history_step_s", 10.0),
        criterion=Criterion(crit.get("kind", "rms_heading"), crit.get("target_arcsec", 60.0)),
        heatmap=tuple(heat),
        source=name,
        root=p.parent,
    )
    spec.points()
    return spec
