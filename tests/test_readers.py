"""Real data in: every reader, the convert round trips, axes, gaps, windows, the RLG log.

Expected values come from the formats' definitions (a conversion that only reorders, negates
or rescales by exact factors is bit-exact; counts are within one count), from the physics of
a still carrier (heading within the filter's 3-sigma plus the header's rounding), and from
the construction of each test input.
"""

from __future__ import annotations

import json
import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from conftest import DATA, assert_user_error
from rotalign import simulate
from rotalign.align import align
from rotalign.io import ImuLog, write_log
from rotalign.readers import detect_format, parse_axes, read_input, write_output
from rotalign.readers.psins import ACCEL_UGS_PER_COUNT, GYRO_ARCSEC_PER_COUNT, PSINS_G0

ARCSEC = np.pi / 648000.0
LASERGYRO = DATA / "psins-lasergyro" / "lasergyro.imu"


@pytest.fixture(scope="module")
def sim_log() -> ImuLog:
    # 300 s of the improved scheme with the paper's sensor errors (seed 11), without the
    # encoder column: KF-GINS and PSINS .imu cannot store it, so all four logs carry the same.
    log = simulate("improved", duration_s=300.0, rate_hz=100.0, sensor="paper", seed=11)
    return replace(log, theta=None, meta={})


def _user_csv(path: Path, log: ImuLog) -> None:
    # A user's own CSV: a pandas index, time in ms, front-right-down *rates* (rad/s, m/s^2)
    # under the user's names, a temperature column, semicolons.
    dt = np.diff(log.t, prepend=log.t[0] - (log.t[1] - log.t[0]))
    w, f = log.dtheta / dt[:, None], log.dv / dt[:, None]
    frd = lambda a: np.column_stack([a[:, 1], a[:, 0], -a[:, 2]])  # noqa: E731
    cols = np.column_stack([log.t * 1e3, frd(w), frd(f), np.full(len(log), 21.5)])
    lines = [";time_ms;gyro_x;gyro_y;gyro_z;accel_x;accel_y;accel_z;temp_c"]
    lines += [f"{k};" + ";".join(repr(float(v)) for v in row) for k, row in enumerate(cols)]
    path.write_text("\n".join(lines) + "\n")


USER_COLUMNS = "t=time_ms,wx=gyro_x,wy=gyro_y,wz=gyro_z,fx=accel_x,fy=accel_y,fz=accel_z"


def test_four_spellings_of_one_log_give_one_heading(tmp_path: Path, sim_log: ImuLog) -> None:
    native = tmp_path / "native.csv"
    write_log(native, sim_log)
    kf = tmp_path / "kf.txt"
    write_output(kf, sim_log, "kf-gins")
    imu = tmp_path / "log.imu"
    write_output(imu, sim_log, "psins-imu")
    user = tmp_path / "user.csv"
    _user_csv(user, sim_log)
    reads = {
        "native": read_input(native),
        "kf-gins": read_input(kf),
        "psins-imu": read_input(imu),
        "user": read_input(user, columns=USER_COLUMNS, time_units="ms", axes="frd", segments=False),
    }
    assert [r.fmt for r in reads.values()] == ["csv", "kf-gins", "psins-imu", "csv"]
    assert any(w.code == "ignored_columns" for w in reads["user"].warnings)
    res = {k: align(r.log, lat_deg=39.9, height_m=50.0) for k, r in reads.items()}
    ref = res["native"].imu
    for k, r in res.items():
        # The same samples up to float rounding (rate x interval, ms -> s) and, for PSINS,
        # counts of 0.001" and 0.1 micro-g s with the remainder carried (the summed angle is
        # off by at most half a count, 5e-4"): far below 3" + 0.05 sigma.
        tol = 3.0 + 0.05 * ref.heading_sigma_arcsec
        assert abs(r.imu.heading_deg - ref.heading_deg) * 3600.0 <= tol, k
        assert abs(r.imu.pitch_deg - ref.pitch_deg) * 3600.0 <= tol, k


def _same_bits(a: np.ndarray, b: np.ndarray) -> bool:
    return a.shape == b.shape and bool(np.array_equal(a.view(np.uint64), b.view(np.uint64)))


