"""Monte Carlo with a turn-on bias spread: the filter priors it implies are widened.

The simulated IMU has white ARW/VRW only, plus a fresh constant bias per run (turn-on spread
0.02 deg/h, 50 ug). With no explicit tuning the filter is tuned from the sensor, whose constant
bias is zero; the study must widen the bias priors to the spread (root-sum-square with the
sensor's own bias), or the filter claims a sigma the runs cannot have.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

from rotalign import units as u
from rotalign.align import AlignOptions
from rotalign.montecarlo import chi_ratio_band, monte_carlo

WHITE_ONLY = "[gyro]\narw_dpsh = 0.001\n[accel]\nvrw_ug_per_sqrt_hz = 10.0\n"
GYRO_DPH, ACCEL_UG = 0.02, 50.0
RUNS = 60


@pytest.fixture
def white(tmp_path: Path) -> Path:
    p = tmp_path / "white.toml"
    p.write_text(WHITE_ONLY)
    return p


def _study(scheme: str, sensor: Path, seed: int, encoder: str) -> dict:
    r = monte_carlo(
        scheme,
        runs=RUNS,
        seed=seed,
        sensor=sensor,
        duration_s=240.0,
        options=AlignOptions(encoder=encoder),
        turn_on_gyro_dph=GYRO_DPH,
        turn_on_accel_ug=ACCEL_UG,
    )
    assert r.config["tuning"]["gyro_bias_dph"][0] == pytest.approx(GYRO_DPH, rel=1e-3)
    return r.summary()


@pytest.mark.parametrize(
    ("scheme", "encoder", "seed"), [("static", "off", 11), ("improved", "auto", 12)]
)
def test_turn_on_spread_is_consistent(white: Path, scheme: str, encoder: str, seed: int) -> None:
    # Each final error is a linear function of the run's N(0, sigma^2) biases and noise, so
    # RMS/sigma over 60 independent runs follows sqrt(chi2_60/60): the two-sided 99 % band is
    # [0.77, 1.24] (Wilson-Hilferty). Seeds are fixed, so the test is deterministic. With the
    # spread left out of the priors (0.0002 deg/h, 0.5 ug floors) the same studies gave
    # static heading 4.1, level 25-28, improved heading 1.9.
    s = _study(scheme, white, seed, encoder)
    lo, hi = chi_ratio_band(RUNS, 0.99)
    for axis in ("heading", "pitch", "roll"):
        assert lo < s[axis]["rms_over_sigma"] < hi, (axis, s[axis])


def test_static_sigma_is_the_bias_limit_of_the_spread(white: Path) -> None:
    # Static alignment is bias-limited (closed forms, level carrier at 39.9 deg):
    # heading sigma = eps/(Omega cos L) = 0.02/(15.041 * cos 39.9) rad = 357.5", plus the
    # white-noise part in quadrature (N/(Omega cos L sqrt T) = 69" at 240 s would give 364";
    # the filter shares it with the bias, so 357.5" to 364" bracket the sigma, +-1 %);
    # level sigma = nabla/g = 10.31" (+-1 %): the fine filter starts from the coarse stage's
    # covariance, whose level error is -nabla/g with that correlation, and a still IMU cannot
    # tell a tilt from a bias (the coarse window's white-noise share, 0.5", adds < 0.1 %).
    # An unwidened prior would give ~70" and ~0.1".
    s = _study("static", white, 11, "off")
    cos_l = math.cos(math.radians(39.9))
    bias_limit = GYRO_DPH * u.DEG_PER_HOUR / (u.OMEGA_IE * cos_l) / u.ARCSEC
    assert bias_limit == pytest.approx(357.5, abs=0.3)
    assert 0.99 * bias_limit < s["heading"]["sigma_arcsec"] < 1.01 * 364.0
    tilt = ACCEL_UG * 1e-6 / u.ARCSEC  # nabla/g in arcsec (ug of standard gravity)
    level = tilt
    for axis in ("pitch", "roll"):
        assert s[axis]["sigma_arcsec"] == pytest.approx(level, rel=0.01), s[axis]


def test_cli_widens_unless_the_prior_is_stated(cli, white: Path, tmp_path: Path) -> None:
    # The CLI tunes from --sensor when --tune is absent: the same widening applies, and the
    # static study lands on the bias-limited sigma (357.5" to 364", as above). A prior given
    # on the command line (--gyro-bias-dph) is the user's statement and is kept.
    base = ["montecarlo", "--scheme", "static", "--sensor", white, "--runs", "20"]
    base += ["--duration-s", "240", "--encoder", "off", "--seed", "11"]
    base += ["--turn-on-gyro-dph", "0.02", "--turn-on-accel-ug", "50"]
    out = tmp_path / "mc.json"
    r = cli(*base, "--json", out)
    assert r.rc == 0, r.err
    d = json.loads(out.read_text())
    assert d["config"]["tuning"]["gyro_bias_dph"][0] == pytest.approx(GYRO_DPH, rel=1e-3)
    assert 0.99 * 357.5 < d["summary"]["heading"]["sigma_arcsec"] < 1.01 * 364.0
    r = cli(*base, "--gyro-bias-dph", "0.005", "--json", out)
    assert r.rc == 0, r.err
    d = json.loads(out.read_text())
    assert d["config"]["tuning"]["gyro_bias_dph"] == [0.005] * 3
