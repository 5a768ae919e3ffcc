"""Sensor and scheme specs: unit conversions against docs/theory.md numbers, presets, spellings."""

from __future__ import annotations

import math

import pytest

from rotalign import ConfigError, SensorSpec, load_sensor, units
from rotalign.config import GyroSpec, SchemeSpec, validate

DPH = math.pi / 180 / 3600  # 1 deg/h in rad/s, written out


def test_paper_preset_in_code_frame() -> None:
    core = load_sensor("paper").to_core()
    g, a = core["gyro"], core["accel"]
    assert g["bias"] == pytest.approx([0.02 * DPH] * 3, rel=1e-15)
    # Paper (x front, y up, z right) SF (1, 1.5, 2)e-5 -> code (x right, y front, z up).
    assert g["scale_factor"] == pytest.approx([2e-5, 1e-5, 1.5e-5], rel=1e-15)
    # The rotation-axis (code z = paper y) asymmetry is the paper's 7e-6 (docs/theory.md §4).
    assert g["asymmetry"] == pytest.approx([1e-5, 5e-6, 7e-6], rel=1e-15)
    # docs/theory.md §0: 0.001 deg/sqrt(h) = 2.909e-7 rad/sqrt(s); 10 ug/sqrt(Hz) = 9.8e-5.
    assert g["white"] == pytest.approx([2.909e-7] * 3, abs=5e-11)
    assert a["white"] == pytest.approx([9.8e-5] * 3, abs=1e-6)
    assert a["bias"] == pytest.approx([50e-6 * 9.80665] * 3, rel=1e-15)
    assert g["ramp"] == {"delta": pytest.approx([0.005 * DPH] * 3), "duration": 200.0}
    assert list(g["misalignment"].values()) == pytest.approx([10 * math.pi / 180 / 3600] * 6)


def test_ideal_preset_is_all_zero() -> None:
    core = load_sensor("ideal").to_core()
    for triad in core.values():
        for k, v in triad.items():
            flat = list(v.values()) if isinstance(v, dict) else v
            assert all(x == 0 for x in (flat if isinstance(flat, list) else [flat])), k


def test_asymmetry_spellings() -> None:
    # Datasheet (K+ - K-)/K = 2 k_a: 14 ppm on the datasheet is k_a = 7 ppm.
    assert GyroSpec(asymmetry_datasheet_ppm=14).k_a_ppm == (7.0, 7.0, 7.0)
    assert GyroSpec(asymmetry_ppm=[1, 2, 3]).k_a_ppm == (1.0, 2.0, 3.0)
    with pytest.raises(ConfigError, match="not both"):
        validate(GyroSpec, {"asymmetry_ppm": 7, "asymmetry_datasheet_ppm": 14}, "s.toml")


def test_scalars_broadcast_and_lists_stay() -> None:
    s = validate(
        SensorSpec,
        {
            "gyro": {"bias_dph": 0.01, "arw_dpsh": [1e-3, 2e-3, 3e-3]},
            "accel": {"misalignment_arcsec": 5},
        },
        "x",
    )
    assert s.gyro.bias_dph == (0.01, 0.01, 0.01)
    assert s.gyro.arw_dpsh == (1e-3, 2e-3, 3e-3)
    assert s.accel.misalignment_arcsec.zy == 5.0


def test_units_are_the_cores() -> None:
    assert units.DEG_PER_HOUR == pytest.approx(DPH, rel=1e-15)
    assert units.MICRO_G == pytest.approx(9.80665e-6, rel=1e-15)
    assert float(units.radps_to_dph(units.dph_to_radps(0.02))) == pytest.approx(0.02, rel=1e-15)
    assert float(units.rad_to_arcsec(units.ARCSEC)) == pytest.approx(1.0, rel=1e-15)
    assert float(units.mps2_to_ug(units.ug_to_mps2(50))) == pytest.approx(50.0, rel=1e-15)


def test_spec_is_frozen_and_strict() -> None:
    s = SchemeSpec()
    with pytest.raises(Exception, match="frozen"):
        s.rate_dps = 3.0  # type: ignore[misc]
    with pytest.raises(ConfigError, match=r"^rate_dps: expected a number > 0, got '18'$"):
        validate(SchemeSpec, {"rate_dps": "18"}, "")
    with pytest.raises(ConfigError, match=r"^--positions: expected an integer >= 2, got 1$"):
        validate(SchemeSpec, {"positions": 1}, "", options=True)
