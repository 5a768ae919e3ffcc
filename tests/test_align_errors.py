"""Bad input to `rotalign align`: one line, exit 2, the field named, never a JSON file."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from conftest import assert_user_error, no_files_left
from rotalign.io import ImuLog, write_log
from rotalign.sim import simulate


@pytest.fixture(scope="module")
def good() -> ImuLog:
    return simulate("improved", lat_deg=39.9, duration_s=60.0, sensor="paper", seed=5)


def _write(tmp_path: Path, log: ImuLog, name: str = "log.npz") -> Path:
    p = tmp_path / "in" / name
    p.parent.mkdir(exist_ok=True)
    write_log(p, log)
    return p


def _align(cli, tmp_path: Path, log_path: Path, *extra: str):
    out = tmp_path / "out"
    out.mkdir(exist_ok=True)
    r = cli("align", log_path, "--lat-deg", "39.9", "--json", out / "r.json", *extra)
    assert no_files_left(out), "a JSON was written for a failed alignment"
    return r


def _with(log: ImuLog, **arrays: np.ndarray) -> ImuLog:
    d = {"t": log.t, "dtheta": log.dtheta, "dv": log.dv, "theta": log.theta}
    d.update(arrays)
    return ImuLog(**d, meta=log.meta, source="x")


def test_non_monotonic_timestamps(cli, tmp_path: Path, good: ImuLog) -> None:
    t = good.t.copy()
    t[100], t[101] = t[101], t[100]
    assert_user_error(
        _align(cli, tmp_path, _write(tmp_path, _with(good, t=t))), "row 101", "increasing"
    )


def test_duplicated_timestamps(cli, tmp_path: Path, good: ImuLog) -> None:
    t = good.t.copy()
    t[200] = t[199]
    assert_user_error(
        _align(cli, tmp_path, _write(tmp_path, _with(good, t=t))), "duplicated timestamp"
    )


def test_gap(cli, tmp_path: Path, good: ImuLog) -> None:
    keep = np.r_[0:1000, 1050 : len(good)]
    log = ImuLog(
        t=good.t[keep],
        dtheta=good.dtheta[keep],
        dv=good.dv[keep],
        theta=good.theta[keep],
        meta={},
        source="x",
    )
    assert_user_error(_align(cli, tmp_path, _write(tmp_path, log)), "gap")


@pytest.mark.parametrize("bad", [np.nan, np.inf])
def test_nan_and_inf(cli, tmp_path: Path, good: ImuLog, bad: float) -> None:
    dv = good.dv.copy()
    dv[300, 1] = bad
    assert_user_error(_align(cli, tmp_path, _write(tmp_path, _with(good, dv=dv))), "dvy", "finite")


def test_rate_far_beyond_a_turntable(cli, tmp_path: Path, good: ImuLog) -> None:
    dth = good.dtheta.copy()
    dth[400, 2] = np.radians(5000.0) * 0.01  # 5000 deg/s for one sample
    assert_user_error(_align(cli, tmp_path, _write(tmp_path, _with(good, dtheta=dth))), "deg/s")


def test_specific_force_far_from_g(cli, tmp_path: Path, good: ImuLog) -> None:
    # Increments given in g instead of m/s (a unit mistake): mean |f| ~ 1 m/s^2.
    assert_user_error(
        _align(cli, tmp_path, _write(tmp_path, _with(good, dv=good.dv / 9.80665))), "|f|"
    )


def test_too_short(cli, tmp_path: Path, good: ImuLog) -> None:
    n = 500  # 5 s at 100 Hz
    log = ImuLog(
        t=good.t[:n],
        dtheta=good.dtheta[:n],
        dv=good.dv[:n],
        theta=good.theta[:n],
        meta={},
        source="x",
    )
    assert_user_error(_align(cli, tmp_path, _write(tmp_path, log)), "expected at least")


def test_encoder_aid_without_theta(cli, tmp_path: Path, good: ImuLog) -> None:
    bare = _write(tmp_path, _with(good, theta=None))
    line = assert_user_error(
        _align(cli, tmp_path, bare, "--encoder", "heading"), "encoder", "theta"
    )
    assert "--encoder off" in line


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (("--passes", "2"), "--passes: expected an odd integer"),
        (("--states", "warp_drive"), "--states: expected names among"),
        (("--kf-dt-s", "0"), "--kf-dt-s: expected a finite number > 0"),
        (("--arw-dpsh", "-1"), "--arw-dpsh: expected one or three finite numbers >= 0"),
        (("--sensor", "nope.toml"), "nope.toml"),
    ],
)
def test_bad_options(cli, tmp_path: Path, good: ImuLog, args: tuple[str, ...], needle: str) -> None:
    assert_user_error(_align(cli, tmp_path, _write(tmp_path, good), *args), needle)


def test_missing_log_file_and_bad_latitude(cli, tmp_path: Path, good: ImuLog) -> None:
    assert_user_error(_align(cli, tmp_path, tmp_path / "none.csv"), "none.csv")
    p = _write(tmp_path, good)
    out = tmp_path / "o"
    out.mkdir()
    r = cli("align", p, "--lat-deg", "nan", "--json", out / "r.json")
    assert_user_error(r, "--lat-deg", "finite")
    r = cli("align", p, "--lat-deg", "91", "--json", out / "r.json")
    assert_user_error(r, "lat")
    assert no_files_left(out)
