"""Simulated ideal logs and scheme kinematics against closed forms (docs/theory.md §0, §3)."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from rotalign import SchemeSpec, build_scheme, simulate
from rotalign.schemes import mean_abs_rate, travel

OMEGA = 7.292115e-5  # WGS-84 Earth rate, rad/s
# Paper drive (docs/theory.md §3.1): alpha = 1.4 N m / 1.4043 kg m^2, 18 deg/s, Ts = 1 s.
ALPHA = 1.4 / 1.4043
W = math.radians(18.0)


def somigliana(lat_deg: float, h: float) -> float:
    """WGS-84 normal gravity, written out here from the defining constants (an independent
    derivation: Somigliana's closed form with the second-order free-air correction)."""
    a, f, gm, om = 6378137.0, 1 / 298.257223563, 3.986004418e14, 7.292115e-5
    ge, gp = 9.7803253359, 9.8321849378
    b = a * (1 - f)
    e2 = f * (2 - f)
    s2 = math.sin(math.radians(lat_deg)) ** 2
    g0 = ge * (1 + (b * gp / (a * ge) - 1) * s2) / math.sqrt(1 - e2 * s2)
    m = om**2 * a**2 * b / gm
    return g0 * (1 - 2 / a * (1 + f + m - 2 * f * s2) * h + 3 * h**2 / a**2)


@pytest.mark.parametrize(("lat", "h"), [(39.9, 50.0), (-34.0, 1200.0), (0.0, 0.0)])
def test_level_carrier_sees_normal_gravity_along_up(lat: float, h: float) -> None:
    log = simulate(
        "improved",
        lat_deg=lat,
        height_m=h,
        heading_deg=73.0,
        duration_s=60.0,
        rate_hz=100.0,
        sensor="ideal",
    )
    f = log.dv / 0.01
    # Exact increments of a level carrier: f^p = [0, 0, gamma] at every sample, whatever the
    # encoder angle, so the mean equals gamma to round-off (|dv| ~ 0.1 m/s, eps ~ 1e-17).
    assert abs(f[:, 2].mean() - somigliana(lat, h)) < 1e-11
    assert np.abs(f[:, :2]).max() < 1e-11


def test_published_normal_gravity_at_50_degrees() -> None:
    # An independent implementation (ahrs' WGS normal_gravity(50 deg) = 9.810702135603085).
    log = simulate("static", lat_deg=50.0, height_m=0.0, duration_s=20.0, rate_hz=10.0)
    assert abs(log.dv[:, 2].mean() / 0.1 - 9.810702135603085) < 1e-10


@pytest.mark.parametrize("scheme", ["improved", "typical", "continuous", "two-position"])
def test_vertical_angle_is_encoder_angle_plus_earth_rate(scheme: str) -> None:
    # Level carrier: the up gyro sees theta-dot + Omega sin L, so over the log
    # sum(dtheta_z) = theta(t_win) - theta(0) + Omega sin L t_win, exactly.
    lat, t_win = 39.9, 123.45
    log = simulate(scheme, lat_deg=lat, heading_deg=30.0, duration_s=t_win, rate_hz=200.0)
    sch = build_scheme(SchemeSpec(name=scheme), duration_s=t_win)
    expected = (
        float(sch.theta(log.t[-1]) - sch.theta(0.0))
        + OMEGA * math.sin(math.radians(lat)) * log.t[-1]
    )
    # Round-off: 24,690 additions of ~3e-3 rad terms, error < n * eps * max ~ 1e-11 rad.
    assert abs(log.dtheta[:, 2].sum() - expected) < 1e-10
    assert np.allclose(log.theta, sch.theta(log.t), rtol=0, atol=1e-12)


@pytest.mark.parametrize("scheme", ["improved", "typical", "typical4"])
def test_horizontal_earth_rate_cancels_over_a_period(scheme: str) -> None:
    # docs/theory.md TV1: over a whole period the horizontal block of the average of Rz(theta) is
    # exactly zero, so the horizontal gyros integrate to zero Earth rate (the turning IMU
    # sees Rz(-theta) C_n^b omega_ie). The truth model is exact, so only round-off remains.
    lat = 39.9
    sch = build_scheme(scheme)
    tp = sch.period
    rate = 1000.0
    n = round(tp * rate)
    log = simulate(scheme, lat_deg=lat, heading_deg=0.0, duration_s=n / rate, rate_hz=rate)
    # n/rate differs from tp by < 0.5 ms: the leftover piece is at most (0.5 ms) * Omega cos L.
    leftover = 0.5e-3 * OMEGA * math.cos(math.radians(lat))
    assert np.abs(log.dtheta[:, :2].sum(axis=0)).max() < leftover + 1e-14
    # Against a static IMU, which keeps all of Omega cos L t_win on the north (y) gyro.
    still = simulate("static", lat_deg=lat, duration_s=n / rate, rate_hz=rate)
    north = OMEGA * math.cos(math.radians(lat)) * n / rate
    assert abs(still.dtheta[:, 1].sum() - north) < 1e-12


def test_paper_periods_and_mean_rate() -> None:
    # docs/theory.md §3.1: T_m = pi/w + w/alpha = 10.3151 s, T_p = 4 (T_m + Ts) = 45.2605 s.
    tm = math.pi / W + W / ALPHA
    for name in ("improved", "typical"):
        sch = build_scheme(name)
        assert sch.period == pytest.approx(4 * (tm + 1.0), rel=1e-12)
        assert sch.move_duration(math.pi) == pytest.approx(tm, rel=1e-12)
        # docs/theory.md §3.5: <|theta-dot|> = 720 deg / T_p = 15.91 deg/s (four 180 deg moves).
        assert travel(sch, 0.0, sch.period) == pytest.approx(4 * math.pi, rel=1e-12)
        assert math.degrees(mean_abs_rate(sch, 0.0, sch.period)) == pytest.approx(
            720.0 / (4 * (tm + 1.0)), rel=1e-12
        )
    # b4: 8 moves of 90 deg, T_p = 8 (pi/2/w + w/alpha + Ts) = 50.521 s.
    assert build_scheme("typical4").period == pytest.approx(
        8 * (math.pi / 2 / W + W / ALPHA + 1.0), rel=1e-12
    )


def test_two_position_default_centres_the_move() -> None:
    t_win = 480.0
    sch = build_scheme("two-position", duration_s=t_win)
    tm = math.pi / W + W / ALPHA
    # First dwell (t_win - T_m)/2, then the move: its rate profile is symmetric about t_win/2, so
    # theta(t_win/2) is half the 180 deg move.
    assert sch.lead_duration == pytest.approx((t_win - tm) / 2 + tm, rel=1e-12)
    assert float(sch.theta(t_win / 2)) == pytest.approx(math.pi / 2, abs=1e-12)
    assert float(sch.theta(t_win)) == pytest.approx(math.pi, abs=1e-12)


def test_drive_from_inertia_and_torque() -> None:
    # docs/theory.md §3.1: alpha = tau / J = 1.4 / 1.4043 = 0.99693 rad/s^2 (five figures, cut, so
    # the true value lies in [0.99693, 0.99694)); half the inertia doubles it.
    assert 0.99693 <= SchemeSpec().accel_radps2 < 0.99694
    spec = SchemeSpec(inertia_kgm2=1.4043 / 2, torque_nm=1.4)
    assert spec.accel_radps2 == pytest.approx(2 * SchemeSpec().accel_radps2, rel=1e-15)
    sch = build_scheme(spec)
    assert sch.move_duration(math.pi) == pytest.approx(math.pi / W + W / (2 * ALPHA), 1e-12)


def test_custom_schedule_file(cli, tmp_path: Path) -> None:
    # +90, dwell 2, -90 at 30 deg/s, dwell 2; 10 deg/s^2: T_m = 90/30 + 30/10 = 6 s,
    # period = 2 (6 + 2) = 16 s; the second move at its own 30 deg/s, the first at 10 deg/s:
    # T_m1 = 90/10 + 10/10 = 10 s, so the period is 10 + 2 + 6 + 2 = 20 s.
    p = tmp_path / "sched.toml"
    p.write_text(
        'name = "swing"\nrate_dps = 10\naccel_dps2 = 10\nstart_deg = 0\nrepeat = true\n'
        "steps = [{move_deg = 90}, {dwell_s = 2}, {move_deg = -90, rate_dps = 30}, {dwell_s = 2}]\n"
    )
    sch = build_scheme(SchemeSpec(name=str(p)))
    assert sch.name == "swing" and sch.kind == "custom"
    assert sch.period == pytest.approx(20.0, rel=1e-12)
    assert float(sch.theta(11.0)) == pytest.approx(math.pi / 2, abs=1e-12)
    assert float(sch.rate(15.0)) == pytest.approx(-math.radians(30.0), rel=1e-12)
    out = tmp_path / "a.json"
    r = cli("analyze", "--scheme", p, "--duration-s", "100", "--json", out)
    assert r.rc == 0, r.err
    data = json.loads(out.read_text())
    assert data["schedule"]["period_s"] == pytest.approx(20.0, rel=1e-12)
    # 100 s = 5 periods of 180 deg travel each.
    assert data["schedule"]["travel_window_deg"] == pytest.approx(900.0, rel=1e-12)
    assert data["schedule"]["periods_in_window"] == pytest.approx(5.0, rel=1e-12)


def test_scheme_methods_are_vectorised() -> None:
    sch = build_scheme("improved")
    t = np.linspace(0.0, 100.0, 12).reshape(3, 4)
    th = sch.theta(t)
    assert th.shape == (3, 4)
    assert np.array_equal(th.ravel(), np.array([float(sch.theta(x)) for x in t.ravel()]))
    assert sch.rate(5.0).shape == ()
