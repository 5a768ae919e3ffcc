"""Alignment through the Python API and the CLI: physics, data from PSINS, the result JSON."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from conftest import DATA
from rotalign.align import AlignOptions, Tuning, align
from rotalign.io import ImuLog, write_log
from rotalign.readers import read_log
from rotalign.sim import simulate

PSINS = DATA / "psins-rotating-480s"
# docs/theory.md §7's filter: the default's noise and biases, no specification terms.
THEORY = Tuning.navigation_grade()


def _truth_final(path: Path) -> tuple[float, float, float]:
    """(heading, pitch, roll) deg at 480 s from PSINS's truth (yaw CCW -> heading = -yaw)."""
    last = path.read_text().strip().splitlines()[-1].split(",")
    t, pitch, roll, yaw = map(float, last)
    assert t == 480.0
    return (-yaw) % 360.0, pitch, roll


def _wrap_arcsec(deg: float) -> float:
    return ((deg + 180.0) % 360.0 - 180.0) * 3600.0


@pytest.mark.parametrize(
    "tuning",
    [
        # The log's own error settings (its README): ARW 0.001, VRW 1, 0.02 deg/h, 20 ug, and
        # no scale-factor or misalignment terms (PSINS's imuadderr adds none).
        Tuning.navigation_grade().with_overrides(
            arw_dpsh=0.001, vrw_ug_per_sqrt_hz=1.0, gyro_bias_dph=0.02, accel_bias_ug=20.0
        ),
        # And the documented default, as a user who knows nothing would run it.
        Tuning.default(),
    ],
    ids=["log-settings", "default"],
)
def test_psins_made_log_aligns_within_three_sigma(tuning: Tuning) -> None:
    # A log made by another tool (PSINS attrottt/avp2imu/imuadderr, its own smoothed turntable
    # corners and noise): no encoder column, so the IMU attitude at 480 s is the answer. The
    # issue asks for the heading within 3 sigma of the truth and a sigma no larger than
    # PSINS's own 67.9" (PSINS ends at +103" yaw error).
    log = read_log(PSINS / "imu.csv.gz")
    assert len(log) == 48_000 and log.theta is None
    r = align(log, lat_deg=39.9, height_m=50.0, tuning=tuning)
    h, p, rl = _truth_final(PSINS / "truth_1hz.csv")
    err = _wrap_arcsec(r.imu.heading_deg - h)
    assert abs(err) < 3.0 * r.imu.heading_sigma_arcsec, (err, r.imu.heading_sigma_arcsec)
    if tuning.spec is None:
        assert r.imu.heading_sigma_arcsec <= 67.9
    else:
        # The default considers a typical FOG's 10 ppm rotation-axis asymmetry, which without
        # an encoder nothing estimates: 10 ppm of the ~8,000 deg this scheme turns in 480 s is
        # 290" of heading, so its sigma is wider than PSINS's (which knows its log has none).
        assert r.imu.heading_sigma_arcsec <= math.hypot(67.9, 10e-6 * 8000.0 * 3600.0)
    # Never below the white-noise bound of the data's ARW (49" for 480 s at 39.9 deg).
    assert r.imu.heading_sigma_arcsec > 49.0
    # Level: rotation modulates the 20 ug biases, so the tilt is noise-limited (sub-arcsec
    # sigma); allow 3 sigma plus 0.3" for the two tools' different gravity models (PSINS's
    # g = 9.80146 against WGS-84 normal gravity differ by < 1e-6 g -> < 0.2").
    for est, true, sig in (
        (r.imu.pitch_deg, p, r.imu.pitch_sigma_arcsec),
        (r.imu.roll_deg, rl, r.imu.roll_sigma_arcsec),
    ):
        assert abs((est - true) * 3600.0) < 3.0 * sig + 0.3
    assert r.carrier is None
    # A log without theta is legitimate (issue #7): clean data raise no warning at all.
    assert r.warnings == []


