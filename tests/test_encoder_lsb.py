"""A quantised encoder is a clean log: its step is found, and nothing cries wolf.

An encoder read in whole steps q has a reading error bounded by q/2 that repeats while the table
rests or turns by whole steps per filter step. Before, a 16-bit-like 20″ step tripped the encoder
innovation monitor (advising ``--encoder off``) and 80″ or 300″ steps were read as lost gyro
records. The core now finds q as the greatest common divisor of the column's differences and
raises the aid's σ to 0.75 q (one update's reading error then stays within (0.5/0.75)² = 0.44 of
its variance whatever the correlation); the carrier heading adds the last reading's round-off,
q²/12.
"""

from __future__ import annotations

import math

import pytest

from rotalign import EncoderErrors
from rotalign.align import AlignOptions, Tuning, align
from rotalign.sim import simulate
from rotalign.units import ARCSEC

LAT = 39.9


def _carrier_z(result, log) -> float:  # noqa: ANN001 - result and log of the API
    truth = log.meta["truth"]["carrier_end"]["heading_deg"]
    err = ((result.carrier.heading_deg - truth + 180.0) % 360.0 - 180.0) * 3600.0
    return err / result.carrier.heading_sigma_arcsec


@pytest.mark.parametrize("lsb_arcsec", [20.0, 80.0, 300.0])
@pytest.mark.parametrize("encoder", ["heading", "off"])
def test_a_quantised_encoder_is_found_and_aligned_without_warnings(
    lsb_arcsec: float, encoder: str
) -> None:
    log = simulate(
        "improved",
        lat_deg=LAT,
        duration_s=300.0,
        sensor="paper",
        seed=7,
        encoder=EncoderErrors(lsb_arcsec=lsb_arcsec),
    )
    r = align(
        log, lat_deg=LAT, tuning=Tuning.from_sensor("paper"), options=AlignOptions(encoder=encoder)
    )
    assert [w.code for w in r.warnings] == []
    # The simulator rounds theta to whole multiples of the step: the GCD is the step itself, to
    # the round-off of the differences (1e-14 rad against 1e-4 rad).
    assert math.isclose(r.diagnostics["encoder_lsb_rad"], lsb_arcsec * ARCSEC, rel_tol=1e-9)
    # One seed, judged at 3 sigma (a 0.27 % miss for an honest sigma).
    assert abs(_carrier_z(r, log)) < 3.0
    # The last reading's round-off is in the carrier's sigma: at least q/sqrt(12) over the IMU's
    # (to 0.1 %: the two frames' Euler headings take phi through Jacobians that differ at the
    # level of the arcsec tilts, and the difference of two squared sigmas loses digits).
    extra = math.sqrt(r.carrier.heading_sigma_arcsec**2 - r.imu.heading_sigma_arcsec**2)
    assert extra >= lsb_arcsec / math.sqrt(12.0) * (1.0 - 1e-3)


def test_an_exact_encoder_is_not_taken_for_a_quantised_one() -> None:
    log = simulate("improved", lat_deg=LAT, duration_s=120.0, sensor="paper", seed=7)
    r = align(log, lat_deg=LAT, tuning=Tuning.from_sensor("paper"))
    assert "encoder_lsb_rad" not in r.diagnostics


@pytest.mark.parametrize("scheme", ["improved", "two-position"])
def test_a_pulse_counting_z_gyro_floors_the_encoder_aid(scheme: str) -> None:
    # The encoder row compares theta with the z gyro's integrated angle, which a 2" RLG rounds
    # to whole pulses: a reading error of 2/sqrt(12) = 0.58" RMS, uniform, repeated while the
    # table rests - an encoder LSB's kind. With a 0.2" encoder sigma it was a mean encoder NIS
    # of 7.5 (0.58^2/0.2^2 = 8.4) and a false innovation_encoder; with the aid's sigma floored
    # at 0.75 pulse (1.5") one update's round-off is at most (0.5/0.75)^2 = 0.44 of its
    # variance, so the mean NIS stays below 1 and nothing is flagged.
    log = simulate(scheme, lat_deg=LAT, duration_s=480.0, sensor="rlg", seed=5)
    r = align(log, lat_deg=LAT, tuning="rlg", options=AlignOptions(encoder_sigma_arcsec=0.2))
    assert "innovation_encoder" not in [w.code for w in r.warnings], r.warnings
    assert r.diagnostics["encoder_mean_nis"] < 1.0, r.diagnostics["encoder_mean_nis"]
    assert abs(_carrier_z(r, log)) < 3.0, _carrier_z(r, log)
