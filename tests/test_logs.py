"""Broken and implausible IMU logs: one-line errors with the file, line and expectation."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from rotalign import ImuLog, InputError, LogError, read_log, validate_log, write_log

HEADER = "t,dthx,dthy,dthz,dvx,dvy,dvz"


def _csv(tmp_path: Path, rows: list[str], name: str = "LOG.csv", comments: int = 1) -> Path:
    p = tmp_path / name
    p.write_text(
        "".join(f"# note {i}\n" for i in range(comments))
        + HEADER
        + "\n"
        + "".join(r + "\n" for r in rows)
    )
    return p


def _good_rows(n: int = 1200, dt: float = 0.01) -> list[str]:
    # A still, level IMU: dv_z = g*dt, tiny Earth-rate dtheta; 12 s at 100 Hz.
    return [f"{(k + 1) * dt!r},1e-7,5e-7,4e-7,0,0,{9.8 * dt!r}" for k in range(n)]


def _read_error(p: Path) -> str:
    with pytest.raises(InputError) as e:
        read_log(p)
    msg = str(e.value)
    assert "\n" not in msg
    return msg


def test_bad_number(tmp_path: Path) -> None:
    rows = _good_rows()
    rows[9] = "0.1,0,0,0,0,abc,0.098"
    p = _csv(tmp_path, rows)
    # Line = 1 comment + 1 header + 10th row.
    assert _read_error(p) == f"{p} line 12, column dvy: expected a number, got 'abc'"


def test_missing_column(tmp_path: Path) -> None:
    p = tmp_path / "LOG.csv"
    p.write_text("t,dthx,dthy,dthz,dvx,dvy\n0.01,0,0,0,0,0\n")
    assert _read_error(p) == (
        f"{p} line 1: missing column dvz (expected header t,dthx,dthy,dthz,dvx,dvy,dvz[,theta]; "
        "found columns t,dthx,dthy,dthz,dvx,dvy)"
    )


def test_short_row(tmp_path: Path) -> None:
    rows = _good_rows()
    rows[499] = "5.0,0,0,0,0,0"
    p = _csv(tmp_path, rows, comments=0)
    assert _read_error(p) == f"{p} line 501: expected 7 fields, got 6"


def test_nan_in_csv(tmp_path: Path) -> None:
    rows = _good_rows()
    rows[2] = "0.03,nan,0,0,0,0,0.098"
    p = _csv(tmp_path, rows, comments=2)
    assert _read_error(p) == f"{p} line 6, column dthx: expected a finite number, got 'nan'"


def test_duplicated_timestamp(tmp_path: Path) -> None:
    rows = _good_rows()
    rows[20] = rows[19]
    p = _csv(tmp_path, rows)
    log = read_log(p)
    with pytest.raises(LogError) as e:
        validate_log(log)
    # Row 20 sits on line 1 (comment) + 1 (header) + 21.
    assert str(e.value) == (
        f"{p} line 23: duplicated timestamp t = 0.2 s (expected strictly increasing t; "
        "a repeated record, or too few digits in the time column?)"
    )


def test_non_monotonic_timestamp(tmp_path: Path) -> None:
    rows = _good_rows()
    rows[100] = rows[100].replace("1.01,", "0.5,", 1)
    p = _csv(tmp_path, rows)
    with pytest.raises(LogError) as e:
        validate_log(read_log(p))
    assert str(e.value) == (
        f"{p} line 103: t = 0.5 s is before the previous sample's t = 1 s "
        "(expected strictly increasing t)"
    )


def test_gap(tmp_path: Path) -> None:
    rows = _good_rows()
    del rows[300:305]  # 5 samples lost: a 0.06 s interval where 0.01 s is the rule
    p = _csv(tmp_path, rows)
    with pytest.raises(LogError, match=r"line 303: gap of 0\.06 s before t = 3\.06 s"):
        validate_log(read_log(p))


def _log(n: int = 2000, dt: float = 0.01, **kw: np.ndarray) -> ImuLog:
    t = (np.arange(n) + 1) * dt
    dtheta = np.tile([1e-7, 5e-7, 4e-7], (n, 1))
    dv = np.tile([0.0, 0.0, 9.8 * dt], (n, 1))
    fields = {"t": t, "dtheta": dtheta, "dv": dv, **kw}
    return ImuLog(**fields, source="LOG.npz")


def test_nan_in_npz_names_the_row(tmp_path: Path) -> None:
    log = _log()
    log.dv[7, 1] = np.nan
    p = tmp_path / "LOG.npz"
    write_log(p, log)
    with pytest.raises(LogError) as e:
        validate_log(read_log(p))
    assert str(e.value) == f"{p} row 7, column dvy: expected a finite number, got nan"


def test_rates_in_degrees_are_implausible() -> None:
    # dtheta given in degrees for a 20 deg/s turn: 0.2 "rad" per 0.01 s = 1146 deg/s.
    log = _log()
    log.dtheta[50, 2] = 0.2
    with pytest.raises(LogError, match=r"LOG.npz row 50: \|omega\| = 1145\.9\d* deg/s"):
        validate_log(log)


def test_specific_force_in_g_is_implausible() -> None:
    # dv in g*s instead of m/s: mean |f| = 1.0 "m/s^2".
    log = _log()
    log.dv[:, 2] = 0.01
    with pytest.raises(LogError, match=r"LOG.npz: mean \|f\| = 1 m/s\^2 \(expected 9-10.6"):
        validate_log(log)


def test_single_shock_above_3g() -> None:
    log = _log()
    log.dv[10, 0] = 0.5  # 50 m/s^2 for one sample
    # |f| = sqrt(50^2 + 9.8^2) = 50.951 m/s^2 = 5.196 g0 (g0 = 9.80665), printed to 3 figures.
    with pytest.raises(LogError, match=r"LOG.npz row 10: \|f\| = 50\.951\d* m/s\^2 = 5\.2 g"):
        validate_log(log)


def test_too_short() -> None:
    with pytest.raises(LogError, match=r"LOG.npz: 500 samples over 5 s \(expected at least 100 "):
        validate_log(_log(n=500))
    with pytest.raises(LogError, match="50 samples"):
        validate_log(_log(n=50, dt=1.0))


def test_good_log_passes(tmp_path: Path) -> None:
    p = _csv(tmp_path, _good_rows())
    log = read_log(p)
    assert validate_log(log) is log
    assert len(log) == 1200
