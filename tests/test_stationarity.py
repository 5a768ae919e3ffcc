"""Issue #14 Build 4: the bias-stationarity check (``bias_not_stationary``) and its advice.

A still IMU's heading is bias-limited: a constant east gyro bias b turns it by b/(Omega cos L)
in any window. The check aligns the log's two halves apart with the biases known at the log's
start (``checks::bias_stationarity``): each half's heading carries the same bias and a sigma of
its own noise only, so under a constant bias the difference d has sigma_d^2 = sigma_1^2 +
sigma_2^2 (disjoint data) and a warm-up shows as d beyond 3.5 sigma_d.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from conftest import Run
from rotalign.align import align
from rotalign.config import GyroWarmup, SensorSpec, load_sensor
from rotalign.io import write_log
from rotalign.sim import simulate

LAT = 45.0
#: The issue's case: an unmodelled gyro warm-up of 0.2 deg/h on every axis, decaying in 300 s.
WARMUP_DPH, TAU_S = 0.2, 300.0


def _rlg_with_warmup() -> SensorSpec:
    rlg = load_sensor("rlg")
    warm = GyroWarmup(delta_dph=(WARMUP_DPH,) * 3, tau_s=TAU_S)
    return rlg.model_copy(update={"gyro": rlg.gyro.model_copy(update={"warmup": warm})})


def _error_z(d: dict[str, Any], truth: dict[str, Any]) -> float:
    err = d["imu"]["heading_deg"] - truth["imu_end"]["heading_deg"]
    return float(((err + 180.0) % 360.0 - 180.0) * 3600.0 / d["imu"]["heading_sigma_arcsec"])


def test_clean_static_halves_agree_within_their_sigma() -> None:
    # Clean static RLG logs, matched tuning: the reported z = d/sigma_d is N(0, 1) if sigma_d
    # is the noise-only sigma the derivation says. 40 logs: sum z^2 ~ chi2(40), whose 99 %
    # band is [20.7, 66.8]. Too small would mean a sigma that is not noise-only (no power),
    # too large a check that cries wolf. Nothing warns (3.5 sigma: one in 2,100 per log).
    zs = []
    for seed in range(40):
        log = simulate("static", lat_deg=LAT, duration_s=480.0, sensor="rlg", seed=500 + seed)
        r = align(log, lat_deg=LAT, height_m=50.0, tuning="rlg")
        assert "bias_not_stationary" not in [w.code for w in r.warnings], r.warnings
        zs.append(r.diagnostics["stationarity_z"])
    chi2 = float(np.sum(np.square(zs)))
    assert 20.7 <= chi2 <= 66.8, chi2


def test_turning_logs_are_not_split() -> None:
    # A turning IMU estimates its x/y biases (its heading is not bias-limited): the halves'
    # headings do not share the bias's effect, so the test does not apply and does not run.
    log = simulate("improved", lat_deg=LAT, duration_s=480.0, sensor="rlg", seed=7)
    r = align(log, lat_deg=LAT, height_m=50.0, tuning="rlg")
    assert "stationarity_z" not in r.diagnostics


def _run(cli: Callable[..., Run], log: Path, out: Path, *extra: str) -> dict[str, Any]:
    r = cli("align", log, "--lat-deg", f"{LAT:g}", *extra, "--json", out)
    assert r.rc == 0, r.err
    return dict(json.loads(out.read_text()))


@pytest.fixture(scope="module")
def warm_log(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, dict[str, Any]]:
    log = simulate(
        "static", lat_deg=LAT, duration_s=1800.0, sensor=_rlg_with_warmup(), seed=31, rate_hz=50.0
    )
    path = tmp_path_factory.mktemp("warm") / "warm.csv"
    write_log(path, log)
    return path, log.meta["truth"]


def test_an_unmodelled_warm_up_is_named(
    cli: Callable[..., Run], tmp_path: Path, warm_log: tuple[Path, dict[str, Any]]
) -> None:
    # The warm-up's mean east bias is 0.2 deg/h * 300/900 * (1 - e^-3) = 0.063 deg/h in the
    # first half against 0.003 deg/h in the second: a heading difference of 0.06/(15.04 cos 45)
    # rad = 1,180" against sigma_d of about 170" (7 sigma). The whole log's heading is off by
    # the mean east bias over the log (~0.033 deg/h, ~650"): beyond 3 sigma of the 130" the
    # tuning claims; before the check it was printed without a warning.
    path, truth = warm_log
    d = _run(cli, path, tmp_path / "a.json", "--sensor", "rlg")
    codes = [w["code"] for w in d["warnings"]]
    assert abs(_error_z(d, truth)) > 3.0
    assert "bias_not_stationary" in codes, codes
    # One cause, one warning: the odd biases the filter ends with are its symptom.
    assert "bias_outside_prior" not in codes, codes
    w = next(w for w in d["warnings"] if w["code"] == "bias_not_stationary")
    assert "gyro.warmup" in w["message"] and "--start-s" in w["message"]
    # The bias change it reports (first half less second) is the warm-up's east difference,
    # +0.06 deg/h, within 3.5 of its sigma (sigma_d * Omega cos L ~ 0.009 deg/h).
    sigma_b = w["sigma_rad"] * 7.292115e-5 * np.cos(np.radians(LAT)) / np.radians(1 / 3600)
    expected = WARMUP_DPH * TAU_S / 900.0 * ((1 - np.exp(-3.0)) - np.exp(-3.0) * (1 - np.exp(-3.0)))
    got = w["east_gyro_bias_change_radps"] / np.radians(1 / 3600)
    assert abs(got - expected) <= 3.5 * sigma_b, (got, expected, sigma_b)


def test_the_warm_up_advice_works(
    cli: Callable[..., Run], tmp_path: Path, warm_log: tuple[Path, dict[str, Any]]
) -> None:
    # Followed: (1) the sensor's warm-up given to the tuning (the rlg preset plus its
    # gyro.warmup, as a datasheet would state it): carried as a considered term, the sigma
    # covers it; (2) the start dropped with --start-s at the halves' boundary (900 s = 3 tau:
    # 5 % of the warm-up left). Each run is quiet and right within 5 sigma.
    path, truth = warm_log
    sensor = tmp_path / "rlg_warm.toml"
    sensor.write_text(_toml_with_warmup(), encoding="utf-8")
    for extra in (("--sensor", str(sensor)), ("--sensor", "rlg", "--start-s", "900")):
        d = _run(cli, path, tmp_path / "b.json", *extra)
        assert d["warnings"] == [], (extra, d["warnings"])
        assert abs(_error_z(d, truth)) <= 5.0, (extra, _error_z(d, truth))


def _toml_with_warmup() -> str:
    """The rlg preset's file with the warm-up term added to its gyro table."""
    from importlib.resources import files

    text = files("rotalign").joinpath("data/sensors/rlg.toml").read_text(encoding="utf-8")
    return text.replace(
        "[accel]", f"[gyro.warmup]\ndelta_dph = {WARMUP_DPH}\ntau_s = {TAU_S}\n\n[accel]", 1
    )


