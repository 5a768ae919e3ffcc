"""Issue #14 (checks half): the checks before alignment hold on clean logs of every grade and
keep their power on the faults they name.

Each test runs the checks alone (``_core.integrity_checks``, no filter: ~0.05 s a log) on logs
of the simulator with a preset sensor, tuned by the same preset. Every check is a 5-sigma band,
so on clean data a false alarm has probability 6e-7 per check and a fixed seed that raises one
is a bug, not luck. The fault cases assert the estimate the check reports (ratio, latitude)
within 5 sigma of the value the fault implies.
"""

from __future__ import annotations

import math
from dataclasses import replace
from typing import Any

import numpy as np
import pytest

from rotalign import _core
from rotalign import units as u
from rotalign.align import AlignOptions, Tuning, core_config
from rotalign.encoder import EncoderCorrection, correct_encoder
from rotalign.integrity import from_finding
from rotalign.io import ImuLog
from rotalign.sim import EncoderErrors, simulate

OMEGA = 7.292115e-5  # Earth rate, rad/s (WGS-84)


def checks(log: ImuLog, lat_deg: float, sensor: str) -> dict[str, Any]:
    """Return the findings and diagnostics of the checks for ``log`` tuned by ``sensor``."""
    opts = AlignOptions().fitted_to(log.duration_s)[0]
    cfg, _ = core_config(lat_deg, 50.0, Tuning.from_sensor(sensor), opts, log.theta is not None)
    t_start = float(log.t[0] - (log.t[1] - log.t[0]))
    return _core.integrity_checks(log.t, log.dtheta, log.dv, log.theta, t_start, cfg)


def codes(r: dict[str, Any]) -> list[str]:
    return sorted(f["code"] for f in r["findings"])


def sim(sensor: str, scheme: str, lat: float, duration: float, seed: int, **kw: Any) -> ImuLog:
    # Headings spread with the seed: the Earth rate's leaks depend on it.
    return simulate(
        scheme,
        lat_deg=lat,
        duration_s=duration,
        sensor=sensor,
        seed=seed,
        heading_deg=37.0 * seed,
        **kw,
    )


@pytest.mark.parametrize("seed", range(8))
def test_rlg_two_position_at_70_deg_raises_nothing(seed: int) -> None:
    # One 180 deg move in 1800 s: the encoder fit's asymmetry and vertical-share columns are
    # nearly collinear with the scale (a one-way column). Today's fit gave -1.5e6 +- 8.7e11 and a
    # sense finding on its sign; the priors keep the ratio well posed: 1 within its sigma.
    log = sim("rlg", "two-position", 70.0, 1800.0, 500 + seed, pitch_deg=0.7, roll_deg=-0.4)
    r = checks(log, 70.0, "rlg")
    assert codes(r) == [], r["findings"]
    d = r["diagnostics"]
    assert abs(d["encoder_ratio"] - 1.0) < 5.0 * d["encoder_ratio_sigma"] < 1e-3


def test_a_reversed_encoder_on_that_log_still_says_so() -> None:
    log = sim("rlg", "two-position", 70.0, 1800.0, 520)
    assert log.theta is not None
    r = checks(replace(log, theta=-log.theta), 70.0, "rlg")
    assert codes(r) == ["encoder_sense"]
    d = r["diagnostics"]
    assert abs(d["encoder_ratio"] + 1.0) < 5.0 * d["encoder_ratio_sigma"]


@pytest.mark.parametrize(("lat", "seed"), [(45.0, 1), (45.0, 2), (70.0, 3), (70.0, 4), (0.0, 5)])
def test_mems_continuous_raises_no_sense_or_tilt(lat: float, seed: int) -> None:
    # A 3 deg/h x/y bias reads as a turning share b/theta_dot (19" at 9 deg/s) in a regression
    # without a bias column; with it, a constant rate leaves only the spin-up to tell the share,
    # and the band follows that (its noise and the Earth rate's leak over the spin-up).
    r = checks(sim("mems", "continuous", lat, 480.0, 600 + seed), lat, "mems")
    assert codes(r) == [], r["findings"]


def test_a_tilted_imu_is_still_seen_on_a_mems_improved_log() -> None:
    # 1200"/-900" (1500") against the MEMS spec's 100" misalignments: 3 x 141" + the leak.
    log = sim("mems", "improved", 45.0, 480.0, 610, axis_tilt_arcsec=(1200.0, -900.0))
    r = checks(log, 45.0, "mems")
    assert "axis_tilt" in codes(r)
    f = next(f for f in r["findings"] if f["code"] == "axis_tilt")
    # The share is the tilt to first order (sum of squares of the two small angles).
    assert f["values"]["tilt_rad"] / u.ARCSEC == pytest.approx(1500.0, rel=0.1)


