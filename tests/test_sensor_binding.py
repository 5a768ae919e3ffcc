"""Sensor files reach the core's model in the right SI units (checked on simulated residuals).

Each test simulates the same schedule twice, ideal and with one error term from a datasheet
value, and compares the residual (corrupted minus exact increment) with the closed form of
that term in SI, computed here from first principles.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from rotalign import simulate
from rotalign.config import SensorSpec, validate

H = 0.01  # 100 Hz
DUR = 60.0
G0 = 9.80665


def _pair(sensor: dict, seed: int = 1, scheme: str = "improved"):
    spec = validate(SensorSpec, sensor, "test")
    noisy = simulate(scheme, duration_s=DUR, rate_hz=1 / H, sensor=spec, seed=seed)
    ideal = simulate(scheme, duration_s=DUR, rate_hz=1 / H, sensor="ideal", seed=seed)
    return noisy.dtheta - ideal.dtheta, noisy.dv - ideal.dv, ideal


def test_biases_in_dph_and_ug() -> None:
    dth, dv, _ = _pair(
        {"gyro": {"bias_dph": [0.01, 0.02, 0.03]}, "accel": {"bias_ug": [10, 20, 50]}}
    )
    # A constant bias b adds b*h to every increment: 1 deg/h = pi/180/3600 rad/s, 1 ug = g0e-6.
    dph = math.pi / 180 / 3600
    assert np.allclose(dth / H, np.array([0.01, 0.02, 0.03]) * dph, rtol=1e-9, atol=0)
    assert np.allclose(dv / H, np.array([10, 20, 50]) * 1e-6 * G0, rtol=1e-9, atol=0)


def test_white_noise_densities_in_dpsh_and_ug_per_sqrt_hz() -> None:
    dth, dv, _ = _pair({"gyro": {"arw_dpsh": 0.001}, "accel": {"vrw_ug_per_sqrt_hz": 10}})
    # Per-sample std of white noise of density N over h is N sqrt(h):
    # 0.001 deg/sqrt(h) = 0.001 (pi/180)/60 rad/sqrt(s); 10 ug/sqrt(Hz) = 10e-6 g0 m/s/sqrt(s).
    n_g = 0.001 * math.pi / 180 / 60 * math.sqrt(H)
    n_a = 10e-6 * G0 * math.sqrt(H)
    n = dth.size  # 18,000 draws per triad: the sample std has relative std 1/sqrt(2n) = 0.53 %
    tol = 4 / math.sqrt(2 * n)  # 4 sigma
    assert abs(dth.std() / n_g - 1) < tol
    assert abs(dv.std() / n_a - 1) < tol
    # Zero mean within 4 standard errors.
    assert abs(dth.mean()) < 4 * n_g / math.sqrt(n)


def test_scale_factor_and_datasheet_asymmetry_in_ppm() -> None:
    dth, _, ideal = _pair(
        {"gyro": {"scale_factor_ppm": [0, 0, 15], "asymmetry_datasheet_ppm": [0, 0, 14]}}
    )
    d = ideal.dtheta[:, 2]
    # omega_out = (1 + k + k_a sign) omega with k = 15 ppm and k_a = 14/2 = 7 ppm. The model is
    # exact where the rate keeps its sign inside a sample; where it flips (move ends against
    # the Earth rate) it is short by at most 2 k_a |Omega sin L| h ~ 1e-14 rad.
    expected = 15e-6 * d + 7e-6 * np.abs(d)
    assert np.abs(dth[:, 2] - expected).max() < 2e-14
    assert np.abs(dth[:, :2]).max() < 1e-18 + 1e-12 * np.abs(ideal.dtheta[:, :2]).max()


def test_seeds_reproduce_and_separate() -> None:
    a, _, _ = _pair({"gyro": {"arw_dpsh": 0.001}}, seed=3)
    b, _, _ = _pair({"gyro": {"arw_dpsh": 0.001}}, seed=3)
    c, _, _ = _pair({"gyro": {"arw_dpsh": 0.001}}, seed=4)
    assert np.array_equal(a, b)
    # Independent streams: the correlation of two seeds' noise is N(0, 1/n); 5 sigma.
    rho = np.corrcoef(a.ravel(), c.ravel())[0, 1]
    assert abs(rho) < 5 / math.sqrt(a.size)


def test_invalid_model_is_refused_by_the_core() -> None:
    with pytest.raises(ValueError, match="ramp"):
        validate(SensorSpec, {"gyro": {"ramp": {"delta_dph": 0.1, "duration_s": 0}}}, "s.toml")
