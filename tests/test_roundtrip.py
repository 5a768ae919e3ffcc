"""Log files: bit-exact round trips, PSINS alias header, metadata, same seed -> same bytes."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import pytest

from conftest import DATA
from rotalign import ImuLog, read_log, simulate, validate_log, write_log


def _bits(a: np.ndarray) -> np.ndarray:
    return np.ascontiguousarray(a, dtype=np.float64).view(np.uint64)


def _awkward(n: int = 5000, seed: int = 3) -> ImuLog:
    rng = np.random.default_rng(seed)
    # Random bit patterns cover every exponent; add the classic hard cases by hand.
    raw = rng.integers(0, 2**63, size=(n, 7), dtype=np.uint64).view(np.float64)
    raw[~np.isfinite(raw)] = 1.0
    raw[:8, 1] = [0.0, -0.0, 5e-324, 0.1, 1e22, 2.2250738585072014e-308, 1 / 3, 1e-7]
    return ImuLog(
        t=np.cumsum(np.full(n, 0.01)),
        dtheta=raw[:, 1:4],
        dv=raw[:, 4:7],
        theta=raw[:, 0],
        meta={"seed": 11, "note": "x = y", "nested": {"a": [1, 2]}},
    )


@pytest.mark.parametrize("suffix", [".csv", ".npz"])
def test_round_trip_is_bit_exact(tmp_path: Path, suffix: str) -> None:
    log = _awkward()
    p = write_log(tmp_path / f"log{suffix}", log)
    back = read_log(p)
    for name in ("t", "dtheta", "dv", "theta"):
        assert np.array_equal(_bits(getattr(back, name)), _bits(getattr(log, name))), name
    assert back.meta == log.meta
    # Writing what was read gives the same bytes.
    q = write_log(tmp_path / f"again{suffix}", back)
    assert q.read_bytes() == p.read_bytes()


def test_no_theta_column_round_trip(tmp_path: Path) -> None:
    log = _awkward(100)
    log = ImuLog(t=log.t, dtheta=log.dtheta, dv=log.dv)
    back = read_log(write_log(tmp_path / "x.csv", log))
    assert back.theta is None
    assert (tmp_path / "x.csv").read_text().splitlines()[0] == "t,dthx,dthy,dthz,dvx,dvy,dvz"


def test_psins_alias_header_reads_the_psins_excerpt() -> None:
    p = DATA / "psins_head.csv"
    log = read_log(p)
    # Independent reference: Python's csv module and float() (correctly rounded) on the text.
    with p.open() as fh:
        rows = list(csv.reader(fh))
    assert rows[0] == ["t", "wx", "wy", "wz", "vx", "vy", "vz"]
    ref = np.array([[float(x) for x in r] for r in rows[1:]])
    assert len(log) == 199
    assert np.array_equal(log.t, ref[:, 0])
    assert np.array_equal(log.dtheta, ref[:, 1:4])
    assert np.array_equal(log.dv, ref[:, 4:7])
    assert log.theta is None
    # Physics of the excerpt: 100 Hz, and a still carrier at 39.9 N, 50 m sees |f| = g =
    # 9.80146 m/s^2 (PSINS's gravity); accel bias 20 ug and 1 ug/sqrt(Hz) noise
    # move the 2 s mean by < 1e-3 m/s^2.
    assert np.allclose(np.diff(log.t), 0.01, rtol=0, atol=1e-12)
    f = np.linalg.norm(log.dv, axis=1) / 0.01
    assert abs(f.mean() - 9.8014553710) < 1e-3
    validate_log(log, min_duration_s=1.0)


def test_write_is_atomic_and_leaves_no_temp_file(tmp_path: Path) -> None:
    log = _awkward(50)
    p = tmp_path / "x.csv"
    p.write_text("old content")
    bad = ImuLog(t=log.t, dtheta=log.dtheta, dv=log.dv.copy())
    bad.dv[3, 0] = np.inf
    with pytest.raises(ValueError, match="sample 3: dvx is inf"):
        write_log(p, bad)
    assert p.read_text() == "old content"
    assert sorted(x.name for x in tmp_path.iterdir()) == ["x.csv"]
    # A successful write has ordinary permissions (0666 less the umask), not mkstemp's 0600.
    import os
    import stat

    mask = os.umask(0o022)
    os.umask(mask)
    write_log(p, log)
    assert stat.S_IMODE(p.stat().st_mode) == 0o666 & ~mask


def _sim(cli, out: Path, seed: int, sensor: str = "paper") -> Path:
    r = cli(
        "simulate",
        "--scheme",
        "improved",
        "--rate-dps",
        "18",
        "--dwell-s",
        "1",
        "--duration-s",
        "30",
        "--imu-rate-hz",
        "100",
        "--lat-deg",
        "39.9",
        "--heading-deg",
        "30",
        "--pitch-deg",
        "0.5",
        "--roll-deg",
        "-0.3",
        "--sensor",
        sensor,
        "--seed",
        str(seed),
        "--out",
        out,
    )
    assert r.rc == 0, r.err
    return out


def test_same_seed_gives_byte_identical_files(cli, tmp_path: Path) -> None:
    (tmp_path / "a").mkdir()
    (tmp_path / "b").mkdir()
    a = _sim(cli, tmp_path / "a" / "log.csv", seed=5)
    b = _sim(cli, tmp_path / "b" / "log.csv", seed=5)
    assert a.read_bytes() == b.read_bytes()
    na = _sim(cli, tmp_path / "a" / "log.npz", seed=5)
    nb = _sim(cli, tmp_path / "b" / "log.npz", seed=5)
    assert na.read_bytes() == nb.read_bytes()
    log = read_log(a)
    assert log.meta["seed"] == 5
    assert log.meta["command"].startswith("rotalign simulate --scheme improved")
    assert "--seed 5" in log.meta["command"]
    assert log.theta is not None


def test_different_seeds_give_different_noise(tmp_path: Path) -> None:
    a = simulate("improved", duration_s=30.0, sensor="paper", seed=1)
    b = simulate("improved", duration_s=30.0, sensor="paper", seed=2)
    ideal = simulate("improved", duration_s=30.0, sensor="ideal", seed=1)
    # The paper set has white noise on both triads: a seed changes every noisy sample.
    assert not np.array_equal(a.dtheta, ideal.dtheta)
    assert not np.array_equal(a.dtheta, b.dtheta)
    assert np.mean(a.dtheta != b.dtheta) > 0.99
    assert not np.array_equal(a.dv, b.dv)