@pytest.mark.parametrize("lat", [0.0, 45.0])
def test_an_hour_long_static_log_has_its_up_axis_from_gravity(lat: float) -> None:
    # Omega T = 15 deg in an hour: a still IMU's principal turning axis is the Earth's, 90 - L
    # from up, which must not read as a turning axis off z.
    log = sim("paper", "static", lat, 3600.0, 700)
    r = checks(log, lat, "paper")
    assert codes(r) == [], r["findings"]
    # Written in forward-right-down axes, gravity points along -z: still caught.
    frd = np.array([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]])
    flipped = replace(log, dtheta=log.dtheta @ frd.T, dv=log.dv @ frd.T)
    assert codes(checks(flipped, lat, "paper")) == ["axis_not_up"]


def rocked(log: ImuLog, rho_arcsec: tuple[float, float, float], at_s: float) -> ImuLog:
    """The base turned by the small rotation rho (IMU axes) at ``at_s``: the gyros see it as one
    increment; after it, every vector fixed on the Earth (gravity's specific force, the Earth
    rate) reads v - rho x v in the IMU axes."""
    rho = np.array(rho_arcsec) * u.ARCSEC
    k = int(np.searchsorted(log.t, at_s))
    dth, dv = log.dtheta.copy(), log.dv.copy()
    dth[k:] -= np.cross(rho, dth[k:])
    dv[k:] -= np.cross(rho, dv[k:])
    dth[k] += rho
    return replace(log, dtheta=dth, dv=dv)


@pytest.mark.parametrize("at_s", [400.0, 900.0, 1500.0])
def test_a_base_that_rocked_keeps_its_latitude(at_s: float) -> None:
    # A level net rotation of 400"/800" over 1800 s is a false horizontal rate of 2.4e-6 rad/s,
    # 3.3 % of the Earth rate: 1.9 deg of latitude at 45 deg, 25 times the check's sigma. The
    # accelerometers see the tilt change; removed, the latitude is right within its sigma.
    lat = 45.0
    log = rocked(sim("rlg", "static", lat, 1800.0, 800), (400.0, 800.0, 0.0), at_s)
    r = checks(log, lat, "rlg")
    assert codes(r) == [], r["findings"]
    d = r["diagnostics"]
    est, sig = d["lat_estimate_rad"], d["lat_sigma_rad"]
    assert abs(est - math.radians(lat)) < 5.0 * sig
    shift = math.hypot(400.0, 800.0) * u.ARCSEC / 1800.0 / OMEGA  # rad of latitude, about
    assert shift > 10.0 * sig


def test_an_encoder_in_counts_is_reported_as_counts_and_the_advice_works() -> None:
    # 2**20 counts a turn: the ratio is 2**20 / 2 pi = 166886, not a column "unwrapped" at every
    # step; the advice --theta-scale 2 pi / 2**20 (5.99e-6) removes the finding when followed.
    counts = 2.0**20 / (2.0 * math.pi)
    log = sim("paper", "improved", 45.0, 480.0, 900, encoder=EncoderErrors(scale=counts))
    r = checks(log, 45.0, "paper")
    assert codes(r) == ["encoder_scale"]
    d = r["diagnostics"]
    assert abs(d["encoder_ratio"] - counts) < 5.0 * d["encoder_ratio_sigma"]
    f = next(f for f in r["findings"] if f["code"] == "encoder_scale")
    message = from_finding(f).message
    # Both numbers as printed, against the truth within 5 sigma of the ratio (the z gyro's own
    # 15 ppm scale error is in it).
    rel = 5.0 * d["encoder_ratio_sigma"] / counts
    per_turn = float(message.split(" counts a turn")[0].split()[-1])
    assert per_turn == pytest.approx(2.0**20, rel=rel + 1e-5)  # + the 6 digits printed
    scale = float(message.split("--theta-scale ")[1].split()[0])
    assert scale == pytest.approx(1.0 / counts, rel=rel + 1e-7)
    opts = AlignOptions()
    cfg, _ = core_config(45.0, 50.0, Tuning.from_sensor("paper"), opts, True)
    fixed, _ = correct_encoder(log, EncoderCorrection(scale=scale), cfg)
    assert codes(checks(fixed, 45.0, "paper")) == []
