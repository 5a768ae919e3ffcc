"""Issue #14: a user's mistakes named by their cause, and each advice followed.

Every case goes through the command line as a user runs it; the advice printed in the warning
is parsed and followed, and the second run must then be quiet and right within 5 sigma (the
corpus band: a Gaussian error exceeds it with probability 6e-7).
"""

from __future__ import annotations

import json
import shlex
from collections.abc import Callable
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from conftest import Run
from rotalign.io import ImuLog, write_log
from rotalign.sim import simulate

LAT = 45.0
FLIP_XY = np.diag([-1.0, -1.0, 1.0])


def _run(cli: Callable[..., Run], log: Path, out: Path, *extra: str) -> tuple[Run, dict[str, Any]]:
    r = cli("align", log, "--lat-deg", f"{LAT:g}", "--sensor", "paper", *extra, "--json", out)
    assert r.rc == 0, r.err
    return r, json.loads(out.read_text())


def _heading_error_arcsec(result: dict[str, Any], truth: dict[str, Any]) -> float:
    err = result["imu"]["heading_deg"] - truth["imu_end"]["heading_deg"]
    return ((err + 180.0) % 360.0 - 180.0) * 3600.0


def _advice(message: str, triad: str) -> list[str]:
    """The options the message advises for ``triad`` ("accelerometers" or "gyros")."""
    if triad == "accelerometers":
        return shlex.split(message.split("accelerometers ")[1].split(", or")[0])
    return shlex.split(message.split("gyros ")[1].split(" (")[0])


@pytest.mark.parametrize("scheme", ["improved", "two-position"])
@pytest.mark.parametrize("triad", ["accelerometers", "gyros"])
def test_triads_that_disagree_on_x_y_are_named_and_the_advice_works(
    cli: Callable[..., Run], tmp_path: Path, triad: str, scheme: str
) -> None:
    # Carrier pitched 0.8 deg, heading 0: the tilt lies along the Earth rate's horizontal part,
    # so negating x, y of one triad moves omega.u by 2 Omega cos L sin 0.8 deg: the latitude
    # by 2 cos^2 L sin 0.8 deg = 0.8 deg at 45 deg, 5.5 sigma of the two-position check's
    # 0.146 deg (its vertical share by GLS, the x/y share fitted with the Earth rate; before,
    # 0.57 deg: no detection) and 8 sigma of the improved scheme's (the 0.1 deg floor). Today
    # 179 deg / -1,960" off with sigma 48".
    log: ImuLog = simulate(
        scheme, lat_deg=LAT, duration_s=480.0, sensor="paper", seed=21, pitch_deg=0.8
    )
    if triad == "gyros":
        bad = replace(log, dtheta=log.dtheta @ FLIP_XY)
    else:
        bad = replace(log, dv=log.dv @ FLIP_XY)
    path = tmp_path / "flipped.csv"
    write_log(path, bad)
    r, d = _run(cli, path, tmp_path / "a.json")
    codes = [w["code"] for w in d["warnings"]]
    assert "imu_axes_mismatch" in codes, (codes, r.err)
    message = next(w["message"] for w in d["warnings"] if w["code"] == "imu_axes_mismatch")
    assert "--accel-axes" in message and "--imu-axes" in message
    truth = log.meta["truth"]
    # Followed, the advice for the triad really flipped gives a quiet, right answer.
    r2, d2 = _run(cli, path, tmp_path / "b.json", *_advice(message, triad))
    assert d2["warnings"] == [], d2["warnings"]
    err = _heading_error_arcsec(d2, truth)
    assert abs(err) <= 5.0 * d2["imu"]["heading_sigma_arcsec"], err


