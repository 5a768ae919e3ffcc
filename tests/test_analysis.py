"""`rotalign analyze` and rotalign.analysis against docs/theory.md numbers.

The analysis itself is the core's (tested there against TV1-TV6); these tests check what the
Python face adds: unit conversion, the schedule summary, the JSON contract and the CLI.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

from rotalign.analysis import analyze
from rotalign.config import SensorSpec, validate

DPH = math.pi / 180 / 3600
OMEGA = 7.292115e-5


@pytest.mark.parametrize(("lat", "bound"), [(39.9, 49.0), (34.0, 45.3)])
def test_noise_bound_matches_theory_table(lat: float, bound: float) -> None:
    # docs/theory.md §1.3: N / (Omega cos L sqrt(T)) for ARW 0.001 deg/sqrt(h), T = 480 s: 49.0" at
    # 39.9 N and 45.3" at 34 N (quoted to 0.1"); the end-point variant is twice that.
    a = analyze("improved", window_s=480.0, lat_deg=lat, sensor="paper")
    assert abs(a.noise["heading_bound_arcsec"] - bound) < 0.05
    assert a.noise["heading_end_point_bound_arcsec"] == pytest.approx(
        2 * a.noise["heading_bound_arcsec"], rel=1e-12
    )
    assert a.noise["arw_eff_dpsh"] == pytest.approx(0.001, rel=1e-12)


def test_rotation_axis_asymmetry_is_an_equivalent_vertical_drift() -> None:
    # docs/theory.md §3.5: k_a,z |theta-dot| never cancels; it acts as a vertical drift
    # k_a <|theta-dot|>: 7e-6 x 15.91 deg/s = 0.40 deg/h for (c) at 18 deg/s, Ts = 1 s.
    # On the equator the up gyro's input is theta-dot alone, so the equivalence is exact; at
    # 39.9 N it sees theta-dot + Omega sin L and the mean moves by ~ Omega sin L / 15.9 deg/s
    # ~ 1e-5 relative.
    spec = validate(SensorSpec, {"gyro": {"asymmetry_ppm": [0, 0, 7]}}, "test")
    rows = {}
    for lat in (0.0, 39.9):
        a = analyze("improved", window_s=480.0, lat_deg=lat, sensor=spec)
        (rows[lat],) = [t for t in a.terms if t.term == "asymmetry" and t.label == "rotation axis"]
    row = rows[0.0]
    mean_rate = math.radians(a.schedule["mean_abs_rate_window_dps"])
    assert row.unit == "deg/h"
    assert row.window_mean_n[2] == pytest.approx(7e-6 * mean_rate / DPH, rel=1e-9)
    assert rows[39.9].window_mean_n[2] == pytest.approx(row.window_mean_n[2], rel=3e-5)
    assert abs(row.window_mean_n[2] - 0.40) < 0.005
    # The paper's period mean: 720 deg per 45.2605 s period.
    assert row.period_mean_b[2] == pytest.approx(7e-6 * math.radians(720 / 45.2605) / DPH, 1e-5)


def test_accel_bias_in_micro_g_and_the_level_rule() -> None:
    # A bias on z only (up at a level carrier) is unmodulated and is not a level error.
    spec = validate(SensorSpec, {"accel": {"bias_ug": [0, 0, 50]}}, "test")
    a = analyze("improved", window_s=480.0, sensor=spec)
    (row,) = [t for t in a.terms if t.triad == "accel"]
    assert row.unit == "ug"
    assert row.window_mean_n == pytest.approx([0.0, 0.0, 50.0], abs=1e-9)
    # Static scheme: a horizontal bias stays and gives phi = -/+ bias/g (docs/theory.md §1.2):
    # 50 ug on x (east at heading 0) -> phi_N = +50e-6 g0 / g, in arcsec.
    spec = validate(SensorSpec, {"accel": {"bias_ug": [50, 0, 0]}}, "test")
    a = analyze("static", window_s=480.0, lat_deg=39.9, sensor=spec)
    (row,) = [t for t in a.terms if t.triad == "accel"]
    g = 9.80146  # normal gravity at 39.9 N, 50 m, to 6 figures
    phi_n = 50e-6 * 9.80665 / g / (math.pi / 180 / 3600)
    assert row.level_arcsec[1] == pytest.approx(phi_n, rel=1e-5)


def test_static_east_drift_heading_rule() -> None:
    # docs/theory.md §1.2: a static IMU with east drift e leaves heading -e/(Omega cos L):
    # 0.02 deg/h at 39.9 N -> -357.5". At heading 0 the IMU x axis points east.
    spec = validate(SensorSpec, {"gyro": {"bias_dph": [0.02, 0, 0]}}, "test")
    a = analyze("static", window_s=480.0, lat_deg=39.9, sensor=spec)
    (row,) = [t for t in a.terms if t.term == "bias"]
    assert row.heading_arcsec == pytest.approx(-357.5, abs=0.1)


def test_analyze_json_contract(cli, tmp_path: Path) -> None:
    out = tmp_path / "a.json"
    r = cli(
        "analyze",
        "--scheme",
        "improved",
        "--rate-dps",
        "18",
        "--dwell-s",
        "1",
        "--sensor",
        "paper",
        "--json",
        out,
    )
    assert r.rc == 0, r.err
    d = json.loads(out.read_text())
    for key in (
        "scheme",
        "window_s",
        "site",
        "carrier",
        "sensor",
        "schedule",
        "terms",
        "heading_arcsec",
        "level_arcsec",
        "noise",
        "not_covered",
    ):
        assert key in d
    assert d["scheme"]["name"] == "improved"
    # The totals are the sums of the rows (the rules are linear).
    rows = [t["heading_arcsec"] for t in d["terms"] if t["heading_arcsec"] is not None]
    assert d["heading_arcsec"] == pytest.approx(sum(rows), rel=1e-12)
    assert "predicted heading error" in r.out and "noise heading bound" in r.out


def test_bad_window_is_refused(cli) -> None:
    from conftest import assert_user_error

    assert_user_error(cli("analyze", "--duration-s", "0"), "--duration-s: expected a number > 0")
    assert_user_error(cli("analyze", "--duration-s", "inf"), "--duration-s", "finite")
