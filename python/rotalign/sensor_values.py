"""A sensor file's values as plain dicts, read without pydantic (the command's fast path).

Importing pydantic and building ``rotalign.config``'s models costs about 0.1 s of CPU, more
than the alignment of a 480 s log. The align path needs only the values of a sensor file, so
it reads them here: a table that is plainly valid (every field known, every number finite and
in range, triples of three) gives the dict ``SensorSpec.model_validate(data).model_dump()``
would give; anything else gives ``None``, and the caller validates with ``rotalign.config``,
whose one-line error names the file, field and expectation. The fields below are the models'
(``tests/test_sensor_values.py`` compares both on the presets and on altered tables, and fails
when a model gains a field this table lacks).

API
---
read_table(path)
    A TOML or JSON file's top-level table (``ConfigError`` naming the file).
table_values(data)
    The full value dict of a sensor table already read, or None.
sensor_values(spec)
    The full value dict of a preset name or a sensor file, or None (validate with config).
triad_values(kind, data)
    The full value dict of one ``[gyro]`` or ``[accel]`` table, or None.
triad_si(kind, values)
    The core's SI dict of a triad (what ``GyroSpec.to_core`` / ``AccelSpec.to_core`` return).
k_a_ppm(values)
    The asymmetry coefficient k_a from either spelling.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path
from typing import Any

from rotalign import units as u
from rotalign._errors import ConfigError

__all__ = [
    "PRESETS",
    "k_a_ppm",
    "packaged_table",
    "preset_table",
    "read_table",
    "sensor_values",
    "table_values",
    "triad_si",
    "triad_values",
]

PRESETS: tuple[str, ...] = ("ideal", "paper", "mems", "rlg")

# Field kinds, as config's annotations: a scalar or a triple (one number or a list of three),
# each finite, >= 0 or > 0.
_FINITE, _NONNEG, _POSITIVE = "finite", "nonneg", "positive"
_OK = {_FINITE: lambda x: True, _NONNEG: lambda x: x >= 0.0, _POSITIVE: lambda x: x > 0.0}
_ZERO3 = [0.0, 0.0, 0.0]
_SIX = ("xy", "xz", "yx", "yz", "zx", "zy")


class _NotPlainError(Exception):
    """Not plainly valid: config validates it (and words the error)."""


def _number(v: object, kind: str) -> float:
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise _NotPlainError
    x = float(v)
    if not (math.isfinite(x) and _OK[kind](x)):
        raise _NotPlainError
    return x


def _triple(v: object, kind: str) -> list[float]:
    if isinstance(v, (list, tuple)):
        if len(v) != 3:
            raise _NotPlainError
        return [_number(e, kind) for e in v]
    x = _number(v, kind)
    return [x, x, x]


# A field: (name, "scalar" | "triple" | a sub-table's fields | "six", kind, default). A
# required field has the default _REQUIRED; an optional triple or sub-table defaults to None.
_REQUIRED = object()
_Field = tuple[str, Any, str, Any]


def _drift_terms(unit: str, per: str) -> list[_Field]:
    return [
        (f"bias_{unit}", "triple", _FINITE, _ZERO3),
        (f"drift_linear_{unit}_per_s", "triple", _FINITE, _ZERO3),
        (f"drift_quadratic_{unit}_per_s2", "triple", _FINITE, _ZERO3),
        ("ramp", [(f"delta_{unit}", "triple", _FINITE, _REQUIRED), *_DURATION], "", None),
        ("warmup", [(f"delta_{unit}", "triple", _FINITE, _REQUIRED), *_TAU], "", None),
        ("markov", [(f"sigma_{unit}", "triple", _NONNEG, _REQUIRED), *_TAU], "", None),
        (per, "triple", _NONNEG, _ZERO3),
    ]


_DURATION: list[_Field] = [("duration_s", "scalar", _POSITIVE, _REQUIRED)]
_TAU: list[_Field] = [("tau_s", "scalar", _POSITIVE, _REQUIRED)]
_SCALE: list[_Field] = [
    ("scale_factor_ppm", "triple", _FINITE, _ZERO3),
    ("asymmetry_ppm", "triple", _FINITE, None),
    ("asymmetry_datasheet_ppm", "triple", _FINITE, None),
    ("misalignment_arcsec", "six", _FINITE, None),
]
_TRIADS: dict[str, list[_Field]] = {
    "gyro": [
        *_drift_terms("dph", "rrw_dph_per_sqrt_h"),
        ("arw_dpsh", "triple", _NONNEG, _ZERO3),
        *_SCALE,
        ("quantization_arcsec", "scalar", _NONNEG, 0.0),
    ],
    "accel": [
        *_drift_terms("ug", "random_walk_ug_per_sqrt_h"),
        ("vrw_ug_per_sqrt_hz", "triple", _NONNEG, _ZERO3),
        *_SCALE,
        ("quantization_mps", "scalar", _NONNEG, 0.0),
    ],
}


def _copy(default: Any) -> Any:
    return list(default) if isinstance(default, list) else default


def _table(data: object, fields: list[_Field]) -> dict[str, Any]:
    if not isinstance(data, dict) or not set(data) <= {f[0] for f in fields}:
        raise _NotPlainError
    out: dict[str, Any] = {}
    for name, shape, kind, default in fields:
        v = data.get(name)
        if v is None:
            if default is _REQUIRED or name in data:
                raise _NotPlainError
            # Copies: a caller may change its dict.
            out[name] = dict.fromkeys(_SIX, 0.0) if shape == "six" else _copy(default)
        elif shape == "scalar":
            out[name] = _number(v, kind)
        elif shape == "triple":
            out[name] = _triple(v, kind)
        elif shape == "six":
            six = dict.fromkeys(_SIX, v) if not isinstance(v, dict) else v
            out[name] = _table(six, [(k, "scalar", kind, 0.0) for k in _SIX])
        else:
            out[name] = _table(v, shape)
    return out


def _triad(kind: str, data: object) -> dict[str, Any]:
    values = _table(data, _TRIADS[kind])
    if values["asymmetry_ppm"] is not None and values["asymmetry_datasheet_ppm"] is not None:
        raise _NotPlainError
    return values


def triad_values(kind: str, data: object) -> dict[str, Any] | None:
    """Return the full value dict of a ``"gyro"`` or ``"accel"`` table, or None.

    Parameters
    ----------
    kind : {"gyro", "accel"}
        Which triad.
    data : object
        The table (a mapping of datasheet-unit fields, any of them absent).

    Returns
    -------
    dict or None
        ``GyroSpec(**data).model_dump()`` (or ``AccelSpec``'s); None when the table is not
        plainly valid, for ``rotalign.config`` to validate and word the error.
    """
    try:
        return _triad(kind, data)
    except _NotPlainError:
        return None


def _sensor(data: object) -> dict[str, Any]:
    fields = {"description", "gyro", "accel", "mounting"}
    if not isinstance(data, dict) or not set(data) <= fields:
        raise _NotPlainError
    description = data.get("description", "")
    if not isinstance(description, str):
        raise _NotPlainError
    mounting = _table(data.get("mounting", {}), [("lever_arm_m", "triple", _FINITE, _ZERO3)])
    return {
        "description": description,
        "gyro": _triad("gyro", data.get("gyro", {})),
        "accel": _triad("accel", data.get("accel", {})),
        "mounting": mounting,
    }


def table_values(data: object) -> dict[str, Any] | None:
    """Return a sensor table's full value dict, or None when it is not plainly valid.

    Parameters
    ----------
    data : object
        A sensor file's top-level table (``description``, ``[gyro]``, ``[accel]``,
        ``[mounting]``).

    Returns
    -------
    dict or None
        ``SensorSpec.model_validate(data).model_dump()``, or None.
    """
    try:
        return _sensor(data)
    except _NotPlainError:
        return None


def _toml() -> Any:
    # Imported on use, as json and importlib.resources are: the default alignment reads none.
    if sys.version_info >= (3, 11):
        import tomllib

        return tomllib
    import tomli  # pragma: no cover - Python 3.10

    return tomli  # pragma: no cover


def read_table(path: Path) -> dict[str, Any]:
    """Read a TOML or JSON file into a dict, raising ``ConfigError`` naming the file.

    Parameters
    ----------
    path : pathlib.Path
        A ``.toml`` or ``.json`` file.

    Returns
    -------
    dict
        The parsed top-level table.
    """
    import json

    tomllib = _toml()
    name = str(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ConfigError(f"{name}: no such file") from None
    except (OSError, UnicodeDecodeError) as e:
        raise ConfigError(f"{name}: cannot read ({e})") from None
    suffix = path.suffix.lower()
    try:
        data = json.loads(text) if suffix == ".json" else tomllib.loads(text)
    except json.JSONDecodeError as e:
        raise ConfigError(f"{name}: invalid JSON: {e.msg} (line {e.lineno})") from None
    except tomllib.TOMLDecodeError as e:
        raise ConfigError(f"{name}: invalid TOML: {e}") from None
    if not isinstance(data, dict):
        raise ConfigError(f"{name}: expected a table of fields at the top level")
    return data


def packaged_table(folder: str, name: str) -> dict[str, Any]:
    """Return a packaged preset's table (``data/<folder>/<name>.toml``), not validated."""
    from importlib import resources

    res = resources.files("rotalign") / "data" / folder / f"{name}.toml"
    return dict(_toml().loads(res.read_text(encoding="utf-8")))


