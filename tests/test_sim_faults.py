"""Simulated faults through the Python layer and the CLI: the encoder's errors and the IMU's
axis tilt, each against its closed form, recorded in the metadata with the truth.

Every comparison is with a clean log of the same seed: encoder errors touch only the theta
column (the increments must be bit-identical), and the clean theta is the true table angle.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from conftest import assert_user_error, no_files_left
from rotalign import units as u
from rotalign.io import ImuLog
from rotalign.readers import read_log
from rotalign.sim import EncoderErrors, simulate

KW: dict[str, Any] = {"duration_s": 60.0, "rate_hz": 100.0, "sensor": "paper", "seed": 4}


@pytest.fixture(scope="module")
def clean() -> ImuLog:
    return simulate("improved", **KW)


def test_encoder_errors_touch_only_theta(clean: ImuLog) -> None:
    enc = EncoderErrors(sign=-1, scale=1.001, latency_s=0.01, lsb_arcsec=10.0, offset_arcsec=5.0)
    log = simulate("improved", encoder=enc, **KW)
    assert np.array_equal(log.dtheta, clean.dtheta) and np.array_equal(log.dv, clean.dv)
    assert log.meta["encoder"] == {
        "sign": -1,
        "scale": 1.001,
        "latency_s": 0.01,
        "lsb_arcsec": 10.0,
        "offset_arcsec": 5.0,
    }


def test_reversed_sense_and_degrees(clean: ImuLog) -> None:
    rev = simulate("improved", encoder=EncoderErrors(sign=-1), **KW)
    assert np.array_equal(rev.theta, -clean.theta)
    deg = simulate("improved", encoder=EncoderErrors(scale=180 / math.pi), **KW)
    # x * (180/pi) in one rounding against numpy's: within 2 ulp of the degrees.
    np.testing.assert_allclose(deg.theta, np.degrees(clean.theta), rtol=4e-16, atol=1e-13)


def test_one_sample_late(clean: ImuLog) -> None:
    late = simulate("improved", encoder=EncoderErrors(latency_s=0.01), **KW)
    # theta_log(t_k) = theta(t_k - 0.01) = theta(t_{k-1}) up to the time base's round-off
    # (1e-14 s x 0.32 rad/s); the first sample reads the table at rest before the log.
    np.testing.assert_allclose(late.theta[1:], clean.theta[:-1], rtol=0, atol=1e-13)
    assert late.theta[0] == 0.0


def test_quantisation_and_offset(clean: ImuLog) -> None:
    q = 20.0 * u.ARCSEC
    qz = simulate("improved", encoder=EncoderErrors(lsb_arcsec=20.0), **KW)
    assert np.max(np.abs(qz.theta - clean.theta)) <= q / 2 + 1e-15
    np.testing.assert_allclose(qz.theta / q, np.round(qz.theta / q), rtol=0, atol=1e-9)
    off = simulate("improved", encoder=EncoderErrors(offset_arcsec=-30.0), **KW)
    np.testing.assert_allclose(off.theta - clean.theta, -30.0 * u.ARCSEC, rtol=0, atol=1e-15)


def test_truth_in_the_metadata(clean: ImuLog) -> None:
    # Level carrier, no tilt: C_p^n = Rz(-heading) Rz(theta), so the IMU heading is
    # heading - theta (mod 360) and its pitch and roll are the carrier's (zero).
    truth = clean.meta["truth"]
    assert truth["imu_end"]["t_s"] == pytest.approx(60.0)
    theta_end = math.degrees(clean.theta[-1])
    assert truth["theta_end_deg"] == pytest.approx(theta_end, abs=1e-12)
    assert truth["imu_end"]["heading_deg"] == pytest.approx((-theta_end) % 360.0, abs=1e-9)
    assert abs(truth["imu_end"]["pitch_deg"]) < 1e-12 and abs(truth["imu_end"]["roll_deg"]) < 1e-12


def test_axis_tilt_cones_the_imu_up_axis() -> None:
    # Continuous rotation, level carrier heading 0: the IMU's up axis in n is
    # Rz(theta) (sin ty, -sin tx cos ty, cos tx cos ty), so at the end its pitch and roll are
    # the tilt turned by theta_end (small-angle closed form, error ~ tilt^2 ~ 1e-8 rad).
    tx, ty = 40.0, -25.0
    log = simulate(
        "continuous",
        axis_tilt_arcsec=(tx, ty),
        **{**KW, "sensor": "ideal"},
    )
    assert log.meta["axis_tilt_arcsec"] == {"x": tx, "y": ty}
    end = log.meta["truth"]["imu_end"]
    th = math.radians(log.meta["truth"]["theta_end_deg"])
    # In the IMU's own (turned) frame the tilt stays tx about x and ty about y: pitch = tx,
    # roll = ty exactly for C = Rz(yaw) Rx(tx) Ry(ty) (PSINS Euler).
    assert end["pitch_deg"] * 3600 == pytest.approx(tx, abs=1e-6)
    assert end["roll_deg"] * 3600 == pytest.approx(ty, abs=1e-6)
    assert end["heading_deg"] == pytest.approx((-math.degrees(th)) % 360.0, abs=1e-9)
    # The gyros see the table rate on the tilted z axis C_t^T z = (-sin ty cos tx, sin tx,
    # cos tx cos ty): against the untilted log, the summed x/y increments differ by those
    # components times the total table angle, up to the tilt acting on the Earth rate
    # (1e-4 rad x 7.3e-5 rad/s x 60 s = 4e-7 rad against 2e-3 rad: rel 1e-3).
    flat = simulate("continuous", **{**KW, "sensor": "ideal"})
    diff = np.sum(log.dtheta - flat.dtheta, axis=0)
    turned = float(flat.theta[-1] - flat.theta[0])
    ax, ay = tx * u.ARCSEC, ty * u.ARCSEC
    assert diff[0] == pytest.approx(-math.sin(ay) * math.cos(ax) * turned, rel=1e-3)
    assert diff[1] == pytest.approx(math.sin(ax) * turned, rel=1e-3)


def test_cli_writes_the_faults_and_the_command(cli, tmp_path: Path) -> None:
    out = tmp_path / "f.csv"
    r = cli(
        "simulate", "--duration-s", "10", "--encoder-sign", "-1", "--encoder-latency-s", "0.02",
        "--axis-tilt-y-arcsec", "15", "--out", out,
    )  # fmt: skip
    assert r.rc == 0, r.err
    log = read_log(out)
    assert log.meta["encoder"]["sign"] == -1 and log.meta["encoder"]["latency_s"] == 0.02
    assert log.meta["axis_tilt_arcsec"] == {"x": 0.0, "y": 15.0}
    cmd = log.meta["command"]
    assert "--encoder-sign -1" in cmd and "--axis-tilt-y-arcsec 15.0" in cmd
    assert "--encoder-scale" not in cmd  # defaults are left out, as before


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (("--encoder-scale", "0"), "encoder_scale: expected a finite factor > 0"),
        (("--encoder-latency-s", "11"), "encoder_latency_s"),
        (("--encoder-lsb-arcsec", "-1"), "encoder_lsb_arcsec"),
        (("--encoder-sign", "2"), "--encoder-sign"),
        (("--axis-tilt-x-arcsec", "4000"), "axis_tilt_x_arcsec"),
        (("--axis-tilt-y-arcsec", "nan"), "--axis-tilt-y-arcsec"),
    ],
)
def test_cli_bad_faults(cli, tmp_path: Path, args: tuple[str, ...], needle: str) -> None:
    out = tmp_path / "o"
    out.mkdir()
    r = cli("simulate", "--duration-s", "5", *args, "--out", out / "x.csv")
    assert_user_error(r, needle)
    assert no_files_left(out)


def test_python_api_bad_faults_name_their_field() -> None:
    from rotalign._errors import ConfigError

    with pytest.raises(ConfigError, match="^encoder_sign: expected"):
        EncoderErrors(sign=0)
    with pytest.raises(ConfigError, match="^encoder_offset_arcsec: expected a finite"):
        EncoderErrors(offset_arcsec=math.inf)
    with pytest.raises(ConfigError, match=r"^axis_tilt_arcsec: expected \(x, y\)"):
        simulate("improved", axis_tilt_arcsec=(1.0, 2.0, 3.0), duration_s=5.0)  # type: ignore[arg-type]
