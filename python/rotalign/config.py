"""Validated configuration in datasheet units: sensors, schemes and schedule files.

Every model is frozen and rejects unknown fields; field names carry their unit (``bias_dph``
is deg/h, ``vrw_ug_per_sqrt_hz`` is micro-g/sqrt(Hz) ...), so a value in the wrong unit is an
unknown-field error that lists the accepted names. Triad quantities accept one number (all
three axes) or a list of three (x right, y front, z up: the IMU frame).

API
---
SensorSpec (GyroSpec, AccelSpec, Mounting, ...)
    A sensor error set; ``.to_core()`` gives the SI dict of the binding.
load_sensor(spec)
    A ``SensorSpec`` from itself, a preset name (``"ideal"``, ``"paper"``) or a TOML/JSON file.
SchemeSpec
    A built-in scheme (or a schedule file) with its rate, dwell and drive parameters.
ScheduleSpec, StepSpec, load_schedule(path)
    The custom schedule file format.
validate(model, data, source, options=False)
    Build a model, turning a pydantic error into one ``ConfigError`` line.
PRESETS
    Names of the packaged sensor presets.
"""

from __future__ import annotations

import math
import typing
from pathlib import Path
from typing import Annotated, Any, TypeVar

from pydantic import (
    BaseModel,
    ConfigDict,
    PlainSerializer,
    PlainValidator,
    StrictBool,
    StrictStr,
    ValidationError,
    field_validator,
    model_validator,
)
from pydantic_core import PydanticCustomError

from rotalign import units as u
from rotalign._errors import ConfigError
from rotalign.sensor_values import PRESETS, preset_table, read_table, triad_si

__all__ = [
    "PRESETS",
    "AccelSpec",
    "GyroSpec",
    "Misalignment",
    "Mounting",
    "ScheduleSpec",
    "SchemeSpec",
    "SensorSpec",
    "StepSpec",
    "load_schedule",
    "load_sensor",
    "read_table",
    "validate",
]

_ERR = "rotalign"

Vec3 = tuple[float, float, float]
ZERO3: Vec3 = (0.0, 0.0, 0.0)


def _show(v: object) -> str:
    """Render a rejected value for a message (strings quoted, long values cut)."""
    text = f"'{v}'" if isinstance(v, str) else repr(v)
    return text if len(text) <= 40 else text[:37] + "..."


def _number(v: object, expected: str, ok: typing.Callable[[float], bool]) -> float:
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise PydanticCustomError(
            _ERR, "expected {expected}, got {got}", {"expected": expected, "got": _show(v)}
        )
    x = float(v)
    if not (math.isfinite(x) and ok(x)):
        raise PydanticCustomError(
            _ERR, "expected {expected}, got {got}", {"expected": expected, "got": _show(v)}
        )
    return x


def _scalar(expected: str, ok: typing.Callable[[float], bool]) -> PlainValidator:
    return PlainValidator(lambda v: _number(v, expected, ok))


def _triple(expected: str, ok: typing.Callable[[float], bool]) -> PlainValidator:
    def check(v: object) -> Vec3:
        if isinstance(v, (list, tuple)):
            if len(v) != 3:
                raise PydanticCustomError(
                    _ERR,
                    "expected {expected} or a list of 3, got {n} values",
                    {"expected": expected, "n": len(v)},
                )
            x, y, z = (_number(e, expected, ok) for e in v)
            return (x, y, z)
        x = _number(v, expected, ok)
        return (x, x, x)

    return PlainValidator(check)


def _any(_: float) -> bool:
    return True


def _ge0(x: float) -> bool:
    return x >= 0.0


def _gt0(x: float) -> bool:
    return x > 0.0


Finite = Annotated[float, _scalar("a number", _any)]
NonNeg = Annotated[float, _scalar("a number >= 0", _ge0)]
Positive = Annotated[float, _scalar("a number > 0", _gt0)]
_as_list = PlainSerializer(list, return_type=list[float])
Finite3 = Annotated[Vec3, _triple("a number", _any), _as_list]
NonNeg3 = Annotated[Vec3, _triple("a number >= 0", _ge0), _as_list]