def preset_table(name: str) -> dict[str, Any]:
    """Return a packaged sensor preset's table as its TOML file gives it (not validated)."""
    return packaged_table("sensors", name)


def sensor_values(spec: str | Path) -> dict[str, Any] | None:
    """Return the full value dict of a preset or sensor file, or None.

    Parameters
    ----------
    spec : str or pathlib.Path
        ``"ideal"``, ``"paper"``, ``"mems"``, ``"rlg"`` or a TOML/JSON file.

    Returns
    -------
    dict or None
        ``load_sensor(spec).model_dump()``; None when the file is missing, unreadable or not
        plainly valid: ``rotalign.config.load_sensor`` then raises the one-line error.
    """
    if isinstance(spec, str) and spec in PRESETS:
        return table_values(preset_table(spec))
    path = Path(spec)
    try:
        return table_values(read_table(path)) if path.is_file() else None
    except ConfigError:
        return None


def k_a_ppm(values: dict[str, Any]) -> list[float]:
    """Asymmetry coefficient k_a, ppm: asymmetry_ppm, or asymmetry_datasheet_ppm / 2."""
    if values["asymmetry_ppm"] is not None:
        return list(values["asymmetry_ppm"])
    d = values["asymmetry_datasheet_ppm"]
    return [x / 2.0 for x in d] if d is not None else list(_ZERO3)