@pytest.mark.parametrize(
    ("name", "fmt"),
    [
        ("x.npz", None),
        ("x.csv.gz", None),
        ("x.h5", None),
        ("x.mat", None),
        ("x.txt", "kf-gins"),
        ("x.tsv", "csv"),
    ],
)
def test_convert_round_trip_is_bit_exact(cli, tmp_path: Path, name: str, fmt: str | None) -> None:
    if name.endswith(".h5"):
        pytest.importorskip("h5py")
    if name.endswith(".mat"):
        pytest.importorskip("scipy")
    log = simulate("improved", duration_s=20.0, rate_hz=100.0, sensor="paper", seed=3)
    if fmt == "kf-gins":
        log = replace(log, theta=None)
    src = tmp_path / "src.csv"
    write_log(src, log)
    mid, back = tmp_path / name, tmp_path / "back.csv"
    to = ["--to", fmt] if fmt else []
    assert cli("convert", src, mid, *to).rc == 0
    r = cli("convert", mid, back, *(["--format", fmt] if fmt else []))
    assert r.rc == 0, r.err
    got = read_input(back, segments=False).log
    for a, b in ((got.t, log.t), (got.dtheta, log.dtheta), (got.dv, log.dv)):
        assert _same_bits(a, b)
    assert (got.theta is None) == (log.theta is None)
    if log.theta is not None:
        assert got.theta is not None and _same_bits(got.theta, log.theta)


def test_psins_counts_round_trip_within_one_count(cli, tmp_path: Path) -> None:
    log = simulate("improved", duration_s=20.0, rate_hz=100.0, sensor="paper", seed=4)
    src, imu, back = tmp_path / "a.csv", tmp_path / "a.imu", tmp_path / "b.csv"
    write_log(src, replace(log, theta=None))
    assert cli("convert", src, imu).rc == 0
    assert cli("convert", imu, back).rc == 0
    got = read_input(back, segments=False).log
    wg = GYRO_ARCSEC_PER_COUNT * ARCSEC
    wa = ACCEL_UGS_PER_COUNT * 1e-6 * PSINS_G0
    for a, b, w in ((got.dtheta, log.dtheta, wg), (got.dv, log.dv, wa)):
        # Each count = round(S_k) - round(S_{k-1}) of the running sum S in counts: a sample
        # is off by less than one count and the running sum by at most half a count (plus
        # float rounding of the sums, 1e-9 of a count here).
        assert np.max(np.abs(a - b)) < w * (1 + 1e-6)
        assert np.max(np.abs(np.cumsum(a - b, axis=0))) <= w * (0.5 + 1e-6)
    # t is not stored: t0 + k ts rebuilds the regular grid.
    np.testing.assert_allclose(got.t, log.t, rtol=0, atol=1e-9)


def test_lasergyro_aligns_to_the_header_heading(cli, tmp_path: Path) -> None:
    assert detect_format(LASERGYRO) == "psins-imu"
    out = tmp_path / "r.json"
    r = cli("align", LASERGYRO, "--json", out)
    assert r.rc == 0, r.err
    d = json.loads(out.read_text())
    h, s = d["imu"]["heading_deg"], d["imu"]["heading_sigma_arcsec"]
    # The header heading has one decimal (±0.05° = 180"); a still, non-turning RLG is bounded
    # by its east gyro bias, which the filter's sigma carries: |error| <= 3 sigma + 180".
    assert abs(h - 90.6) * 3600.0 <= 3.0 * s + 180.0
    warnings = " | ".join(w["message"] for w in d["warnings"])
    assert "disturbance burst" in warnings and "latitude 34.246" in warnings
    # The vehicle rocked (the accelerometers see the tilt change by 387"/845"): with that net
    # rotation removed, the Earth rate says 34.17 deg +- 0.14 deg, no latitude mismatch.
    assert "latitude_mismatch" not in {w["code"] for w in d["warnings"]}, warnings
    lat, lat_sigma = d["diagnostics"]["lat_estimate_rad"], d["diagnostics"]["lat_sigma_rad"]
    assert abs(math.degrees(lat) - 34.246048) < 5.0 * math.degrees(lat_sigma)
    # The still/turning spans describe the log (JSON "segments"), they are not a warning.
    assert d["segments"]["turning_s"] == [] and d["segments"]["still_s"]


