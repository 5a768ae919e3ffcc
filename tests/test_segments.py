"""Issue #14: the segment reader tells a turntable move or a stall from carrier motion.

On a carrier pitched 1 deg a 180 deg move swings the x/y specific force by 2 g sin 1 deg
(0.34 m/s^2), a thousand times the burst floor; turned back by the z-gyro angle it is constant,
so a clean move, a stall half-way and a late start must give no ``disturbance``. A real carrier
motion, tilt or yaw, of the size the floors are set for must still be found, at its time.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from rotalign.io import ImuLog
from rotalign.readers.segments import find_segments
from rotalign.sim import simulate


def found(log: ImuLog) -> dict[str, dict[str, object]]:
    return {w.code: w.values for w in find_segments(log)}


def sim(scheme: str | Path, sensor: str, seed: int = 3, duration: float = 480.0) -> ImuLog:
    return simulate(
        scheme,
        lat_deg=45.0,
        duration_s=duration,
        sensor=sensor,
        seed=seed,
        pitch_deg=1.0,
        roll_deg=0.5,
        heading_deg=20.0,
    )


@pytest.mark.parametrize("sensor", ["mems", "paper", "rlg"])
def test_a_clean_two_position_move_on_a_pitched_carrier_is_no_disturbance(sensor: str) -> None:
    got = found(sim("two-position", sensor))
    assert "disturbance" not in got, got
    seg = got["segments"]
    assert len(seg["still_s"]) == 2 and len(seg["turning_s"]) == 1  # type: ignore[arg-type]


SCHEDULES = {
    # The table stalls for 3 s half-way through its move, then finishes it.
    "stall": "steps = [{dwell_s = 200.0}, {move_deg = 90.0}, {dwell_s = 3.0}, "
    "{move_deg = 90.0}, {dwell_s = 400.0}]",
    # The table starts 300 s into the log, then turns back and forth.
    "late_start": "steps = [{dwell_s = 300.0}, {move_deg = 180.0}, {dwell_s = 60.0}, "
    "{move_deg = -180.0}, {dwell_s = 400.0}]",
}


@pytest.mark.parametrize("name", sorted(SCHEDULES))
def test_a_stall_or_a_late_start_is_no_disturbance(name: str, tmp_path: Path) -> None:
    path = tmp_path / f"{name}.toml"
    path.write_text(f'name = "{name}"\nrepeat = false\n{SCHEDULES[name]}\n')
    for sensor in ("mems", "rlg"):
        got = found(sim(path, sensor))
        assert "disturbance" not in got, (sensor, got)


def test_a_carrier_yaw_while_the_table_stands_is_found() -> None:
    # The carrier turns 0.5 deg in yaw over 2 s at 100 s (4.4e-3 rad/s, 20 times the floor):
    # the z gyro sees it, the encoder (the IMU against the carrier) does not.
    log = sim("two-position", "paper")
    dth = log.dtheta.copy()
    sel = (log.t > 100.0) & (log.t <= 102.0)
    dth[sel, 2] += np.radians(0.5) / np.count_nonzero(sel)
    got = found(replace(log, dtheta=dth))
    assert "disturbance" in got
    spans = got["disturbance"]["bursts_s"]
    assert all(98.0 <= a and b <= 104.0 for a, b in spans) and spans, spans  # type: ignore[union-attr]


def test_a_carrier_rocking_during_a_move_is_still_found() -> None:
    # A 2 s rock of the carrier (0.5 m/s^2 and 1 mrad/s rms, the corpus burst) inside the move.
    log = sim("two-position", "paper")
    rng = np.random.default_rng(14)
    mid = 0.5 * (log.t[0] + log.t[-1])
    sel = (log.t > mid - 1.0) & (log.t <= mid + 1.0)
    h = float(log.t[1] - log.t[0])
    dv, dth = log.dv.copy(), log.dtheta.copy()
    dv[sel] += rng.standard_normal((int(sel.sum()), 3)) * 0.5 * h
    dth[sel] += rng.standard_normal((int(sel.sum()), 3)) * 1e-3 * h
    got = found(replace(log, dv=dv, dtheta=dth))
    assert "disturbance" in got
    spans = got["disturbance"]["bursts_s"]
    assert any(a <= mid + 1.0 and b >= mid - 1.0 for a, b in spans), spans  # type: ignore[union-attr]


def test_the_sparse_unwrap_is_numpys_bit_for_bit() -> None:
    # Random walks of every step size wrapped into [0, 2 pi) or (-2 pi, 0], with steps of
    # steps of exactly pi and +-3 pi planted (numpy's tie rule), against np.unwrap as the reference.
    from rotalign.readers.segments import _unwrap

    rng = np.random.default_rng(14)
    for step in (0.01, 1.0, 3.0, 10.0):
        for sign in (1.0, -1.0):
            x = sign * np.mod(np.cumsum(rng.normal(0.0, step, 2000)), 2.0 * np.pi)
            k = rng.integers(0, 1998, 6)
            x[k + 1] = x[k] + np.array([1.0, 3.0, -3.0, 1.0, 3.0, -3.0]) * np.pi
            assert np.array_equal(_unwrap(x).view(np.int64), np.unwrap(x).view(np.int64))