def test_tuning_in_datasheet_units_reproduces_theory_table() -> None:
    # docs/theory.md §7: (c), ARW 0.001, VRW 10, 0.02 deg/h, 50 ug, 0.5 deg heading prior,
    # sigma_v 1 mm/s, 0.1 s step: 53.5" at 39.9 deg and 49.5" at 34 deg; through the Python
    # tuning (deg/sqrt(h), ug/sqrt(Hz) ...) the same numbers must come out, which checks every
    # unit conversion on the way to the core. 3 % as in the core's covariance test.
    for lat, want in ((39.9, 53.5), (34.0, 49.5)):
        log = simulate("improved", lat_deg=lat, duration_s=480.0, sensor="ideal")
        r = align(log, lat_deg=lat, tuning=THEORY, options=AlignOptions(encoder="off"))
        assert abs(r.imu.heading_sigma_arcsec - want) < 0.03 * want, r.imu.heading_sigma_arcsec
        # C_p^n = C_b^n Rz(theta) with theta counter-clockwise: IMU heading = carrier - theta.
        assert abs(_wrap_arcsec(r.imu.heading_deg + r.theta_end_deg - r.carrier.heading_deg)) < 1e-6
        # An ideal log aligns exactly (the filter is linear about the truth): < 1".
        assert abs(_wrap_arcsec(r.carrier.heading_deg - 0.0)) < 1.0
    # Encoder aid with a 1 deg/h epsilon_U prior still gives 53.3" (docs/theory.md §2.4).
    loose = Tuning(**{**THEORY.__dict__, "gyro_bias_dph": (0.02, 0.02, 1.0)})
    log = simulate("improved", lat_deg=39.9, duration_s=480.0, sensor="ideal")
    r = align(log, lat_deg=39.9, tuning=loose, options=AlignOptions(encoder="heading"))
    assert abs(r.imu.heading_sigma_arcsec - 53.3) < 0.03 * 53.3
    r = align(log, lat_deg=39.9, tuning=loose, options=AlignOptions(encoder="off"))
    assert abs(r.imu.heading_sigma_arcsec - 112.6) < 0.03 * 112.6


def test_estimates_are_in_user_units(tmp_path: Path) -> None:
    # A gyro bias of (0.3, -0.2, 1.5) deg/h on a rotating IMU with the encoder: the vertical
    # bias becomes observable through the heading-constancy measurement (docs/theory.md §2.4) and
    # is estimated to well inside its prior; the horizontal ones are harmless, not estimated
    # (section 2.2), so only the z value is checked against the injected one (3 sigma).
    sensor = tmp_path / "s.toml"
    sensor.write_text(
        "[gyro]\nbias_dph = [0.3, -0.2, 1.5]\narw_dpsh = 0.001\n"
        "[accel]\nvrw_ug_per_sqrt_hz = 10.0\n"
    )
    log = simulate("improved", lat_deg=39.9, duration_s=480.0, sensor=sensor, seed=4)
    tun = Tuning.navigation_grade().with_overrides(gyro_bias_dph=2.0)
    r = align(log, lat_deg=39.9, tuning=tun)
    gz, sz = r.estimates["gyro_bias_dph"]["value"][2], r.estimates["gyro_bias_dph"]["sigma"][2]
    assert abs(gz - 1.5) < 3.0 * sz and sz < 0.2, (gz, sz)
    # With the encoder the rotation-axis scale factor and asymmetry are estimated too (they are
    # observable through it and would otherwise alias into other states).
    assert set(r.estimates) == {
        "gyro_bias_dph",
        "accel_bias_ug",
        "gyro_scale_z_ppm",
        "gyro_asymmetry_z_ppm",
    }
    d = r.to_dict()
    assert d["config"]["log"]["seed"] == 4


def test_cli_align_writes_the_design_json(cli, tmp_path: Path) -> None:
    log_path = tmp_path / "log.csv"
    assert (
        cli(
            "simulate",
            "--scheme",
            "typical",
            "--sensor",
            "paper",
            "--seed",
            "9",
            "--duration-s",
            "300",
            "--out",
            log_path,
        ).rc
        == 0
    )
    out = tmp_path / "r.json"
    hist = tmp_path / "h.csv"
    r = cli(
        "align", log_path, "--lat-deg", "39.9", "--height-m", "50", "--json", out, "--history", hist
    )
    assert r.rc == 0, r.err
    d = json.loads(out.read_text())
    for frame in ("imu", "carrier"):
        for k in (
            "heading_deg",
            "pitch_deg",
            "roll_deg",
            "heading_sigma_arcsec",
            "pitch_sigma_arcsec",
            "roll_sigma_arcsec",
        ):
            assert math.isfinite(d[frame][k])
    assert d["t_end_s"] == 300.0
    assert "gyro_bias_dph" in d["estimates"] and "accel_bias_ug" in d["estimates"]
    assert d["config"]["tuning"]["name"].startswith("navigation-grade FOG default")
    assert d["config"]["log"]["seed"] == 9
    assert d["config"]["options"]["encoder_used"] == "heading"
    # The carrier's heading is the IMU's plus the encoder angle (IMU heading = carrier - theta
    # for a level IMU; a tilt of a few arcsec makes Euler headings non-additive at second
    # order, (10")^2 ~ 2e-9 rad, so 1e-6 deg).
    diff = d["imu"]["heading_deg"] + d["theta_end_deg"] - d["carrier"]["heading_deg"]
    assert abs(((diff + 180) % 360) - 180) < 1e-6
    rows = hist.read_text().splitlines()
    assert rows[0].startswith("t_s,heading_deg,pitch_deg,roll_deg,heading_sigma_arcsec")
    assert len(rows) == 301  # header + one record per second