def test_lasergyro_header_and_scales() -> None:
    r = read_input(LASERGYRO)
    hd = r.log.meta["header_defaults"]
    assert (hd["lat_deg"], hd["height_m"], hd["heading_deg"]) == (34.246048, 380.0, 90.6)
    assert len(r.log) == 184_718
    # 100 Hz from "10 ms"; the first sample's counts are 0 0 2 0 0 80 (file line 14).
    assert r.log.t[1] - r.log.t[0] == pytest.approx(0.01, abs=1e-12)
    assert r.log.dtheta[0, 2] == pytest.approx(2 * 0.1 * ARCSEC, rel=1e-15)
    assert r.log.dv[0, 2] == pytest.approx(80 * 125e-6 * 9.780327, rel=1e-15)
    # Mean specific force within 0.01 m/s^2 of normal gravity at 34.2 N, 380 m (9.7967).
    f = np.linalg.norm(r.log.dv, axis=1) / 0.01
    assert abs(float(np.mean(f)) - 9.7967) < 0.01


def _to_sensor(log: ImuLog, axes: str) -> ImuLog:
    m = parse_axes(axes)
    th = None if log.theta is None else m.theta_sign * log.theta
    return replace(log, dtheta=m.to_sensor(log.dtheta), dv=m.to_sensor(log.dv), theta=th)


def test_imu_turning_about_its_y_axis(cli, tmp_path: Path) -> None:
    # The paper's IMU: front-up-right, turning about y. Written in its own axes, it aligns to
    # the same IMU attitude once --imu-axes says so; read as RFU it looks tipped on its side.
    log = simulate("improved", duration_s=120.0, rate_hz=100.0, sensor="paper", seed=5)
    a, b = tmp_path / "rfu.csv", tmp_path / "fur.csv"
    write_log(a, log)
    write_log(b, _to_sensor(log, "x=F,y=U,z=R"))
    ja, jb, jc = tmp_path / "a.json", tmp_path / "b.json", tmp_path / "c.json"
    assert cli("align", a, "--lat-deg", "39.9", "--json", ja).rc == 0
    r = cli("align", b, "--lat-deg", "39.9", "--imu-axes", "x=F,y=U,z=R", "--json", jb)
    assert r.rc == 0, r.err
    assert "sensor's own axes (x=F,y=U,z=R)" in r.out
    da, db = json.loads(ja.read_text()), json.loads(jb.read_text())
    for k in ("heading_deg", "pitch_deg", "roll_deg"):
        # Exact axis swaps: the same floats in another order.
        assert db["imu"][k] == pytest.approx(da["imu"][k], abs=1e-9)
    # In the sensor's own axes: the front-up-right triad of a level IMU has its y axis up,
    # so its PSINS pitch (the y axis' elevation) is 90 deg less the IMU's tiny level error.
    sa = db["sensor_axes"]
    assert sa["axes"] == "x=F,y=U,z=R"
    assert abs(abs(sa["pitch_deg"]) - 90.0) < 0.1
    # The estimated gyro bias in sensor axes: sensor x = IMU y, y = IMU z, z = IMU x.
    gb = db["estimates"]["gyro_bias_dph"]["value"]
    assert sa["estimates"]["gyro_bias_dph"]["value"] == pytest.approx([gb[1], gb[2], gb[0]])
    # Without the mapping the up axis is the sensor's y = front: pitch near 90 deg.
    assert cli("align", b, "--lat-deg", "39.9", "--encoder", "off", "--json", jc).rc == 0
    assert abs(json.loads(jc.read_text())["imu"]["pitch_deg"]) > 80.0


def test_axis_maps() -> None:
    fur = parse_axes("x=F,y=U,z=R")
    # Sensor x (front) is IMU y; sensor y (up) is IMU z; sensor z (right) is IMU x.
    np.testing.assert_array_equal(fur.to_imu @ [1.0, 0, 0], [0, 1.0, 0])
    np.testing.assert_array_equal(fur.to_imu @ [0, 1.0, 0], [0, 0, 1.0])
    assert parse_axes("frd").theta_sign == -1.0 and parse_axes("flu").theta_sign == 1.0
    assert np.linalg.det(parse_axes("x=B,y=D,z=R").to_imu) == pytest.approx(1.0)


