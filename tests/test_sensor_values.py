"""The pydantic-free sensor reader (``rotalign.sensor_values``) against ``rotalign.config``.

The fast path may refuse a valid table (config then validates it), but a table it accepts must
give exactly the model's values, and one config rejects it must refuse: otherwise the command
would align with values the documented validation would have refused.
"""

from __future__ import annotations

import copy
import math
import random
from typing import Any

import pytest
from pydantic import BaseModel, ValidationError

from rotalign import sensor_values as sv
from rotalign.align import Tuning
from rotalign.config import PRESETS, AccelSpec, GyroSpec, Mounting, SensorSpec, load_sensor
from rotalign.units import ARCSEC, DEG_PER_HOUR, MICRO_G


def _fields(table: list[Any]) -> list[str]:
    return [f[0] for f in table]


def _sub(table: list[Any], name: str) -> list[Any]:
    return next(f[1] for f in table if f[0] == name)


@pytest.mark.parametrize(("kind", "model"), [("gyro", GyroSpec), ("accel", AccelSpec)])
def test_tables_name_every_model_field_in_order(kind: str, model: type[BaseModel]) -> None:
    # A field added to a model but not here would be refused by the fast path (still correct,
    # through config) for every file that uses it; the order is the model's dump order.
    table = sv._TRIADS[kind]
    assert _fields(table) == list(model.model_fields)
    for name in ("ramp", "warmup", "markov"):
        sub = model.model_fields[name].annotation
        inner = next(a for a in getattr(sub, "__args__", ()) if a is not type(None))
        assert _fields(_sub(table, name)) == list(inner.model_fields)
    assert list(Mounting.model_fields) == ["lever_arm_m"]
    assert list(SensorSpec.model_fields) == ["description", "gyro", "accel", "mounting"]


@pytest.mark.parametrize("name", PRESETS)
def test_presets_are_plain_and_equal_the_models(name: str) -> None:
    assert sv.sensor_values(name) == load_sensor(name).model_dump()


def _variants(base: dict[str, Any], rng: random.Random, n: int) -> list[dict[str, Any]]:
    """Tables altered one or two fields at a time: valid and invalid values alike."""
    values: list[Any] = [
        0,
        2,
        -1.5,
        3.25,
        0.0,
        True,
        "1",
        None,
        math.nan,
        math.inf,
        [1.0, 2.0],
        [1.0, 2.0, 3.0],
        (0.0, -1.0, 4),
        [1.0, "x", 3.0],
        {"xz": 3.0},
        {"xz": 3.0, "bad": 1.0},
        {"delta_dph": 0.1, "duration_s": 10.0},
        {"delta_dph": 0.1},
        {"delta_ug": [1, 2, 3], "tau_s": 5.0},
        {"sigma_dph": 0.01, "tau_s": 0.0},
        {"sigma_ug": 1.0, "tau_s": 30.0},
        {},
    ]
    out = []
    for _ in range(n):
        d = copy.deepcopy(base)
        for _ in range(rng.choice((1, 2))):
            where = rng.choice(("gyro", "accel", "mounting", "top"))
            if where == "top":
                d[rng.choice(("description", "unknown_field", "gyro"))] = rng.choice(values)
                continue
            table = d.setdefault(where, {})
            if not isinstance(table, dict):
                continue
            if where == "mounting":
                names = ["lever_arm_m", "lever_arm"]
            else:
                names = _fields(sv._TRIADS[where]) + ["bias", "typo_ppm"]
            table[rng.choice(names)] = rng.choice(values)
        out.append(d)
    return out


def _has_null(data: object) -> bool:
    if isinstance(data, dict):
        return any(v is None or _has_null(v) for v in data.values())
    return False


def test_fast_path_agrees_with_the_models_or_refuses() -> None:
    rng = random.Random(17)
    accepted = refused = 0
    for name in PRESETS:
        for data in _variants(sv.preset_table(name), rng, 300):
            fast = sv.table_values(data)
            try:
                model: dict[str, Any] | None = SensorSpec.model_validate(data).model_dump()
            except ValidationError:
                model = None
            if fast is None:
                refused += 1
                # It refuses a valid table only for an explicit null (JSON's; TOML has none),
                # which config accepts as "absent".
                assert model is None or _has_null(data), data
            else:
                accepted += 1
                assert fast == model, data
    # Both sides exercised: most alterations are invalid, but dozens are valid.
    assert accepted > 50 and refused > 500


def test_triad_si_closed_forms() -> None:
    # 1 deg/h is pi/180/3600 rad/s; a datasheet asymmetry of 10 ppm is k_a = 5 ppm; the six
    # misalignment angles broadcast from one number, in rad.
    g = sv.triad_values("gyro", {"bias_dph": 1.0, "asymmetry_datasheet_ppm": 10.0})
    assert g is not None
    si = sv.triad_si("gyro", g)
    assert si["bias"] == [math.pi / 180.0 / 3600.0] * 3
    assert si["bias"][0] == pytest.approx(DEG_PER_HOUR, rel=1e-15)
    assert si["asymmetry"] == pytest.approx([5e-6] * 3, rel=1e-15)
    a = sv.triad_values("accel", {"bias_ug": [10.0, 0.0, 0.0], "misalignment_arcsec": 2.0})
    assert a is not None
    si = sv.triad_si("accel", a)
    assert si["bias"] == pytest.approx([10.0 * MICRO_G, 0.0, 0.0], rel=1e-15)
    assert set(si["misalignment"].values()) == {2.0 * ARCSEC}
    assert "ramp" not in si and "markov" not in si


def test_tuning_from_a_spec_equals_from_its_file(tmp_path: Any) -> None:
    # The same sensor through the model (a SensorSpec) and through the fast path (its file).
    path = tmp_path / "s.toml"
    path.write_text(
        "[gyro]\nbias_dph = 0.01\narw_dpsh = [0.002, 0.002, 0.003]\n"
        "markov = { sigma_dph = 0.004, tau_s = 300.0 }\n"
        "[accel]\nbias_ug = 20\nscale_factor_ppm = [0, 0, 40]\n",
        encoding="utf-8",
    )
    assert sv.sensor_values(path) is not None
    from_file = Tuning.from_sensor(path, name="s")
    from_model = Tuning.from_sensor(load_sensor(path), name="s")
    assert from_file == from_model


def test_not_plain_files_give_configs_message(tmp_path: Any) -> None:
    path = tmp_path / "bad.toml"
    path.write_text("[gyro]\narw_dpsh = -1\n", encoding="utf-8")
    assert sv.sensor_values(path) is None
    with pytest.raises(Exception, match=r"bad.toml: gyro.arw_dpsh: expected a number >= 0"):
        Tuning.from_sensor(path)