class _Model(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


def _asymmetry(model: BaseModel) -> Vec3:
    """k_a in ppm from either spelling: asymmetry_ppm, or asymmetry_datasheet_ppm / 2."""
    a = model.asymmetry_ppm  # type: ignore[attr-defined]
    d = model.asymmetry_datasheet_ppm  # type: ignore[attr-defined]
    if a is not None:
        return typing.cast(Vec3, a)
    if d is not None:
        return (d[0] / 2.0, d[1] / 2.0, d[2] / 2.0)
    return ZERO3


def _one_asymmetry(model: BaseModel) -> BaseModel:
    if model.asymmetry_ppm is not None and model.asymmetry_datasheet_ppm is not None:  # type: ignore[attr-defined]
        raise PydanticCustomError(
            _ERR,
            "expected asymmetry_ppm (k_a) or asymmetry_datasheet_ppm ((K+ - K-)/K = 2 k_a), "
            "not both",
        )
    return model


class Misalignment(_Model):
    """Non-orthogonality of a triad, arcsec: ``ij`` is axis-i's sensitivity to input about j.

    A single number sets all six.
    """

    xy: Finite = 0.0
    xz: Finite = 0.0
    yx: Finite = 0.0
    yz: Finite = 0.0
    zx: Finite = 0.0
    zy: Finite = 0.0

    def to_core(self) -> dict[str, float]:
        """Return the six angles in rad."""
        return {k: getattr(self, k) * u.ARCSEC for k in ("xy", "xz", "yx", "yz", "zx", "zy")}


def _six(v: object) -> object:
    if isinstance(v, (int, float)) and not isinstance(v, bool):
        return {k: v for k in ("xy", "xz", "yx", "yz", "zx", "zy")}
    return v


class GyroRamp(_Model):
    """Bias ramp from 0 to ``delta_dph`` (deg/h) over ``duration_s`` (s), then held."""

    delta_dph: Finite3
    duration_s: Positive


class GyroWarmup(_Model):
    """Warm-up ``delta_dph`` (deg/h) times exp(-t / ``tau_s``)."""

    delta_dph: Finite3
    tau_s: Positive


class GyroMarkov(_Model):
    """First-order Gauss-Markov bias: stationary ``sigma_dph`` (deg/h), time constant ``tau_s``."""

    sigma_dph: NonNeg3
    tau_s: Positive


class AccelRamp(_Model):
    """Bias ramp from 0 to ``delta_ug`` (micro-g) over ``duration_s`` (s), then held."""

    delta_ug: Finite3
    duration_s: Positive


class AccelWarmup(_Model):
    """Warm-up ``delta_ug`` (micro-g) times exp(-t / ``tau_s``)."""

    delta_ug: Finite3
    tau_s: Positive


class AccelMarkov(_Model):
    """First-order Gauss-Markov bias: stationary ``sigma_ug`` (micro-g), time constant ``tau_s``."""

    sigma_ug: NonNeg3
    tau_s: Positive


class GyroSpec(_Model):
    """Gyro triad errors in datasheet units (every term off when absent).

    Scale-factor asymmetry: ``asymmetry_ppm`` is the model coefficient k_a of
    omega_out = (1 + k + k_a sign(omega)) omega; ``asymmetry_datasheet_ppm`` is (K+ - K-)/K =
    2 k_a. Give one or the other.
    """

    bias_dph: Finite3 = ZERO3
    drift_linear_dph_per_s: Finite3 = ZERO3
    drift_quadratic_dph_per_s2: Finite3 = ZERO3
    ramp: GyroRamp | None = None
    warmup: GyroWarmup | None = None
    markov: GyroMarkov | None = None
    rrw_dph_per_sqrt_h: NonNeg3 = ZERO3
    arw_dpsh: NonNeg3 = ZERO3
    scale_factor_ppm: Finite3 = ZERO3
    asymmetry_ppm: Finite3 | None = None
    asymmetry_datasheet_ppm: Finite3 | None = None
    misalignment_arcsec: Misalignment = Misalignment()
    quantization_arcsec: NonNeg = 0.0

    broadcast_misalignment = field_validator("misalignment_arcsec", mode="before")(_six)
    one_asymmetry = model_validator(mode="after")(_one_asymmetry)

    @property
    def k_a_ppm(self) -> Vec3:
        """Asymmetry model coefficient k_a, ppm."""
        return _asymmetry(self)

    def to_core(self) -> dict[str, Any]:
        """Return the SI dict of the core's TriadErrors (rad/s, rad/sqrt(s), rad ...)."""
        return triad_si("gyro", self.model_dump())


class AccelSpec(_Model):
    """Accelerometer triad errors in datasheet units (every term off when absent)."""

    bias_ug: Finite3 = ZERO3
    drift_linear_ug_per_s: Finite3 = ZERO3
    drift_quadratic_ug_per_s2: Finite3 = ZERO3
    ramp: AccelRamp | None = None
    warmup: AccelWarmup | None = None
    markov: AccelMarkov | None = None
    random_walk_ug_per_sqrt_h: NonNeg3 = ZERO3
    vrw_ug_per_sqrt_hz: NonNeg3 = ZERO3
    scale_factor_ppm: Finite3 = ZERO3
    asymmetry_ppm: Finite3 | None = None
    asymmetry_datasheet_ppm: Finite3 | None = None
    misalignment_arcsec: Misalignment = Misalignment()
    quantization_mps: NonNeg = 0.0

    broadcast_misalignment = field_validator("misalignment_arcsec", mode="before")(_six)
    one_asymmetry = model_validator(mode="after")(_one_asymmetry)

    @property
    def k_a_ppm(self) -> Vec3:
        """Asymmetry model coefficient k_a, ppm."""
        return _asymmetry(self)

    def to_core(self) -> dict[str, Any]:
        """Return the SI dict of the core's TriadErrors (m/s^2, m/s/sqrt(s), m/s ...)."""
        return triad_si("accel", self.model_dump())


class Mounting(_Model):
    """Where the accelerometer triad sits.

    ``lever_arm_m`` is its offset from the rotation axis point, m, in the IMU frame (x right,
    y front, z up).
    """

    lever_arm_m: Finite3 = ZERO3


class SensorSpec(_Model):
    """A full sensor error set: gyro and accelerometer triads plus the mounting."""

    description: StrictStr = ""
    gyro: GyroSpec = GyroSpec()
    accel: AccelSpec = AccelSpec()
    mounting: Mounting = Mounting()

    def to_core(self) -> dict[str, Any]:
        """Return ``{"gyro": ..., "accel": ...}`` in SI, the binding's sensor dict."""
        return {"gyro": self.gyro.to_core(), "accel": self.accel.to_core()}


def _paper_accel(inertia: float | None, torque: float | None) -> float:
    return (torque or u.PAPER_TORQUE_NM) / (inertia or u.PAPER_INERTIA_KGM2)


def _drive_check(model: BaseModel) -> BaseModel:
    if model.accel_dps2 is not None and (  # type: ignore[attr-defined]
        model.inertia_kgm2 is not None or model.torque_nm is not None  # type: ignore[attr-defined]
    ):
        raise PydanticCustomError(_ERR, "expected accel_dps2 or inertia_kgm2 + torque_nm, not both")
    return model


def _drive_accel(model: Any) -> float:
    """Acceleration limit, rad/s^2: accel_dps2, else torque/inertia (the paper's by default)."""
    if model.accel_dps2 is not None:
        return float(model.accel_dps2 * u.DEG_PER_S2)
    return _paper_accel(model.inertia_kgm2, model.torque_nm)


def _sense(v: object) -> float:
    if v in ("ccw", "+1", 1) and not isinstance(v, bool):
        return 1.0
    if v in ("cw", "-1", -1) and not isinstance(v, bool):
        return -1.0
    raise PydanticCustomError(
        _ERR, "expected 'ccw' (or +1) or 'cw' (or -1), got {got}", {"got": _show(v)}
    )


def _positions(v: object) -> int:
    if isinstance(v, bool) or not isinstance(v, int) or v < 2:
        raise PydanticCustomError(_ERR, "expected an integer >= 2, got {got}", {"got": _show(v)})
    return v


class SchemeSpec(_Model):
    """A rotation scheme: a built-in name/alias, or the path of a schedule file.

    Unset values take the paper's: 18 deg/s, 1 s dwell, acceleration from the paper's inertia
    1.4043 kg m^2 and torque 1.4 N m (0.99693 rad/s^2). For two-position, ``index_time_s`` (or
    ``dwell_s``) is the time at the first azimuth; unset, it centres the move in the window.
    For a schedule file, the rate and drive values given here override the file's.
    """

    name: StrictStr = "improved"
    rate_dps: Positive | None = None
    dwell_s: NonNeg | None = None
    accel_dps2: Positive | None = None
    inertia_kgm2: Positive | None = None
    torque_nm: Positive | None = None
    theta0_deg: Finite | None = None
    sense: Annotated[float, PlainValidator(_sense)] = 1.0
    second_azimuth_deg: Finite = 180.0
    positions: Annotated[int, PlainValidator(_positions)] = 4
    index_time_s: NonNeg | None = None

    one_drive = model_validator(mode="after")(_drive_check)

    @model_validator(mode="after")
    def _index_time(self) -> SchemeSpec:
        if self.index_time_s is not None and self.dwell_s is not None:
            raise PydanticCustomError(
                _ERR, "expected index_time_s or dwell_s for the first dwell, not both"
            )
        return self

    @property
    def is_schedule_file(self) -> bool:
        """Whether ``name`` names a schedule file rather than a built-in scheme."""
        p = Path(self.name)
        return p.suffix.lower() in (".toml", ".json") or p.exists() or len(p.parts) > 1

    @property
    def accel_radps2(self) -> float:
        """Acceleration limit of the drive, rad/s^2."""
        return _drive_accel(self)

    def to_dict(self) -> dict[str, Any]:
        """Return the values that are set, for metadata and JSON output."""
        return self.model_dump(exclude_none=True)


#: The scheme parameters a user sets (``SchemeSpec`` fields besides the name): the command
#: line's scheme options and a sweep's scheme axes are these.
SCHEME_OPTIONS: tuple[str, ...] = tuple(f for f in SchemeSpec.model_fields if f != "name")


class StepSpec(_Model):
    """One schedule step: ``{move_deg, rate_dps?}`` or ``{dwell_s}``.

    ``move_deg`` is signed (+ counter-clockwise seen from above); ``rate_dps`` overrides the
    schedule's cruise rate for that move.
    """

    move_deg: Finite | None = None
    rate_dps: Positive | None = None
    dwell_s: NonNeg | None = None

    @model_validator(mode="after")
    def _exactly_one(self) -> StepSpec:
        if (self.move_deg is None) == (self.dwell_s is None):
            raise PydanticCustomError(_ERR, "expected exactly one of move_deg or dwell_s")
        if self.rate_dps is not None and self.move_deg is None:
            raise PydanticCustomError(_ERR, "expected rate_dps only on a move (with move_deg)")
        return self


class ScheduleSpec(_Model):
    """A custom schedule file: moves and dwells, repeated for ever when ``repeat`` is true.

    A repeated schedule must close: its net angle must be a multiple of 360 deg.
    """

    name: StrictStr = "custom"
    description: StrictStr = ""
    rate_dps: Positive = 18.0
    accel_dps2: Positive | None = None
    inertia_kgm2: Positive | None = None
    torque_nm: Positive | None = None
    start_deg: Finite = 0.0
    repeat: StrictBool = True
    steps: list[StepSpec]

    one_drive = model_validator(mode="after")(_drive_check)

    @model_validator(mode="after")
    def _closes(self) -> ScheduleSpec:
        if not self.steps:
            raise PydanticCustomError(_ERR, "steps: expected at least one step")
        if self.repeat:
            net = sum(s.move_deg or 0.0 for s in self.steps)
            turns = net / 360.0
            if abs(turns - round(turns)) * 360.0 > 1e-9:
                raise PydanticCustomError(
                    _ERR,
                    "steps: the repeated schedule does not close (net {net} deg, expected a "
                    "multiple of 360)",
                    {"net": f"{net:g}"},
                )
        return self

    @property
    def accel_radps2(self) -> float:
        """Acceleration limit of the drive, rad/s^2."""
        return _drive_accel(self)


M = TypeVar("M", bound=BaseModel)


def _path(loc: tuple[int | str, ...]) -> str:
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += ("." if out else "") + str(part)
    return out


def _unwrap_model(annotation: Any) -> type[BaseModel] | None:
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return annotation
    for arg in typing.get_args(annotation):
        m = _unwrap_model(arg)
        if m is not None:
            return m
    return None


def _fields_at(model: type[BaseModel], loc: tuple[int | str, ...]) -> list[str]:
    current: type[BaseModel] | None = model
    for part in loc:
        if current is None:
            return []
        if isinstance(part, int):
            continue
        field = current.model_fields.get(part)
        current = _unwrap_model(field.annotation) if field else None
    return list(current.model_fields) if current else []


def _one_line(err: ValidationError, model: type[BaseModel], options: bool) -> str:
    e = err.errors(include_url=False)[0]
    loc = tuple(e["loc"])
    kind = e["type"]
    if options:
        where = "--" + "-".join(str(p) for p in loc).replace("_", "-") if loc else ""
    else:
        where = _path(loc)
    if kind == "extra_forbidden":
        what = "unknown field (accepted: " + ", ".join(_fields_at(model, loc[:-1])) + ")"
        if options:
            what = "unknown option"
    elif kind == "missing":
        what = "missing (required)"
    elif kind == _ERR:
        what = e["msg"]
    elif kind in ("model_type", "model_attributes_type", "dict_type"):
        what = f"expected a table of fields, got {_show(e.get('input'))}"
    elif kind in ("list_type", "tuple_type"):
        what = f"expected a list, got {_show(e.get('input'))}"
    elif kind in ("string_type", "bool_type"):
        what = (
            f"expected {'text' if kind == 'string_type' else 'true or false'}, got "
            f"{_show(e.get('input'))}"
        )
    else:
        what = e["msg"][:1].lower() + e["msg"][1:]
    return f"{where}: {what}" if where else what


def validate(model: type[M], data: object, source: str, *, options: bool = False) -> M:
    """Build ``model`` from ``data``, raising one ``ConfigError`` line on failure.

    Parameters
    ----------
    model : type
        The pydantic model class.
    data : object
        A mapping (file contents or option values).
    source : str
        What to name in the message: a file name, or ``""`` for command-line options.
    options : bool
        Name fields as command-line options (``--rate-dps``) instead of field paths.

    Returns
    -------
    model
        The validated, frozen model.
    """
    try:
        return model.model_validate(data)
    except ValidationError as err:
        line = _one_line(err, model, options)
        raise ConfigError(f"{source}: {line}" if source else line) from None


def load_sensor(spec: SensorSpec | str | Path) -> SensorSpec:
    """Return a sensor spec from a spec, a preset name or a TOML/JSON file.

    Parameters
    ----------
    spec : SensorSpec or str or pathlib.Path
        A spec (returned as is), ``"ideal"``, ``"paper"``, or a file path.

    Returns
    -------
    SensorSpec
        The validated spec.
    """
    if isinstance(spec, SensorSpec):
        return spec
    if isinstance(spec, str) and spec in PRESETS:
        return validate(SensorSpec, preset_table(spec), f"preset {spec}")
    path = Path(spec)
    if not path.exists():
        raise ConfigError(f"{spec}: no such sensor file or preset (presets: {', '.join(PRESETS)})")
    return validate(SensorSpec, read_table(path), str(spec))


def load_schedule(path: str | Path) -> ScheduleSpec:
    """Read a custom schedule file (TOML or JSON).

    Parameters
    ----------
    path : str or pathlib.Path
        The file.

    Returns
    -------
    ScheduleSpec
        The validated schedule.
    """
    return validate(ScheduleSpec, read_table(Path(path)), str(path))