@pytest.mark.parametrize(
    ("scheme", "rate_dps"), [("static", None), ("improved", 9.0), ("continuous", 9.0)]
)
def test_gyros_in_degrees_read_as_radians_name_gyro_units_first(
    cli: Callable[..., Run], tmp_path: Path, scheme: str, rate_dps: float | None
) -> None:
    # Degrees read as radians: every rate 57.3 times too large (a 9 deg/s table reads 516 deg/s;
    # at 18 deg/s the reader refuses 1031 deg/s, naming the unit). The encoder runs at 1/57.3
    # of the z gyro and the Earth rate says no latitude: both consequences. The gyros' rate
    # against the Earth rate names the cause; following --gyro-units deg gives a quiet, right
    # answer.
    from rotalign.config import SchemeSpec

    spec = SchemeSpec(name=scheme, rate_dps=rate_dps)
    log = simulate(spec, lat_deg=LAT, duration_s=480.0, sensor="paper", seed=22)
    path = tmp_path / "deg.csv"
    write_log(path, replace(log, dtheta=np.degrees(log.dtheta)))
    r, d = _run(cli, path, tmp_path / "a.json")
    codes = [w["code"] for w in d["warnings"]]
    # The checks' findings it would cause are left out (the base detector, which sees the
    # 57-fold rates as a sway, may accompany it).
    assert "gyro_units" in codes, (codes, r.err)
    assert not {"encoder_units", "encoder_scale", "latitude_mismatch"} & set(codes), codes
    # Nor the tuning check, whose advice (an ARW 57 times the sensor's, read from the misread
    # rates) would be a second, wrong fix.
    assert "tuning_mismatch" not in codes, codes
    message = next(w["message"] for w in d["warnings"] if w["code"] == "gyro_units")
    assert "--gyro-units deg" in message
    r2, d2 = _run(cli, path, tmp_path / "b.json", "--gyro-units", "deg")
    assert d2["warnings"] == [], d2["warnings"]
    err = _heading_error_arcsec(d2, log.meta["truth"])
    assert abs(err) <= 5.0 * d2["imu"]["heading_sigma_arcsec"], err


def test_the_terminal_says_what_no_data_can_reveal(cli: Callable[..., Run], tmp_path: Path) -> None:
    # The IMU's yaw on its plate, a mapping turned about z and the encoder's zero leave every
    # sensor consistent: a 2 deg yaw on the plate is a 2 deg carrier heading error that no check
    # sees, so the output says so on every run (docs/guide.md, "What the terminal output says").
    log = simulate("improved", lat_deg=LAT, duration_s=120.0, sensor="paper", seed=23)
    path = tmp_path / "clean.csv"
    write_log(path, log)
    r, _ = _run(cli, path, tmp_path / "a.json")
    assert "not checkable from the data: the IMU's yaw on its plate" in r.out
    assert "the encoder's zero" in r.out