def test_no_theta_no_carrier(cli, tmp_path: Path) -> None:
    full = simulate("improved", lat_deg=35.0, duration_s=120.0, sensor="paper", seed=2)
    bare = ImuLog(t=full.t, dtheta=full.dtheta, dv=full.dv, theta=None, meta=full.meta, source="x")
    p = tmp_path / "bare.npz"
    write_log(p, bare)
    out = tmp_path / "r.json"
    # Tuned by the sensor that made the log (its 10" gyro misalignments are then expected).
    r = cli("align", p, "--lat-deg", "35", "--sensor", "paper", "--json", out)
    assert r.rc == 0, r.err
    d = json.loads(out.read_text())
    assert "carrier" not in d and d["config"]["options"]["encoder_used"] == "off"
    assert d["warnings"] == []  # no theta is legitimate: no warning


def test_multipass_and_optional_states_run_from_the_cli(cli, tmp_path: Path) -> None:
    log_path = tmp_path / "log.npz"
    assert cli("simulate", "--sensor", "paper", "--duration-s", "240", "--out", log_path).rc == 0
    out = tmp_path / "r.json"
    r = cli(
        "align",
        log_path,
        "--lat-deg",
        "39.9",
        "--passes",
        "3",
        "--states",
        "gyro_scale_z,gyro_asymmetry_z,gyro_axis_misalignment",
        "--json",
        out,
    )
    assert r.rc == 0, r.err
    d = json.loads(out.read_text())
    assert {"gyro_scale_z_ppm", "gyro_asymmetry_z_ppm", "gyro_axis_misalignment_arcsec"} <= set(
        d["estimates"]
    )
    # Paper set M_xz = M_yz = 10": the misalignment states see them (docs/theory.md §2.3: they
    # are observable with rotation) - within 3 sigma of 10".
    m = d["estimates"]["gyro_axis_misalignment_arcsec"]
    for v, s in zip(m["value"], m["sigma"], strict=True):
        assert abs(v - 10.0) < 3.0 * s + 1.0, (v, s)


def test_history_arrays_are_consistent() -> None:
    log = simulate("improved", lat_deg=39.9, duration_s=200.0, sensor="paper", seed=1)
    r = align(log, lat_deg=39.9, options=AlignOptions(history_every_s=10.0))
    h = r.history
    assert np.allclose(h.t_s, np.arange(10.0, 200.1, 10.0))
    # sigma decreases as information accumulates (no process noise on the biases).
    assert np.all(np.diff(h.sigma_arcsec[:, 0]) <= 1e-9)
    # The answer adds the log's bounded angle noise as quantisation (not a state, so not in the
    # filter's history): (Q/sqrt(6)/(Omega cos L T))^2, a 1e-6 share of this 93" here.
    assert h.sigma_arcsec[-1, 0] == pytest.approx(r.imu.heading_sigma_arcsec, rel=1e-5)


def test_foreign_frame_and_rates_convert_at_the_edge(cli, tmp_path: Path) -> None:
    # The same motion logged by an FRD IMU as interval-mean rates in deg/s and g: converting
    # back (FRD -> RFU is x_r = y, y_f = x, z_u = -z; theta reverses) must give exactly the
    # rotalign log, so the alignment result is the same to round-off.
    log = simulate("improved", lat_deg=39.9, duration_s=120.0, sensor="paper", seed=6)
    dt = np.diff(log.t, prepend=0.0)[:, None]
    to_frd = np.array([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]])  # its own inverse
    rates = ImuLog(
        t=log.t,
        dtheta=np.degrees(log.dtheta @ to_frd.T / dt),
        dv=log.dv @ to_frd.T / dt / 9.80665,
        theta=-log.theta,
        meta={},
        source="frd",
    )
    p_rfu, p_frd = tmp_path / "rfu.npz", tmp_path / "frd.npz"
    write_log(p_rfu, log)
    write_log(p_frd, rates)
    a, b = tmp_path / "a.json", tmp_path / "b.json"
    assert cli("align", p_rfu, "--lat-deg", "39.9", "--json", a).rc == 0
    r = cli(
        "align",
        p_frd,
        "--lat-deg",
        "39.9",
        "--imu-frame",
        "frd",
        "--gyro-units",
        "deg/s",
        "--accel-units",
        "g",
        "--json",
        b,
    )
    assert r.rc == 0, r.err
    da, db = json.loads(a.read_text()), json.loads(b.read_text())
    for frame in ("imu", "carrier"):
        for k in ("heading_deg", "pitch_deg", "roll_deg", "heading_sigma_arcsec"):
            # Round-off of the unit conversion (1e-16 relative) passes through a 120 s
            # alignment whose rotation-axis states are weakly determined; 1e-6 deg (0.004")
            # is far below any physical effect and far above the amplified round-off.
            assert db[frame][k] == pytest.approx(da[frame][k], rel=1e-8, abs=1e-6)