def test_a_considered_drift_is_shared_by_the_halves() -> None:
    # The default tuning considers a 0.005 deg/h gyro ramp over the first 200 s. Its amplitude
    # is one for both halves, so only the difference of its means over the halves enters d
    # (at 1,800 s: 0.005 x 0.11 deg/h, 11"); as each half's own sigma it counted twice what
    # cancels (sigma_d 138" on a still paper FOG log, against 57" of noise). A 0.05 deg/h
    # warm-up (tau 300 s) the tuning does not model changes the east bias between the halves by
    # 0.05 x 0.30 deg/h: d about 290" (5 sigma_d), caught; the clean log stays quiet.
    paper = load_sensor("paper")
    warm = GyroWarmup(delta_dph=(0.05,) * 3, tau_s=TAU_S)
    warmed = paper.model_copy(update={"gyro": paper.gyro.model_copy(update={"warmup": warm})})
    for sensor, caught in ((paper, False), (warmed, True)):
        log = simulate(
            "static", lat_deg=LAT, rate_hz=50.0, duration_s=1800.0, sensor=sensor, seed=8
        )
        r = align(log, lat_deg=LAT)
        d = r.diagnostics
        sigma_d = d["stationarity_heading_difference_sigma_rad"] * 206264.8
        assert sigma_d < 80.0, sigma_d
        codes = [w.code for w in r.warnings]
        assert ("bias_not_stationary" in codes) == caught, (codes, d["stationarity_z"])
