"""The result JSON: input record, estimates in the user's axes, error against the truth."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

import rotalign
from rotalign.readers.axes import parse_axes
from rotalign.truth import imu_attitude_deg


@pytest.fixture(scope="module")
def sim(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, rotalign.ImuLog]:
    log = rotalign.simulate(
        "improved",
        lat_deg=39.9,
        heading_deg=30.0,
        pitch_deg=0.2,
        roll_deg=-0.1,
        rate_hz=20.0,
        duration_s=120.0,
        sensor="paper",
        seed=3,
    )
    path = tmp_path_factory.mktemp("json") / "LOG.csv"
    rotalign.write_log(path, log)
    return path, log


def _align_json(cli, path: Path, tmp: Path, *args: str) -> dict:
    out = tmp / "r.json"
    r = cli("align", path, "--lat-deg", "39.9", "--json", out, *args)
    assert r.rc == 0, r.err
    return json.loads(out.read_text())


def test_input_record(cli, sim, tmp_path: Path) -> None:
    d = _align_json(cli, sim[0], tmp_path)
    assert d["input"]["format"] == "csv"
    assert d["input"]["file"] == str(sim[0])
    assert d["input"]["frame"]["imu_frame"] == "rfu"
    assert d["input"]["frame"]["rfu_from_user"] == np.eye(3).tolist()
    assert d["input"]["units"] == {"time": "s", "gyro": "rad", "accel": "m/s", "theta": "rad"}


def test_estimates_in_the_users_axes_of_an_frd_log(cli, sim, tmp_path: Path) -> None:
    path, log = sim
    # The same samples written in forward-right-down axes (x front, y right, z down; the
    # encoder clockwise): v_frd = M^T v_rfu with M the FRD -> RFU rotation.
    m = parse_axes("frd").to_imu
    frd = rotalign.ImuLog(
        t=log.t, dtheta=log.dtheta @ m, dv=log.dv @ m, theta=-log.theta, meta=log.meta
    )
    frd_path = tmp_path / "frd.csv"
    rotalign.write_log(frd_path, frd)
    d_rfu = _align_json(cli, path, tmp_path)
    d_frd = _align_json(cli, frd_path, tmp_path, "--imu-frame", "frd")
    assert d_frd["input"]["frame"]["axes"] == {"x": "front", "y": "right", "z": "down"}
    assert d_frd["input"]["frame"]["theta_sign"] == -1.0
    for name in ("gyro_bias_dph", "accel_bias_ug"):
        x, y, z = d_rfu["estimates"][name]["value"]
        sx, sy, sz = d_rfu["estimates"][name]["sigma"]
        user = d_frd["estimates_user_axes"][name]
        # front = y_rfu, right = x_rfu, down = -z_rfu; a signed permutation keeps each sigma.
        # The conversion multiplies by 0 and +-1 only, so both runs see the same numbers up to
        # the CSV round trip (exact): agreement to 1e-9 relative.
        np.testing.assert_allclose(user["value"], [y, x, -z], rtol=1e-9, atol=1e-12)
        np.testing.assert_allclose(user["sigma"], [sy, sx, sz], rtol=1e-9)


def test_truth_error_of_an_ideal_log(cli, tmp_path: Path) -> None:
    # An ideal sensor: no noise, no bias, exact increments. The only errors left are the
    # strapdown integration (well under 0.01") and the unconverged rest of the coarse error,
    # far below the filter's 1-sigma: the truth error must be < 1" on every angle.
    log = rotalign.simulate(
        "improved", lat_deg=39.9, heading_deg=30.0, pitch_deg=0.2, roll_deg=-0.1,
        rate_hz=20.0, duration_s=120.0, sensor="ideal", seed=3,
    )  # fmt: skip
    path = tmp_path / "ideal.csv"
    rotalign.write_log(path, log)
    d = _align_json(cli, path, tmp_path, "--sensor", "ideal")
    truth = d["truth"]
    assert truth["carrier"]["heading"]["true_deg"] == 30.0
    for frame in ("imu", "carrier"):
        for angle in ("heading", "pitch", "roll"):
            assert abs(truth[frame][angle]["error_arcsec"]) < 1.0, (frame, angle)
    # Estimate minus truth, recomputed from the JSON's own estimate (heading wrapped).
    e = (d["carrier"]["heading_deg"] - 30.0) * 3600.0
    assert truth["carrier"]["heading"]["error_arcsec"] == pytest.approx(e, abs=1e-6)


def test_truth_is_printed(cli, sim) -> None:
    r = cli("align", sim[0], "--lat-deg", "39.9")
    assert r.rc == 0, r.err
    assert "error against the simulation truth (carrier): heading " in r.out


def test_no_truth_for_a_log_without_it(cli, sim, tmp_path: Path) -> None:
    _, log = sim
    bare = rotalign.ImuLog(t=log.t, dtheta=log.dtheta, dv=log.dv, theta=log.theta, meta={})
    path = tmp_path / "bare.npz"
    rotalign.write_log(path, bare)
    d = _align_json(cli, path, tmp_path)
    assert "truth" not in d
    assert d["input"]["format"] == "npz"


def test_imu_attitude_closed_forms() -> None:
    # Level carrier: the IMU heading is the carrier's minus theta (C_p^b = Rz(theta), CCW).
    h, p, r = imu_attitude_deg((30.0, 0.0, 0.0), np.radians(40.0))
    assert (h, p, r) == pytest.approx((350.0, 0.0, 0.0), abs=1e-9)
    # Turned by 90 deg, the IMU's front axis is the carrier's left: its pitch is the carrier's
    # roll, its roll 0 (C_p^n row "up" = [0, sin r, cos r]).
    h, p, r = imu_attitude_deg((30.0, 0.0, 1.0), np.pi / 2)
    assert (h, p, r) == pytest.approx((300.0, 1.0, 0.0), abs=1e-9)
