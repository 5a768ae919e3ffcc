"""Integrity checks end to end (issue #7): faults made by editing simulated arrays raise exactly
their code, worded with the cause and the fix; clean logs raise none; --strict exits 3 with the
JSON written; the encoder options undo each encoder fault.

Bands: every check is a 5-sigma test, so on clean data a false alarm has probability 6e-7 per
check (fixed seeds: a failure is a bug, not luck); estimates (ratio, latency, latitude) must lie
within 5 sigma of the value the edit implies, and corrected headings within 5 sigma of the truth.
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from conftest import Run, assert_user_error, no_files_left
from rotalign import _core
from rotalign._errors import ConfigError, LogError
from rotalign.align import AlignResult, align
from rotalign.encoder import EncoderCorrection, correct_encoder
from rotalign.integrity import CODES, IntegrityWarning, from_finding, warning
from rotalign.io import ImuLog, write_log
from rotalign.sim import simulate

LAT, HEADING, HEIGHT = 39.9, 30.0, 50.0
# FRD axes from RFU ones: x = front, y = right, z = down (rows: FRD axes in RFU).
FRD = np.array([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]])


@pytest.fixture(scope="module")
def base() -> ImuLog:
    return simulate(
        "improved", lat_deg=LAT, heading_deg=HEADING, duration_s=480.0, sensor="paper", seed=1
    )


def run(
    log: ImuLog, lat: float = LAT, encoder_correction: EncoderCorrection | None = None
) -> AlignResult:
    return align(
        log, lat_deg=lat, height_m=HEIGHT, tuning="paper", encoder_correction=encoder_correction
    )


def codes(r: AlignResult) -> list[str]:
    return [w.code for w in r.warnings]


def within(r: AlignResult, name: str, sigma: str, truth: float) -> None:
    """The diagnostic ``name`` lies within 5 of its own sigmas (``sigma``) of ``truth``."""
    v, s = r.diagnostics[name], r.diagnostics[sigma]
    assert abs(v - truth) < 5.0 * s, (name, v, s, truth)


def heading_ok(r: AlignResult, truth: float = HEADING) -> None:
    assert r.carrier is not None
    err = ((r.carrier.heading_deg - truth + 180.0) % 360.0 - 180.0) * 3600.0
    assert abs(err) < 5.0 * r.carrier.heading_sigma_arcsec, (err, r.carrier.heading_sigma_arcsec)


def late(th: np.ndarray) -> np.ndarray:
    """One sample late: theta[k] logged at t[k] is the angle of t[k-1] (latency 10 ms)."""
    return np.concatenate([th[:1], th[:-1]])


# ---- wording -------------------------------------------------------------------------------

#: The contract's fix for each code (issue #7 table): the message must name it.
FIXES = {
    "encoder_sense": "--theta-sign -1",
    "encoder_units": "--theta-units deg",
    "encoder_scale": "--theta-scale",
    "encoder_latency": "--encoder-latency-s auto",
    "encoder_held": "log the encoder at the IMU rate",
    "records_lost": "real time stamps",
    "latitude_mismatch": "--lat-deg",
    "imu_axes_mismatch": "--accel-axes",
    "gyro_units": "--gyro-units",
    "gravity_magnitude": "--accel-units",
    "axis_not_up": "--imu-axes",
    "time_base": "--time-units",
    "not_turning": "bias-limited",
    "bias_outside_prior": "--sensor",
    "bias_not_stationary": "gyro.warmup",
    "coarse_sigma_large": "--coarse-s",
    "heading_prior_tight": "--heading-prior-deg",
    "tuning_mismatch": "--tune auto",
    "coning": "IMU rate",
    "innovation_velocity": "--sigma-v-mps",
    "innovation_encoder": "--encoder off",
    "disturbance": "intervals",
    "short_window": "coarse window",
    "axis_tilt": "--sensor",
    "base_swaying": "align with the carrier still",
}


def test_every_contract_code_is_worded_on_one_line_naming_its_fix() -> None:
    assert set(CODES) == set(FIXES)
    for code, fix in FIXES.items():
        w = warning(code)  # no values: the wording must not fail on missing statistics
        assert "\n" not in w.message and fix in w.message, (code, w.message)
    f = {"code": "encoder_latency", "values": {"latency_s": 0.01}, "intervals": [[1.0, 2.0]]}
    w = from_finding(f)
    assert w == IntegrityWarning("encoder_latency", w.message, {"latency_s": 0.01}, [(1.0, 2.0)])
    assert "10 ms" in w.message
    assert w.to_dict() == {
        "code": "encoder_latency",
        "message": w.message,
        "latency_s": 0.01,
        "intervals": [[1.0, 2.0]],
    }


# ---- faults --------------------------------------------------------------------------------


def test_encoder_faults_raise_exactly_their_code_and_size(base: ImuLog) -> None:
    th = base.theta
    assert th is not None
    r = run(replace(base, theta=-th))
    assert codes(r) == ["encoder_sense"]
    within(r, "encoder_ratio", "encoder_ratio_sigma", -1.0)
    r = run(replace(base, theta=np.degrees(th)))
    assert codes(r) == ["encoder_units"]
    within(r, "encoder_ratio", "encoder_ratio_sigma", 180.0 / math.pi)
    r = run(replace(base, theta=th * 1.001))
    assert codes(r) == ["encoder_scale"]
    # The ratio is encoder over gyro: 1.001 over the z gyro's own 15 ppm scale (paper set),
    # which the ratio's sigma carries through the 20 ppm scale prior.
    within(r, "encoder_ratio", "encoder_ratio_sigma", 1.001)
    # A stuck encoder (constant theta) under a turning IMU: the ratio is ~0.
    r = run(replace(base, theta=np.full_like(th, 0.3)))
    assert codes(r) == ["encoder_scale"] and "stuck" in r.warnings[0].message
    assert r.diagnostics["encoder_ratio"] == 0.0
    r = run(replace(base, theta=late(th)))
    assert codes(r) == ["encoder_latency"]
    within(r, "encoder_latency_s", "encoder_latency_sigma_s", 0.01)


def test_gyro_axis_and_latitude_faults(base: ImuLog) -> None:
    # z gyro negated: a left-handed frame; no latitude fits its Earth rate, the encoder runs
    # opposite to it.
    r = run(replace(base, dtheta=base.dtheta * [1.0, 1.0, -1.0]))
    assert codes(r) == ["encoder_sense", "latitude_mismatch"]
    # FRD read as RFU: gravity along -z.
    assert base.theta is not None
    frd = replace(base, dtheta=base.dtheta @ FRD.T, dv=base.dv @ FRD.T, theta=-base.theta)
    r = run(frd)
    assert codes(r) == ["axis_not_up"]
    assert abs(r.diagnostics["up_tilt_rad"] - math.pi) < math.radians(1.0)
    # Axes cycled (x, y, z) <- (z, x, y): the log turns about its x axis, gravity along x.
    cyc = replace(base, dtheta=base.dtheta[:, [2, 0, 1]], dv=base.dv[:, [2, 0, 1]])
    r = run(cyc)
    assert codes(r) == ["axis_not_up"]
    for name in ("up_tilt_rad", "turn_axis_tilt_rad"):
        assert abs(r.diagnostics[name] - math.pi / 2) < math.radians(1.0), name
    # Latitude sign wrong, and 10 deg off: the Earth rate gives back the true one.
    for given in (-LAT, LAT + 10.0):
        r = run(base, lat=given)
        assert codes(r) == ["latitude_mismatch"], given
        v, s = r.diagnostics["lat_estimate_rad"], r.diagnostics["lat_sigma_rad"]
        assert abs(v - math.radians(LAT)) < 5.0 * s, (given, math.degrees(v), math.degrees(s))


def test_gravity_turning_and_bias_faults(base: ImuLog) -> None:
    # A 1 % accelerometer scale: 98 mg off normal gravity, far beyond 5 x (50 ug + 200 ug).
    assert codes(run(replace(base, dv=base.dv * 1.01))) == ["gravity_magnitude"]
    # The encoder moves, the gyros do not (a still IMU's increments under a moving theta).
    still = simulate("static", lat_deg=LAT, heading_deg=HEADING, sensor="paper", seed=1)
    assert codes(run(replace(still, theta=base.theta))) == ["not_turning"]
    # Wrong height (0 m for 50 m) with an ideal sensor tuned as ideal (0.5 ug prior): the
    # vertical accelerometer bias takes the gravity difference gamma(50 m) - gamma(0 m) =
    # -15.4 ug, beyond 5 sigma of its prior; the estimate is that difference within its sigma.
    ideal = simulate("improved", lat_deg=LAT, heading_deg=HEADING, sensor="ideal", seed=1)
    r = align(ideal, lat_deg=LAT, height_m=0.0, tuning="ideal")
    assert codes(r) == ["bias_outside_prior"]
    dg = _core.normal_gravity(math.radians(LAT), HEIGHT) - _core.normal_gravity(
        math.radians(LAT), 0.0
    )
    est = r.estimates["accel_bias_ug"]
    assert abs(est["value"][2] - dg / _core.MICRO_G) < 5.0 * est["sigma"][2] + 0.1


def test_time_in_ms_is_refused_naming_the_code(
    base: ImuLog, cli: Callable[..., Run], tmp_path: Path
) -> None:
    ms = replace(base, t=base.t * 1000.0, source="ms.npz")
    with pytest.raises(LogError, match=r"ms\.npz: column t: .*time_base.*--time-units"):
        run(ms)
    p = tmp_path / "in" / "ms.npz"
    p.parent.mkdir()
    write_log(p, ms)
    out = tmp_path / "out"
    out.mkdir()
    r = cli("align", p, "--lat-deg", LAT, "--json", out / "r.json")
    assert_user_error(r, "time_base", "--time-units")
    assert no_files_left(out)


def test_a_short_log_says_its_coarse_window_was_shortened() -> None:
    # 30 s: the 60 s coarse window is cut to half the log (informational, the only warning).
    log = simulate("improved", lat_deg=LAT, duration_s=30.0, sensor="paper", seed=2)
    r = run(log)
    assert codes(r) == ["short_window"]
    assert r.warnings[0].values == {"coarse_s": 15.0, "duration_s": 30.0}
    assert "15 s" in r.warnings[0].message


# ---- clean controls ------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("scheme", "sensor", "lat", "pitch", "roll"),
    [
        ("improved", "paper", LAT, 0.0, 0.0),
        ("typical", "paper", LAT, 0.0, 0.0),
        ("typical4", "ideal", LAT, 0.0, 0.0),
        ("two-position", "paper", LAT, 0.0, 0.0),
        ("continuous", "paper", LAT, 0.0, 0.0),
        ("npos", "ideal", LAT, 0.0, 0.0),
        ("static", "paper", LAT, 0.0, 0.0),
        ("static", "ideal", LAT, 0.0, 0.0),
        ("improved", "paper", LAT, 5.0, -8.0),
        ("typical", "paper", -35.0, 0.0, 0.0),
        ("improved", "ideal", -35.0, 3.0, 2.0),
        # Noise-free and one way: scale, asymmetry and vertical rate nearly collinear.
        ("continuous", "ideal", -35.0, 2.0, 3.0),
    ],
)
def test_clean_logs_raise_no_warning(
    scheme: str, sensor: str, lat: float, pitch: float, roll: float
) -> None:
    log = simulate(
        scheme,
        lat_deg=lat,
        heading_deg=200.0,
        pitch_deg=pitch,
        roll_deg=roll,
        sensor=sensor,
        seed=5,
    )
    for data in (log, replace(log, theta=None)):
        r = align(data, lat_deg=lat, height_m=HEIGHT, tuning=sensor)
        assert r.warnings == [], (scheme, data.theta is None, r.warnings)
        assert r.to_dict()["warnings"] == []
        # The statistics are reported whether or not they raised anything.
        assert {"imu_rate_hz", "gravity_mps2", "up_tilt_rad"} <= set(r.diagnostics)
        assert all(math.isfinite(v) for v in r.diagnostics.values())  # valid JSON


# ---- the encoder options undo the faults ---------------------------------------------------


def test_encoder_options_undo_each_fault(base: ImuLog) -> None:
    th = base.theta
    assert th is not None
    for theta, corr in (
        (-th, EncoderCorrection(sign=-1)),
        (np.degrees(th), EncoderCorrection(units="deg")),
        (th * 1.001, EncoderCorrection(scale=1 / 1.001)),
        (late(th), EncoderCorrection(latency_s=0.01)),
        (late(th), EncoderCorrection(latency_s="auto")),
    ):
        r = run(replace(base, theta=theta), encoder_correction=corr)
        assert r.warnings == [], (corr, r.warnings)
        heading_ok(r)
    # auto reports what it applied: one interval (10 ms) within its sigma.
    within(r, "encoder_latency_applied_s", "encoder_latency_applied_sigma_s", 0.01)


# ---- CLI -----------------------------------------------------------------------------------


def test_strict_exits_3_with_the_json_written(
    base: ImuLog, cli: Callable[..., Run], tmp_path: Path
) -> None:
    assert base.theta is not None
    p = tmp_path / "rev.npz"
    write_log(p, replace(base, theta=-base.theta))
    out = tmp_path / "r.json"
    common = ("align", p, "--lat-deg", LAT, "--height-m", HEIGHT, "--sensor", "paper")
    r = cli(*common, "--json", out, "--strict")
    assert r.rc == 3, r.err
    lines = [ln for ln in r.err_lines if ln.startswith("rotalign: warning: ")]
    assert lines == r.err_lines and len(lines) == 1
    assert "encoder_sense" in lines[0] and "--theta-sign -1" in lines[0]
    d = json.loads(out.read_text())
    assert [w["code"] for w in d["warnings"]] == ["encoder_sense"]
    assert d["warnings"][0]["ratio"] < 0 and "message" in d["warnings"][0]
    assert d["diagnostics"]["encoder_ratio"] < 0
    # Without --strict: the same warning, exit 0; with the fix, nothing and exit 0 even strict.
    assert cli(*common).rc == 0
    fixed = cli(*common, "--theta-sign", "-1", "--strict", "--json", out)
    assert fixed.rc == 0 and fixed.err_lines == [], fixed.err
    assert json.loads(out.read_text())["warnings"] == []


def test_encoder_latency_auto_from_the_cli(
    base: ImuLog, cli: Callable[..., Run], tmp_path: Path
) -> None:
    assert base.theta is not None
    p = tmp_path / "late.npz"
    write_log(p, replace(base, theta=late(base.theta)))
    out = tmp_path / "r.json"
    args = ("align", p, "--lat-deg", LAT, "--height-m", HEIGHT, "--sensor", "paper")
    r = cli(*args, "--encoder-latency-s", "auto", "--strict", "--json", out)
    assert r.rc == 0, r.err
    d = json.loads(out.read_text())["diagnostics"]
    v, s = d["encoder_latency_applied_s"], d["encoder_latency_applied_sigma_s"]
    assert abs(v - 0.01) < 5.0 * s


@pytest.mark.parametrize(
    ("args", "needles"),
    [
        (("--encoder-latency-s", "soon"), ("--encoder-latency-s", "seconds or auto")),
        (("--encoder-latency-s", "nan"), ("--encoder-latency-s", "finite")),
        (("--theta-scale", "0"), ("theta scale", "> 0")),
        (("--theta-sign", "2"), ("--theta-sign",)),
        (("--theta-units", "grad"), ("--theta-units",)),
    ],
)
def test_bad_encoder_options_are_one_line_errors(
    base: ImuLog,
    cli: Callable[..., Run],
    tmp_path: Path,
    args: tuple[str, ...],
    needles: tuple[str, ...],
) -> None:
    p = tmp_path / "in.npz"
    write_log(p, base)
    out = tmp_path / "out"
    out.mkdir()
    r = cli("align", p, "--lat-deg", LAT, *args, "--json", out / "r.json")
    assert_user_error(r, *needles)
    assert no_files_left(out)


def test_encoder_options_need_theta(base: ImuLog, cli: Callable[..., Run], tmp_path: Path) -> None:
    p = tmp_path / "bare.npz"
    write_log(p, replace(base, theta=None))
    r = cli("align", p, "--lat-deg", LAT, "--theta-sign", "-1")
    assert_user_error(r, "bare.npz", "theta", "encoder column")


def test_latency_resampling_is_exact_for_a_linear_angle_to_the_ends() -> None:
    # theta = w t read tau late: theta_used(t) = w (t + tau) exactly, the last sample included
    # (extrapolated), which is the one the carrier heading uses.
    t = np.arange(1, 1001) * 0.01
    w, tau = 0.3, 0.013
    log = ImuLog(t=t, dtheta=np.zeros((t.size, 3)), dv=np.zeros((t.size, 3)), theta=w * t)
    out, info = correct_encoder(log, EncoderCorrection(latency_s=tau), {})
    assert out.theta is not None
    assert np.allclose(out.theta, w * (t + tau), rtol=0, atol=1e-12)
    assert info == {"encoder_latency_applied_s": tau}
    # Sign, units and scale multiply: -1 x 0.5 x deg.
    out, _ = correct_encoder(log, EncoderCorrection(sign=-1, units="deg", scale=0.5), {})
    assert out.theta is not None
    assert np.allclose(out.theta, -0.5 * math.radians(1.0) * w * t, rtol=0, atol=1e-15)


@pytest.mark.parametrize(
    ("kwargs", "needle"),
    [
        ({"sign": 2}, "theta sign"),
        ({"units": "grad"}, "theta units"),
        ({"scale": -1.0}, "theta scale"),
        ({"latency_s": "later"}, "seconds or auto"),
        ({"latency_s": 5.0}, r"within \+-1 s"),
    ],
)
def test_encoder_correction_refuses_bad_fields(kwargs: dict[str, object], needle: str) -> None:
    with pytest.raises(ConfigError, match=needle):
        EncoderCorrection(**kwargs)  # type: ignore[arg-type]