@pytest.mark.parametrize(
    ("axes", "needle"),
    [
        ("x=F,y=R,z=U", "left-handed mapping"),
        ("x=F,y=F,z=U", "each sensor axis once"),
        ("x=Q,y=R,z=U", "expected x=?,y=?,z=?"),
    ],
)
def test_bad_axis_maps_are_refused(cli, tmp_path: Path, axes: str, needle: str) -> None:
    p = tmp_path / "x.csv"
    write_log(p, simulate("improved", duration_s=20.0))
    assert_user_error(cli("align", p, "--lat-deg", "39.9", "--imu-axes", axes), needle)


def _drop_one(log: ImuLog, k: int) -> ImuLog:
    # Sample k lost: the next increment spans both intervals (an integrating IMU).
    dth, dv = log.dtheta.copy(), log.dv.copy()
    dth[k + 1] += dth[k]
    dv[k + 1] += dv[k]
    keep = np.delete(np.arange(len(log)), k)
    th = None if log.theta is None else log.theta[keep]
    return replace(log, t=log.t[keep], dtheta=dth[keep], dv=dv[keep], theta=th)


def test_one_dropped_sample_is_filled(cli, tmp_path: Path) -> None:
    log = simulate("improved", duration_s=60.0, rate_hz=100.0, sensor="paper", seed=6)
    p = tmp_path / "gap.csv"
    write_log(p, _drop_one(log, 2500))
    assert_user_error(cli("align", p, "--lat-deg", "39.9"), "gap of 0.02 s")
    r = read_input(p, max_gap_samples=1)
    (w,) = [w for w in r.warnings if w.code == "gap_filled"]
    assert w.values["gaps"] == 1 and w.values["samples"] == 1
    g = r.log
    assert len(g) == len(log)
    # The split: equal halves of the summed increment at the mid time.
    np.testing.assert_allclose(g.t, log.t, rtol=0, atol=1e-12)
    half = (log.dtheta[2500] + log.dtheta[2501]) / 2
    np.testing.assert_allclose(g.dtheta[2500], half, rtol=1e-15)
    np.testing.assert_allclose(g.dtheta[2501], half, rtol=1e-15)
    assert g.theta is not None and log.theta is not None
    assert g.theta[2500] == pytest.approx((log.theta[2499] + log.theta[2501]) / 2, abs=1e-15)
    out = cli("align", p, "--lat-deg", "39.9", "--max-gap-samples", "1")
    assert out.rc == 0 and "filled 1 gap(s)" in out.err  # warnings are stderr lines


def test_window_selects_the_samples(tmp_path: Path) -> None:
    log = simulate("improved", duration_s=60.0, rate_hz=100.0)
    p = tmp_path / "w.csv"
    write_log(p, log)
    w = read_input(p, start_s=10.0, end_s=30.0, segments=False).log
    # Samples end at 0.01 k s: (10, 30] holds k = 1001 .. 3000.
    assert len(w) == 2000
    assert w.t[0] == pytest.approx(10.01) and w.t[-1] == pytest.approx(30.0)


def test_segments_of_a_turning_log() -> None:
    r = read_input(DATA / "psins-rotating-480s" / "imu.csv.gz")
    (seg,) = [w for w in r.warnings if w.code == "segments"]
    # PSINS's continuous 18 deg/s rotation: turning nearly the whole time.
    assert sum(b - a for a, b in seg.values["turning_s"]) > 400.0
    assert not [w for w in r.warnings if w.code == "disturbance"]


def test_pyins_header_needs_a_column_map(cli, tmp_path: Path) -> None:
    log = simulate("improved", duration_s=20.0)
    p = tmp_path / "pyins.csv"
    rows = np.column_stack([log.t, log.dtheta, log.dv])
    p.write_text(
        "time,theta_x,theta_y,theta_z,dv_x,dv_y,dv_z\n"
        + "".join(",".join(repr(float(v)) for v in r) + "\n" for r in rows)
    )
    assert_user_error(cli("align", p, "--lat-deg", "39.9"), f"{p} line 1: missing column t")
    cols = "t=time,dthx=theta_x,dthy=theta_y,dthz=theta_z,dvx=dv_x,dvy=dv_y,dvz=dv_z"
    got = read_input(p, columns=cols, segments=False).log
    assert _same_bits(got.dv, log.dv)
    assert_user_error(
        cli("align", p, "--lat-deg", "39.9", "--columns", cols.replace("theta_x", "gx")),
        "missing column 'gx' for dthx",
    )
    assert_user_error(
        cli(
            "align",
            p,
            "--lat-deg",
            "39.9",
            "--columns",
            cols.replace("dthx=", "wx="),
        ),
        "mixes rates and increments",
    )


