"""Issue #18 item 6: the refusals and notes a user reads about the input, read as a user does.

Each case writes a log the way a user's logger would (rates in deg/s and g behind ``--columns``,
increments in deg, a float32 time column, a down-pointing z axis), runs the command line, and
checks the one line it prints; where it advises an option, the option is followed and the next
run must get past that refusal (the advice is tested by following it).
"""

from __future__ import annotations

import json
import shlex
from collections.abc import Callable
from functools import cache
from pathlib import Path

import numpy as np

from conftest import Run, assert_user_error
from rotalign.io import ImuLog
from rotalign.sim import simulate
from rotalign.units import DEG, STANDARD_GRAVITY

LAT = ("--lat-deg", "39.9")
RATE_COLUMNS = ("--columns", "t=time,wx=gx,wy=gy,wz=gz,fx=ax,fy=ay,fz=az,theta=enc")


@cache
def _log() -> ImuLog:
    # 120 s of the improved scheme (18 deg/s): enough for every check, cheap to align.
    return simulate("improved", lat_deg=39.9, duration_s=120.0, sensor="paper", seed=5)


def _write(path: Path, header: str, rows: np.ndarray, t_fmt: Callable[[float], str] = repr) -> Path:
    with path.open("w") as fh:
        fh.write(header + "\n")
        for row in rows:
            fh.write(",".join([t_fmt(float(row[0]))] + [repr(float(x)) for x in row[1:]]) + "\n")
    return path


def _rates_deg_s_and_g(path: Path) -> Path:
    log = _log()
    h = np.diff(log.t, prepend=log.t[0] - (log.t[1] - log.t[0]))[:, None]
    w_dps = log.dtheta / h / DEG
    f_g = log.dv / h / STANDARD_GRAVITY
    assert log.theta is not None
    rows = np.column_stack([log.t, w_dps, f_g, log.theta])
    return _write(path, "time,gx,gy,gz,ax,ay,az,enc", rows)


def _advised(message: str, option: str) -> list[str]:
    """The ``option VALUE`` a message advises ("... use --gyro-units deg/s")."""
    return [option, shlex.split(message.split(f"use {option} ")[1])[0]]


def test_rate_columns_in_deg_s_and_g_are_named_and_the_advice_works(
    cli: Callable[..., Run], tmp_path: Path
) -> None:
    log = _rates_deg_s_and_g(tmp_path / "rates.csv")
    # 18 deg/s read as rad/s is 1031 deg/s, above the 1000 deg/s a turntable reaches: the
    # refusal must speak of the rate columns the user mapped, not of "dthx..dthz increments".
    first = assert_user_error(cli("align", log, *RATE_COLUMNS, *LAT), "wx..wz", "rad/s")
    assert "dthx" not in first
    gyro = _advised(first, "--gyro-units")
    assert gyro == ["--gyro-units", "deg/s"]
    # Specific force in g read as m/s^2 has a mean |f| of 1.0 against 9.78-9.83: the g it is.
    second = assert_user_error(cli("align", log, *RATE_COLUMNS, *LAT, *gyro), "fx..fz", "m/s2")
    assert "dvx" not in second
    accel = _advised(second, "--accel-units")
    assert accel == ["--accel-units", "g"]
    done = cli("align", log, *RATE_COLUMNS, *LAT, *gyro, *accel)
    assert done.rc == 0, done.err


def test_increments_in_degrees_name_the_increment_unit(
    cli: Callable[..., Run], tmp_path: Path
) -> None:
    log = _log()
    assert log.theta is not None
    rows = np.column_stack([log.t, log.dtheta / DEG, log.dv, log.theta])
    path = _write(tmp_path / "deg.csv", "t,dthx,dthy,dthz,dvx,dvy,dvz,theta", rows)
    # 0.18 deg per 10 ms sample read as rad is 1031 deg/s; the same kind (increments) is
    # advised, never a rate unit, which would need a different --columns.
    message = assert_user_error(cli("align", path, *LAT), "dthx..dthz", "read as rad")
    assert _advised(message, "--gyro-units") == ["--gyro-units", "deg"]
    assert cli("align", path, *LAT, "--gyro-units", "deg").rc == 0


def test_a_float32_time_column_is_named_and_times_print_without_binary_noise(
    cli: Callable[..., Run], tmp_path: Path
) -> None:
    log = _log()
    assert log.theta is not None
    # A logger that keeps t as float32 seconds since power-on: at 3e5 s its resolution is
    # 2^-5 = 0.03125 s, coarser than the 0.01 s interval, so stamps repeat.
    t32 = (log.t + 3.0e5).astype(np.float32).astype(float)
    rows = np.column_stack([t32, log.dtheta, log.dv, log.theta])
    path = _write(tmp_path / "f32.csv", "t,dthx,dthy,dthz,dvx,dvy,dvz,theta", rows)
    message = assert_user_error(cli("align", path, *LAT), "duplicated timestamp", "float32")
    assert "0.0312 s" in message
    # A stamp written from a decimal (3.53) prints as 3.53, not as its binary 3.5300000000000002.
    t = log.t.copy()
    t[353] = t[352]
    rows = np.column_stack([t, log.dtheta, log.dv, log.theta])
    path = _write(tmp_path / "dup.csv", "t,dthx,dthy,dthz,dvx,dvy,dvz,theta", rows)
    message = assert_user_error(cli("align", path, *LAT), "duplicated timestamp")
    stamp = message.split("t = ")[1].split(" s")[0]
    # Sample 352 ends at 353 intervals of 0.01 s: 3.53 s to 15 digits, whatever its last bit.
    assert stamp == "3.53", stamp
    assert "is a float32 value" not in message