def test_a_held_encoder_is_named_and_the_advice_works(
    cli: Callable[..., Run], tmp_path: Path
) -> None:
    # An encoder read at 10 Hz on a 100 Hz log, held between readings: the carrier heading takes
    # the last reading, 9 samples stale at 18 deg/s (1.6 deg) while its sigma says 58". A shift
    # (--encoder-latency-s auto) leaves a staircase; ending the log where the table rests does
    # not. The improved scheme at 480 s ends mid-move.
    log = simulate("improved", lat_deg=LAT, duration_s=480.0, sensor="paper", seed=24)
    assert log.theta is not None
    held = replace(log, theta=log.theta[(np.arange(len(log)) // 10) * 10])
    path = tmp_path / "held.csv"
    write_log(path, held)
    r, d = _run(cli, path, tmp_path / "a.json")
    codes = [w["code"] for w in d["warnings"]]
    assert "encoder_held" in codes and "encoder_latency" not in codes, codes
    message = next(w["message"] for w in d["warnings"] if w["code"] == "encoder_held")
    assert "--encoder-latency-s" in message and "cannot undo" in message
    end = message.split("--end-s ")[1].split()[0]
    r2, d2 = _run(cli, path, tmp_path / "b.json", "--end-s", end)
    assert "encoder_held" not in [w["code"] for w in d2["warnings"]], d2["warnings"]
    truth = log.meta["truth"]["carrier"]["heading_deg"]
    err = ((d2["carrier"]["heading_deg"] - truth + 180.0) % 360.0 - 180.0) * 3600.0
    assert abs(err) <= 5.0 * d2["carrier"]["heading_sigma_arcsec"], err


@pytest.mark.parametrize("kind", ["lost", "repeated"])
def test_lost_or_repeated_records_are_found_and_the_advice_works(
    cli: Callable[..., Run], tmp_path: Path, kind: str
) -> None:
    # Five records lost (or repeated) under time stamps made from a counter: each shifts the z
    # gyro against the encoder by one sample's turn (0.18 deg at 18 deg/s, 100 Hz), which the
    # fit's residual shows as a step of that size at that instant. Today they read as an encoder
    # scale error; the carrier heading is ~800" off with a 58" sigma.
    log = simulate("improved", lat_deg=LAT, duration_s=480.0, sensor="paper", seed=25)
    rng = np.random.default_rng(25)
    at = np.sort(rng.choice(np.arange(15_000, len(log) - 1000), 5, replace=False))
    if kind == "lost":
        keep = np.ones(len(log), dtype=bool)
        keep[at] = False
        idx = np.flatnonzero(keep)
    else:
        idx = np.sort(np.concatenate([np.arange(len(log)), at]))[: len(log)]
    assert log.theta is not None
    bad = replace(
        log, t=log.t[: len(idx)], dtheta=log.dtheta[idx], dv=log.dv[idx], theta=log.theta[idx]
    )
    path = tmp_path / f"{kind}.csv"
    write_log(path, bad)
    r, d = _run(cli, path, tmp_path / "a.json")
    found = next((w for w in d["warnings"] if w["code"] == "records_lost"), None)
    assert found is not None, [w["code"] for w in d["warnings"]]
    assert found[kind] >= 3 and "encoder_scale" not in [w["code"] for w in d["warnings"]]
    # The first instant within a row (0.5 s) of the first edit.
    assert abs(found["first_s"] - log.t[at[0]]) <= 1.0, (found["first_s"], log.t[at[0]])
    end = found["message"].split("--end-s ")[1].split()[0]
    r2, d2 = _run(cli, path, tmp_path / "b.json", "--end-s", end)
    # Quiet (a shortened coarse window is information, not a warning of a fault).
    assert [w for w in d2["warnings"] if w["code"] != "short_window"] == [], d2["warnings"]
    truth = log.meta["truth"]["carrier"]["heading_deg"]
    err = ((d2["carrier"]["heading_deg"] - truth + 180.0) % 360.0 - 180.0) * 3600.0
    assert abs(err) <= 5.0 * d2["carrier"]["heading_sigma_arcsec"], err


@pytest.mark.parametrize("scheme", ["continuous", "improved"])
@pytest.mark.parametrize("run", [1, 5, 50])
def test_a_run_of_lost_records_is_counted_and_the_advice_works(
    cli: Callable[..., Run], tmp_path: Path, scheme: str, run: int
) -> None:
    # A run of m records lost at 240 s under counter time stamps: one row of the encoder fit
    # steps by m samples' turn (m x 0.18 deg at 18 deg/s, 100 Hz). Before, only a single-sample
    # step was counted: 50 lost on the improved scheme put the carrier heading 14,270" off at
    # sigma 121" with no warning at all. Whole multiples of one sample's turn give the count.
    log = simulate(scheme, lat_deg=LAT, duration_s=480.0, sensor="paper", seed=5)
    assert log.theta is not None
    keep = np.ones(len(log), dtype=bool)
    keep[24_000 : 24_000 + run] = False
    bad = replace(
        log,
        t=log.t[: int(keep.sum())],
        dtheta=log.dtheta[keep],
        dv=log.dv[keep],
        theta=log.theta[keep],
    )
    path = tmp_path / "lost.csv"
    write_log(path, bad)
    _, d = _run(cli, path, tmp_path / "a.json")
    found = next((w for w in d["warnings"] if w["code"] == "records_lost"), None)
    assert found is not None, [w["code"] for w in d["warnings"]]
    assert (found["lost"], found["repeated"]) == (run, 0)
    # One cause, one warning: the latitude the missing turn corrupts is not reported beside it.
    assert [w["code"] for w in d["warnings"]] == ["records_lost"]
    assert abs(found["first_s"] - log.t[24_000]) <= 0.02, found["first_s"]
    end = found["message"].split("--end-s ")[1].split()[0]
    _, d2 = _run(cli, path, tmp_path / "b.json", "--end-s", end)
    assert [w for w in d2["warnings"] if w["code"] != "short_window"] == [], d2["warnings"]
    truth = log.meta["truth"]["carrier"]["heading_deg"]
    err = ((d2["carrier"]["heading_deg"] - truth + 180.0) % 360.0 - 180.0) * 3600.0
    assert abs(err) <= 5.0 * d2["carrier"]["heading_sigma_arcsec"], err