@pytest.mark.parametrize(
    ("text", "needle"),
    [
        (
            "% c\n0 0 0 0 0 0\n34 108 380 0 ten 9.78\n0.1 0.1 0.1 125 125 125\n1 2 3 4 5 80\n",
            "line 3: PSINS header row 2: expected 6 numbers",
        ),
        (
            "% c\n0 0 0 0 0 0\n34 108 380 0 0 9.78\n0.1 0.1 0.1 125 125 125\n1 2 3 4 5 80\n",
            "line 3: sampling interval: expected a number > 0 ms, got 0",
        ),
        (
            "% c\n0 0 0 0 0 0\n34 108 380 0 10 9.78\n0.1 0.1 0.1 125 125 125\n"
            "1 2 3 4 5 80\n1 2 3\n",
            "line 6: expected 6 fields, got 3",
        ),
        ("% c\n0 0 0 0 0 0\n34 108 380 0 10 9.78\n", "expected 3 header rows, got 2"),
    ],
)
def test_broken_psins_files(cli, tmp_path: Path, text: str, needle: str) -> None:
    p = tmp_path / "bad.imu"
    p.write_text(text)
    out = tmp_path / "out.csv"
    assert_user_error(cli("convert", p, out), str(p), needle)
    assert not out.exists()


def test_broken_kfgins_file(cli, tmp_path: Path) -> None:
    p = tmp_path / "bad.txt"
    p.write_text("100.01 0 0 0 0 0 -0.098\n100.02 0 0 x 0 0 -0.098\n")
    assert detect_format(p) == "kf-gins"
    out = tmp_path / "out.npz"
    assert_user_error(cli("convert", p, out), f"{p} line 2, column dthz: expected a number")
    assert not out.exists()


def test_site_comes_from_the_command_line_or_a_header(cli, tmp_path: Path) -> None:
    p = tmp_path / "x.csv"
    write_log(p, simulate("improved", duration_s=20.0))
    assert_user_error(cli("align", p), "--lat-deg: required")
    rates = "t=time,wx=a,wy=b,wz=c,fx=d,fy=e,fz=f"
    assert_user_error(
        cli("align", p, "--lat-deg", "39.9", "--columns", rates, "--gyro-units", "deg"),
        "--gyro-units: the columns wx..wz are rates",
    )


def test_seconds_of_week_and_window_errors(cli, tmp_path: Path) -> None:
    log = simulate("improved", duration_s=60.0, rate_hz=100.0, sensor="paper", seed=8)
    log = replace(log, theta=None)
    kf = tmp_path / "sow.txt"
    write_output(kf, replace(log, t=log.t + 356_000.0), "kf-gins")
    a = align(read_input(kf).log, lat_deg=39.9)
    b = align(log, lat_deg=39.9)
    # t of about 3.6e5 s keeps 6e-11 s resolution: the intervals, and so the heading, are
    # those of the original to 1e-8 relative, far below 3" + 0.05 sigma.
    tol = 3.0 + 0.05 * b.imu.heading_sigma_arcsec
    assert abs(a.imu.heading_deg - b.imu.heading_deg) * 3600.0 <= tol
    p = tmp_path / "w.csv"
    write_log(p, log)
    assert_user_error(
        cli("align", p, "--lat-deg", "39.9", "--start-s", "30", "--end-s", "20"),
        "--end-s: expected a time after --start-s",
    )
    assert_user_error(cli("align", p, "--lat-deg", "39.9", "--start-s", "100"), "holds 0 sample(s)")
    irregular = tmp_path / "irr.csv"
    t = log.t.copy()
    t[100:] += 0.004
    write_log(irregular, replace(log, t=t))
    out = tmp_path / "irr.imu"
    assert_user_error(cli("convert", irregular, out), "t must be regular")
    assert not out.exists()
