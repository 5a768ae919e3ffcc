"""Tuning from the log (issue #14, Build 2): the log's own white noise with a 1-sigma, the
``tuning_mismatch`` warning, and ``--tune auto`` that follows it.

The estimates come from the second differences of cluster sums at sizes 1, 4, 16 ... (slope:
white noise; intercept: bounded angle noise), batch means over 8 blocks for the 1-sigma
(rotalign-core ``noise``). Each check is one simulated log at a fixed seed: an honest 1-sigma
puts the truth within 4 sigma with probability 99.994 %, so a failure means a biased estimate.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path

import pytest

from conftest import DATA, Run
from rotalign import _core, simulate
from rotalign import units as u
from rotalign.align import AlignOptions, align
from rotalign.config import load_sensor


def _estimate(log: object) -> dict[str, list[float]]:
    t = log.t  # type: ignore[attr-defined]
    t_start = float(t[0] - (t[1] - t[0]))
    e = _core.estimate_noise(t, log.dtheta, log.dv, t_start)  # type: ignore[attr-defined]
    assert e is not None
    return e


@pytest.mark.parametrize(("preset", "scheme"), [("mems", "static"), ("paper", "improved")])
def test_white_noise_estimate_is_within_its_sigma(preset: str, scheme: str) -> None:
    # The simulated gyro ARW and accelerometer VRW are the preset's; the estimate must find
    # them within 4 of its own 1-sigma, and that sigma must be a few % (480 s at 100 Hz: 48,000
    # samples; 2/sqrt(n/2) per mean square) - not a number that could hide a factor 2.
    spec = load_sensor(preset)
    e = _estimate(simulate(scheme, sensor=preset, seed=4, duration_s=480.0))
    arw = spec.gyro.arw_dpsh[0] * u.DEG_PER_SQRT_HOUR
    vrw = spec.accel.vrw_ug_per_sqrt_hz[0] * u.MICRO_G_PER_SQRT_HZ
    for (value, sigma), truth in ((e["gyro_white"], arw), (e["accel_white"], vrw)):
        assert abs(value - truth) < 4.0 * sigma, (value, sigma, truth)
        assert sigma < 0.1 * truth, (value, sigma, truth)


def test_default_tuning_on_an_rlg_log_names_the_option_and_the_advice_works(
    cli: Callable[..., Run], tmp_path: Path
) -> None:
    # Issue #14: a clean RLG log with the default (FOG) tuning raised innovation_velocity and
    # disturbance ("base not still"); the real cause is the tuning, 0.001 deg/sqrt(h) against
    # the RLG's 0.003 and its 2" pulse. The pulse train (the angle moves 0.2" a sample) is not
    # white noise (the cluster line's misfit), so --tune auto, which would book it as ARW, is
    # not offered: the warning names the sensor file. Following it (--sensor rlg) must leave no
    # tuning warning and an answer within 3 sigma.
    log, out = tmp_path / "rlg.npz", tmp_path / "out.json"
    sim = ["--sensor", "rlg", "--scheme", "two-position", "--seed", "6", "--heading-deg", "30"]
    assert cli("simulate", *sim, "--out", log).rc == 0
    r = cli("align", log, "--lat-deg", "39.9", "--json", out)
    assert r.rc == 0, r.err
    d = json.loads(out.read_text())
    codes = {w["code"] for w in d["warnings"]}
    assert "tuning_mismatch" in codes, d["warnings"]
    msg = next(w["message"] for w in d["warnings"] if w["code"] == "tuning_mismatch")
    assert "--sensor" in msg and "not white noise" in msg, msg
    assert "use --tune auto" not in msg and "--arw-dpsh" not in msg, msg
    r = cli("align", log, "--lat-deg", "39.9", "--sensor", "rlg", "--json", out)
    assert r.rc == 0, r.err
    d = json.loads(out.read_text())
    assert not {w["code"] for w in d["warnings"]} & {"tuning_mismatch", "innovation_velocity"}, d[
        "warnings"
    ]
    c = d["carrier"]
    err = ((c["heading_deg"] - 30.0 + 180.0) % 360.0 - 180.0) * 3600.0
    assert abs(err) < 3.0 * c["heading_sigma_arcsec"], (err, c)


@pytest.mark.parametrize("preset", ["mems", "paper", "rlg"])
def test_matched_tuning_raises_no_mismatch(preset: str) -> None:
    # No false alarm: the sensor's own file as the tuning agrees with the log.
    log = simulate("improved", sensor=preset, seed=8, duration_s=480.0)
    r = align(log, lat_deg=39.9, tuning=preset)
    assert "tuning_mismatch" not in [w.code for w in r.warnings], r.warnings


def test_tune_auto_refuses_a_log_too_short_to_tell() -> None:
    from rotalign._errors import ConfigError

    log = simulate("improved", sensor="paper", seed=1, duration_s=10.0)
    with pytest.raises(ConfigError, match="too short to estimate its noise"):
        align(log, lat_deg=39.9, options=AlignOptions(tune="auto"))


def test_tune_auto_books_round_off_as_angle_noise_not_arw() -> None:
    # A tactical MEMS whose gyros count 2" pulses: the per-sample noise (1.3" at 50 Hz) moves
    # the angle across several pulses, so the round-off is uniform and independent, sigma_a =
    # q/sqrt(12) = 0.58", and its one-sample scatter is sqrt(N^2 + 20 sigma_a^2/(6h)) = 1.5 N.
    # Bounded, the round-off adds (q/sqrt(6))/(Omega cos L T) to the heading (1% of the ARW
    # share here); booked as ARW (as before) it widened the heading sigma 1.29-fold against the
    # sensor file's (RMS/sigma 0.80). 60 runs, turn-on biases drawn per run (the preset's
    # values as 1-sigma, which its tuning reads them as); the 99 % band of RMS/sigma for 60
    # normal errors is [0.77, 1.24], and --tune auto's sigma must be the sensor file's
    # within 10 % (its ARW estimate is good to ~2 %; 0.98 now).
    import numpy as np

    from rotalign.montecarlo import chi_ratio_band

    spec = load_sensor("mems")
    runs, errors, auto_sigma, spec_sigma = 60, [], [], []
    for i in range(runs):
        rng = np.random.default_rng(1400 + i)
        drawn = spec.model_copy(
            update={
                "gyro": spec.gyro.model_copy(
                    update={
                        "quantization_arcsec": 2.0,
                        "bias_dph": tuple(rng.normal(0.0, spec.gyro.bias_dph[0], 3)),
                    }
                ),
                "accel": spec.accel.model_copy(
                    update={"bias_ug": tuple(rng.normal(0.0, spec.accel.bias_ug[0], 3))}
                ),
            }
        )
        log = simulate(
            "improved",
            lat_deg=45.0,
            rate_hz=50.0,
            duration_s=240.0,
            sensor=drawn,
            seed=1400 + i,
            heading_deg=97.0 * i % 360.0,
        )
        auto = align(log, lat_deg=45.0, tuning="mems", options=AlignOptions(tune="auto"))
        truth = log.meta["truth"]["imu_end"]["heading_deg"]
        errors.append(((auto.imu.heading_deg - truth + 180.0) % 360.0 - 180.0) * 3600.0)
        auto_sigma.append(auto.imu.heading_sigma_arcsec)
        if i % 10 == 0:
            # The sensor file's sigma hardly varies between runs (the same tuning and window).
            own = align(log, lat_deg=45.0, tuning="mems")
            spec_sigma.append(own.imu.heading_sigma_arcsec)
    assert "not ARW" in auto.config["tuning"]["name"], auto.config["tuning"]
    ratio = float(np.sqrt(np.mean(np.square(errors)) / np.mean(np.square(auto_sigma))))
    lo, hi = chi_ratio_band(runs, 0.99)
    assert lo <= ratio <= hi, (ratio, lo, hi)
    widening = float(np.mean(auto_sigma) / np.mean(spec_sigma))
    assert abs(widening - 1.0) < 0.1, widening


def test_the_bounded_noise_terms_are_reported_with_their_sigma() -> None:
    # IEEE-952's bounded terms in the result's diagnostics, each with its 1-sigma: a MEMS
    # whose gyros count 2" pulses and whose accelerometers count 0.2 mm/s (per-sample noise
    # 1.3" and 0.14 mm/s at 50 Hz: the round-off is uniform and independent), sigma_a = q/sqrt(12)
    # each, 0.58" and 58 um/s. Within 4 of their own sigma (a biased estimate fails).
    spec = load_sensor("mems")
    q_v = 2e-4
    spec = spec.model_copy(
        update={
            "gyro": spec.gyro.model_copy(update={"quantization_arcsec": 2.0}),
            "accel": spec.accel.model_copy(update={"quantization_mps": q_v}),
        }
    )
    log = simulate("improved", lat_deg=45.0, rate_hz=50.0, duration_s=480.0, sensor=spec, seed=3)
    d = align(log, lat_deg=45.0, tuning="mems").diagnostics
    for key, truth in (
        ("log_gyro_angle_noise", 2.0 * u.ARCSEC / 12**0.5),
        ("log_accel_velocity_noise", q_v / 12**0.5),
    ):
        unit = "_rad" if "gyro" in key else "_m_per_s"
        value, sigma = d[key + unit], d[key + "_sigma" + unit]
        assert abs(value - truth) < 4.0 * sigma, (key, value, sigma, truth)
        assert sigma < 0.2 * truth, (key, value, sigma, truth)


def test_the_terminal_names_the_log_noise_terms(cli: Callable[..., Run], tmp_path: Path) -> None:
    # Every run prints the log's four terms with their 1-sigma; a log whose cluster line does
    # not fit (the real RLG log: its pulses and the vehicle's rocking, misfit 144) says its
    # slope is no ARW rather than printing it as one.
    from rotalign.io import write_log

    path = tmp_path / "fog.csv"
    write_log(path, simulate("improved", lat_deg=39.9, duration_s=120.0, sensor="paper", seed=2))
    r = cli("align", path, "--lat-deg", "39.9", "--json", tmp_path / "a.json")
    assert r.rc == 0, r.err
    out = " ".join(r.out.split())
    assert "the log's own noise (1-sigma): ARW" in out and "angle noise" in out, out
    assert "no ARW" not in out, out
    real = cli("align", DATA / "psins-lasergyro" / "lasergyro.imu", "--json", tmp_path / "b.json")
    assert real.rc == 0, real.err
    assert "(not white noise: no ARW)" in " ".join(real.out.split()), real.out
