"""Honest sigma on every sensor grade (issue #14): Monte Carlo RMS/sigma of heading, pitch and
roll inside the two-sided 99 % chi-square band.

The cases are the issue's failures: a tactical MEMS on a still base (level RMS/sigma 6.2 and
11.2 before: the fine filter started without the coarse stage's (phi, accel bias) correlation,
and its large heading corrections rotated the p-frame biases against the level in the model,
which it read as a second look at them), a navigation RLG on a still base (its 2" pulses were
booked as attitude random walk: heading sigma 2x the error), and the paper's FOG aligned with
the default tuning (level z 20-26: the 10" gyro misalignment was in no sigma).

Each sensor's constant biases are drawn per run (the turn-on spread, the datasheet's bias read
as its 1-sigma) and the tuning is the sensor's own, widened by that spread: with the preset's
fixed +1-sigma values in every run the level error would be the same deterministic sum of
bias and accelerometer misalignment in every run (1.34x their root-sum-square for the MEMS),
which tests one draw, not the sigma. The other terms (scale factors, misalignments) stay at
the preset's values and are considered by the tuning.

60 runs each, fixed seed; the 99 % band of RMS/sigma for 60 independent normal errors is
[0.77, 1.24] (Wilson-Hilferty). Nine components, so an honest sigma fails some component by
luck with a chance of ~9 %; the seed is fixed, so a pass is stable, and the old failures (2x,
6x, 20x) fall far outside. Windows are 240 s (MEMS, RLG) to keep the file near 20 s; the
physics is the same as at 480 s (bench/grades_mc.py runs the issue's full list).
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from rotalign.align import Tuning
from rotalign.montecarlo import biases_as_turn_on, chi_ratio_band, monte_carlo

RUNS = 60
SEED = 14


CASES: dict[str, dict[str, Any]] = {
    "mems-static-45": dict(scheme="static", preset="mems", lat_deg=45.0, duration_s=240.0),
    "rlg-static-45": dict(scheme="static", preset="rlg", lat_deg=45.0, duration_s=240.0),
    "fog-default-improved": dict(
        scheme="improved", preset="paper", lat_deg=39.9, duration_s=480.0, default=True
    ),
}


@pytest.mark.parametrize("name", list(CASES))
def test_rms_over_sigma_inside_the_band(name: str) -> None:
    kw = dict(CASES[name])
    spec, gyro_dph, accel_ug = biases_as_turn_on(kw.pop("preset"))
    tuning = Tuning.default() if kw.pop("default", False) else None
    r = monte_carlo(
        kw.pop("scheme"),
        runs=RUNS,
        seed=SEED,
        sensor=spec,
        tuning=tuning,
        turn_on_gyro_dph=gyro_dph,
        turn_on_accel_ug=accel_ug,
        **kw,
    )
    rms = np.sqrt(np.mean(r.error_arcsec**2, axis=0))
    sigma = np.sqrt(np.mean(r.sigma_arcsec**2, axis=0))
    lo, hi = chi_ratio_band(RUNS, 0.99)
    ratio = rms / sigma
    if tuning is not None:
        # The default tuning considers 20" of misalignment against the paper's 10": its level
        # sigma covers the error with room (RMS/sigma about 1/2), which is what a default must
        # do; only the upper edge applies.
        assert np.all(ratio <= hi), f"{name}: RMS/sigma {np.round(ratio, 2)} above {hi:.2f}"
        return
    for axis, q in zip(("heading", "pitch", "roll"), ratio, strict=True):
        assert lo <= q <= hi, f"{name} {axis}: RMS/sigma {q:.2f} outside [{lo:.2f}, {hi:.2f}]"


def test_default_tuning_says_what_it_considers() -> None:
    from rotalign import simulate
    from rotalign.align import align

    log = simulate("improved", duration_s=120.0, sensor="paper", seed=2)
    r = align(log, lat_deg=39.9)
    # The x/y-to-z misalignment is the term the turntable turns into level error.
    assert "gyro_axis_misalignment" in r.config["considered"]
    assert r.to_dict()["config"]["considered"] == r.config["considered"]


def test_default_tuning_covers_the_bias_settling_after_turn_on() -> None:
    # The paper's FOG settles by 0.005 deg/h over its first 200 s; a two-position log reads the
    # change between its positions as heading. The same seed with and without the ramp has the
    # same noise, so the difference of the two headings is the ramp's own effect. The ramp is
    # one fixed error (+1 of the considered amplitude's 1-sigma on every axis) in the IMU frame;
    # its east share turns with the heading, so over eight headings 45 deg apart (a sinusoid's
    # mean square exactly) its RMS is the considered share of sigma,
    # sqrt(sigma_default^2 - sigma_without^2), up to the filter's x/y anisotropy and the z
    # axis's share: 0.7-1.4 of it. Without the term the share is 0 (1,000 runs: RMS/sigma 1.08).
    from dataclasses import replace

    from rotalign import simulate
    from rotalign.align import DEFAULT_FOG_SPEC, align
    from rotalign.config import load_sensor

    paper = load_sensor("paper")
    flat = paper.model_copy(update={"gyro": paper.gyro.model_copy(update={"ramp": None})})
    gyro = {k: v for k, v in DEFAULT_FOG_SPEC["gyro"].items() if k != "ramp"}
    without = replace(Tuning.default(), spec={**DEFAULT_FOG_SPEC, "gyro": gyro})
    effect, share = [], []
    for k in range(8):
        logs = [
            simulate(
                "two-position",
                lat_deg=45.0,
                rate_hz=50.0,
                duration_s=480.0,
                sensor=s,
                seed=140,
                heading_deg=45.0 * k,
            )
            for s in (paper, flat)
        ]
        ramped, level = (align(x, lat_deg=45.0) for x in logs)
        effect.append((ramped.imu.heading_deg - level.imu.heading_deg) * 3600.0)
        s_without = align(logs[0], lat_deg=45.0, tuning=without).imu.heading_sigma_arcsec
        share.append(np.sqrt(ramped.imu.heading_sigma_arcsec**2 - s_without**2))
    rms, covered = float(np.sqrt(np.mean(np.square(effect)))), float(np.mean(share))
    assert 0.7 * covered <= rms <= 1.4 * covered, (rms, covered)
