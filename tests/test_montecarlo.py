"""Monte Carlo through the Python layer: chi-square consistency, reproducibility, the CLI."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from conftest import assert_user_error, no_files_left
from rotalign.align import AlignOptions, Tuning
from rotalign.montecarlo import chi_ratio_band, monte_carlo

WHITE_ONLY = "[gyro]\narw_dpsh = 0.001\n[accel]\nvrw_ug_per_sqrt_hz = 10.0\n"


def test_chi_ratio_band_matches_tables() -> None:
    # chi-square quantiles, 50 degrees of freedom: 27.991 (0.005) and 79.490 (0.995).
    lo, hi = chi_ratio_band(50, 0.99)
    assert lo**2 * 50 == pytest.approx(27.991, abs=0.1)
    assert hi**2 * 50 == pytest.approx(79.490, abs=0.2)


@pytest.mark.parametrize(("scheme", "seed"), [("improved", 101), ("static", 102)])
def test_matched_study_is_consistent(tmp_path: Path, scheme: str, seed: int) -> None:
    # The simulated IMU is the filter's model: white ARW/VRW from a datasheet-unit file and
    # run-to-run biases of the tuning's prior (0.02 deg/h, 50 ug). RMS/sigma of the heading
    # must be inside the two-sided 99 % chi-square band (40 runs, fixed seed). Static is
    # bias-limited (sigma ~354"), improved noise-limited (~53.5"): both paths through the
    # Python tuning and unit conversions are exercised.
    sensor = tmp_path / "white.toml"
    sensor.write_text(WHITE_ONLY)
    r = monte_carlo(
        scheme,
        runs=40,
        seed=seed,
        sensor=sensor,
        tuning=Tuning.navigation_grade(),
        options=AlignOptions(encoder="off"),
        turn_on_gyro_dph=0.02,
        turn_on_accel_ug=50.0,
    )
    lo, hi = chi_ratio_band(40, 0.99)
    s = r.summary()
    assert lo < s["heading"]["rms_over_sigma"] < hi, s["heading"]
    assert s["heading"]["consistent"]
    want = {"improved": 53.5, "static": 354.0}[scheme]
    assert s["heading"]["sigma_arcsec"] == pytest.approx(want, rel=0.03)
    # Never below the white-noise bound of the simulated gyro (49.0" at 39.9 deg, 480 s).
    assert s["noise_bound_arcsec"] == pytest.approx(49.0, abs=0.1)
    assert s["heading"]["sigma_arcsec"] > s["noise_bound_arcsec"]


def test_same_seed_same_runs_and_subsets() -> None:
    a = monte_carlo("improved", runs=6, seed=7, duration_s=120.0)
    b = monte_carlo("improved", runs=6, seed=7, duration_s=120.0, batch=4)
    assert np.array_equal(a.error_arcsec, b.error_arcsec)
    assert np.array_equal(a.seeds, b.seeds)
    c = monte_carlo("improved", runs=3, seed=7, duration_s=120.0)
    assert np.array_equal(c.error_arcsec, a.error_arcsec[:3])
    d = monte_carlo("improved", runs=3, seed=8, duration_s=120.0)
    assert not np.array_equal(d.error_arcsec, c.error_arcsec)
    assert a.history_error_arcsec.shape == (6, len(a.history_t_s), 3)


def test_cli_montecarlo(cli, tmp_path: Path) -> None:
    out = tmp_path / "mc.json"
    r = cli(
        "montecarlo", "--scheme", "typical", "--runs", "4", "--duration-s", "120", "--json", out
    )
    assert r.rc == 0, r.err
    d = json.loads(out.read_text())
    assert d["summary"]["runs"] == 4 and len(d["runs"]["seed"]) == 4
    assert d["config"]["seed"] == 1 and d["config"]["scheme"]["name"] == "typical"
    assert "RMS/sigma" in r.out


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (("--runs", "0"), "--runs"),
        (("--turn-on-gyro-dph", "-1"), "--turn-on-gyro-dph"),
        (("--scheme", "nope"), "scheme: expected one of"),
        (("--sensor", "missing.toml"), "missing.toml"),
    ],
)
def test_cli_montecarlo_bad_input(cli, tmp_path: Path, args: tuple[str, ...], needle: str) -> None:
    out = tmp_path / "o"
    out.mkdir()
    r = cli("montecarlo", "--runs", "2", "--duration-s", "60", *args, "--json", out / "mc.json")
    assert_user_error(r, needle)
    assert no_files_left(out)


def test_noise_bound_is_the_core_closed_form() -> None:
    # N / (Omega cos L sqrt(T)): 0.001 deg/sqrt(h) at 39.9 deg over 480 s is 49.0" (CRB table);
    # unequal ARWs take the arithmetic mean of the squares; an array of T gives the 1/sqrt(T) curve.
    from rotalign.montecarlo import noise_bound_arcsec

    assert noise_bound_arcsec(0.001, 0.001, 39.9, 480.0) == pytest.approx(49.0, abs=0.05)
    assert noise_bound_arcsec(0.001, 0.0, 39.9, 480.0) == pytest.approx(49.0 / 2**0.5, abs=0.05)
    curve = noise_bound_arcsec(0.001, 0.001, 39.9, np.array([120.0, 480.0]))
    assert curve[0] == pytest.approx(2.0 * curve[1], rel=1e-12)


def test_biases_as_turn_on_moves_the_constant_biases_and_refuses_unequal_axes() -> None:
    from rotalign._errors import ConfigError
    from rotalign.config import load_sensor
    from rotalign.montecarlo import biases_as_turn_on

    # The mems preset states 3 deg/h and 1000 ug on every axis (its sensor file).
    spec, gyro_dph, accel_ug = biases_as_turn_on("mems")
    assert (gyro_dph, accel_ug) == (3.0, 1000.0)
    assert spec.gyro.bias_dph == (0.0, 0.0, 0.0) and spec.accel.bias_ug == (0.0, 0.0, 0.0)
    assert spec.gyro.arw_dpsh == load_sensor("mems").gyro.arw_dpsh  # nothing else touched
    s = load_sensor("paper")
    uneven = s.model_copy(
        update={"gyro": s.gyro.model_copy(update={"bias_dph": (0.01, 0.02, 0.02)})}
    )
    with pytest.raises(ConfigError, match=r"gyro.bias_dph: expected the same bias on every axis"):
        biases_as_turn_on(uneven)