# Each triad's datasheet field names and units for the core's SI dict.
_SI_NAMES = {
    "gyro": ("dph", u.DEG_PER_HOUR, "rrw_dph_per_sqrt_h", u.DEG_PER_HOUR_PER_SQRT_HOUR),
    "accel": ("ug", u.MICRO_G, "random_walk_ug_per_sqrt_h", u.MICRO_G_PER_SQRT_HOUR),
}
_SI_WHITE = {
    "gyro": ("arw_dpsh", u.DEG_PER_SQRT_HOUR),
    "accel": ("vrw_ug_per_sqrt_hz", u.MICRO_G_PER_SQRT_HZ),
}
_SI_QUANT = {"gyro": ("quantization_arcsec", u.ARCSEC), "accel": ("quantization_mps", 1.0)}


def triad_si(kind: str, values: dict[str, Any]) -> dict[str, Any]:
    """Return the SI dict of the core's TriadErrors from a triad's full value dict.

    Parameters
    ----------
    kind : {"gyro", "accel"}
        Which triad.
    values : dict
        Its full value dict (``triad_values`` or the model's ``model_dump()``).

    Returns
    -------
    dict
        rad/s, rad/sqrt(s), rad ... (gyro) or m/s^2, m/s/sqrt(s), m/s ... (accel).
    """
    unit, k, walk, k_walk = _SI_NAMES[kind]
    white, k_white = _SI_WHITE[kind]
    quant, k_quant = _SI_QUANT[kind]

    def scaled(v: list[float], c: float) -> list[float]:
        return [x * c for x in v]

    mis = values["misalignment_arcsec"]
    d: dict[str, Any] = {
        "bias": scaled(values[f"bias_{unit}"], k),
        "drift_linear": scaled(values[f"drift_linear_{unit}_per_s"], k),
        "drift_quadratic": scaled(values[f"drift_quadratic_{unit}_per_s2"], k),
        "random_walk": scaled(values[walk], k_walk),
        "white": scaled(values[white], k_white),
        "scale_factor": scaled(values["scale_factor_ppm"], u.PPM),
        "asymmetry": scaled(k_a_ppm(values), u.PPM),
        "misalignment": {a: mis[a] * u.ARCSEC for a in _SIX},
        "quantization": values[quant] * k_quant,
    }
    ramp, warmup, markov = values["ramp"], values["warmup"], values["markov"]
    if ramp:
        d["ramp"] = {"delta": scaled(ramp[f"delta_{unit}"], k), "duration": ramp["duration_s"]}
    if warmup:
        d["warmup"] = {"delta": scaled(warmup[f"delta_{unit}"], k), "tau": warmup["tau_s"]}
    if markov:
        d["markov"] = {"sigma": scaled(markov[f"sigma_{unit}"], k), "tau": markov["tau_s"]}
    return d