def test_a_down_z_axis_names_the_encoder_reversal_only_when_the_sense_disagrees(
    cli: Callable[..., Run], tmp_path: Path
) -> None:
    log = _log()
    assert log.theta is not None
    # Sensor axes x=R, y=B, z=D: the IMU turned 180 deg about x. The table's encoder still
    # counts counter-clockwise seen from above, so the reversal the down axis implies is wrong.
    flip = np.diag([1.0, -1.0, -1.0])
    header = "t,dthx,dthy,dthz,dvx,dvy,dvz,theta"
    ccw = _write(
        tmp_path / "ccw.csv",
        header,
        np.column_stack([log.t, log.dtheta @ flip, log.dv @ flip, log.theta]),
    )
    axes = ("--imu-axes", "x=R,y=B,z=D")
    r = cli("align", ccw, *LAT, *axes)
    assert r.rc == 0, r.err
    assert "encoder_sense" in r.err and "theta_reversed" in r.err
    reversal = next(line for line in r.err_lines if "theta_reversed" in line)
    assert reversal.endswith("add --theta-sign -1")
    followed = cli("align", ccw, *LAT, *axes, "--theta-sign", "-1")
    assert followed.rc == 0 and "warning" not in followed.err, followed.err
    # An encoder that does count about the down axis is read right: no note at all.
    cw = _write(
        tmp_path / "cw.csv",
        header,
        np.column_stack([log.t, log.dtheta @ flip, log.dv @ flip, -log.theta]),
    )
    quiet = cli("align", cw, *LAT, *axes)
    assert quiet.rc == 0 and "warning" not in quiet.err, quiet.err


def _axis_warning(r: Run) -> str:
    assert r.rc == 0, r.err
    return next(line for line in r.err_lines if "axis_not_up" in line)


def test_axis_not_up_names_the_mapping_that_disagrees_and_each_advice_works(
    cli: Callable[..., Run], tmp_path: Path
) -> None:
    log = _log()
    assert log.theta is not None
    header = "t,dthx,dthy,dthz,dvx,dvy,dvz,theta"

    def write(name: str, dtheta: np.ndarray, dv: np.ndarray, theta: np.ndarray) -> Path:
        return _write(tmp_path / name, header, np.column_stack([log.t, dtheta, dv, theta]))

    # FRD read as RFU: both triads see z down and the table turning about z: the FRD shorthand.
    frd = np.array([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]])
    path = write("frd.csv", log.dtheta @ frd.T, log.dv @ frd.T, -log.theta)
    message = _axis_warning(cli("align", path, *LAT))
    assert message.endswith("use --imu-frame frd") and "--accel-axes" not in message
    followed = cli("align", path, *LAT, "--imu-frame", "frd")
    assert followed.rc == 0 and "axis_not_up" not in followed.err, followed.err
    # Only the accelerometers in other axes (x=R, y=U, z=B): the gyros still turn about z,
    # so the accelerometer mapping is named, not FRD.
    accel = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -1.0, 0.0]])
    path = write("accel.csv", log.dtheta, log.dv @ accel.T, log.theta)
    message = _axis_warning(cli("align", path, *LAT))
    assert "--accel-axes" in message and "frd" not in message
    followed = cli("align", path, *LAT, "--accel-axes", "x=R,y=U,z=B")
    assert followed.rc == 0 and "axis_not_up" not in followed.err, followed.err
    # Both triads with their up axis on x (axes cycled): neither sees z, the up axis is named.
    path = write("cycled.csv", log.dtheta[:, [2, 0, 1]], log.dv[:, [2, 0, 1]], log.theta)
    message = _axis_warning(cli("align", path, *LAT))
    assert message.endswith("map it to U with --imu-axes")
    followed = cli("align", path, *LAT, "--imu-axes", "x=U,y=R,z=F")
    assert followed.rc == 0 and "axis_not_up" not in followed.err, followed.err


def test_the_truth_is_judged_at_the_window_end_not_at_the_log_end(
    cli: Callable[..., Run], tmp_path: Path
) -> None:
    # The simulator records the truth at the log's last sample. A window that ends earlier
    # (--end-s) turns the IMU by another angle there: judged against the last sample it read
    # as an error of the turn in between (tens of degrees), a false "error against the truth".
    # On a still carrier the carrier attitude holds at any time and theta gives the IMU's.
    path = tmp_path / "sim.csv"
    assert cli("simulate", "--sensor", "paper", "--duration-s", "240", "--out", path).rc == 0
    out = tmp_path / "cut.json"
    r = cli("align", path, *LAT, "--sensor", "paper", "--end-s", "150.005", "--json", out)
    assert r.rc == 0, r.err
    truth = json.loads(out.read_text())["truth"]
    for frame in ("imu", "carrier"):
        # One seed at 4 sigma (a miss has probability 6e-5 for an honest sigma).
        assert abs(truth[frame]["heading"]["error_over_sigma"]) < 4.0, truth[frame]
    # On a swaying carrier the attitude at the window's end is not recorded: no truth block.
    sea = tmp_path / "sea.csv"
    assert (
        cli(
            "simulate", "--sensor", "paper", "--sea", "calm", "--duration-s", "240", "--out", sea
        ).rc
        == 0
    )
    out = tmp_path / "sea.json"
    assert cli("align", sea, *LAT, "--sensor", "paper", "--end-s", "200", "--json", out).rc == 0
    assert "truth" not in json.loads(out.read_text())
