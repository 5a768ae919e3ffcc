"""Noise identification by Allan deviation: recovery of simulated noise terms and the command.

Every log is a simulated still (``static``) 1-hour log at 100 Hz with a fixed seed; the
expected values are the simulated sensor parameters (or, for the Gauss-Markov term, the
closed-form curve), and the bands come from the estimator's own 1-sigma.

Band argument used throughout (``K_SIGMA = 4``): the fit's 1-sigma treats the Allan points as
independent (floored at the single most informative point's), but overlapping estimates at
neighbouring tau (ratio 2.15) share data, so the true spread of a fitted term is somewhat
larger: up to about sqrt(2) if neighbours correlate by 1/2 (docs/allan.md; 45 simulated fits
of white noise + RRW, seeds 0-14, gave z-scores of RMS 1.2 and 1.3). 4 claimed sigma is then
at least 2.8 true sigma: a false failure below 0.5 % per check for a fixed seed. Each check
also bounds the claimed sigma (1-15 %, 30 % for the Gauss-Markov terms), so no estimate can
pass by being uncertain and a wrong factor (sqrt(3), 2, sqrt(12)) is many sigma off; the
factors themselves are checked exactly on the closed-form signatures.
"""

from __future__ import annotations

import json
import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from conftest import assert_user_error, no_files_left
from rotalign import _core
from rotalign import units as u
from rotalign.align import Tuning
from rotalign.allan import BIAS_INSTABILITY_FACTOR, adev, fit_noise, still_segments
from rotalign.allan_report import AllanResult, identify, render_figure
from rotalign.config import SensorSpec, load_sensor
from rotalign.io import ImuLog, write_log
from rotalign.readers import read_log
from rotalign.sim import simulate

K_SIGMA = 4.0
HOUR_S = 3600.0
RATE_HZ = 100.0
DT = 1.0 / RATE_HZ


def _still(sensor: dict[str, object], seed: int, duration_s: float = HOUR_S) -> ImuLog:
    spec = SensorSpec.model_validate(sensor)
    return simulate(
        "static", lat_deg=39.9, rate_hz=RATE_HZ, duration_s=duration_s, sensor=spec, seed=seed
    )


def _within(est: float, sigma: float, true: float, max_rel_sigma: float) -> None:
    assert abs(est - true) <= K_SIGMA * sigma, (est, sigma, true)
    assert sigma <= max_rel_sigma * true, (sigma, true)


WHITE = {"gyro": {"arw_dpsh": 0.002}, "accel": {"vrw_ug_per_sqrt_hz": 20.0}}


@pytest.fixture(scope="module")
def white_result() -> AllanResult:
    return identify(_still(WHITE, seed=11))


def test_white_noise_recovers_arw_and_vrw_within_10_percent(white_result: AllanResult) -> None:
    # A 1-hour log has ~2.4e5 degrees of freedom at tau = 10 ms: the density is known to
    # well under 1 %, so the 10 % is loose; the 4-sigma band is the sharper check.
    for axis in "xyz":
        g = white_result.axis("gyro", axis).fit
        a = white_result.axis("accel", axis).fit
        arw = g.white / u.DEG_PER_SQRT_HOUR
        vrw = a.white / u.MICRO_G_PER_SQRT_HZ
        assert abs(arw / 0.002 - 1.0) < 0.10
        assert abs(vrw / 20.0 - 1.0) < 0.10
        _within(arw, g.sigma["white"] / u.DEG_PER_SQRT_HOUR, 0.002, 0.01)
        _within(vrw, a.sigma["white"] / u.MICRO_G_PER_SQRT_HZ, 20.0, 0.01)
        # Nothing else was simulated: every other term is zero within its own scale.
        for name in ("random_walk", "flat", "quantization"):
            assert g.value(name) <= K_SIGMA * g.sigma[name], (axis, name)


def test_exact_signatures_give_their_parameters() -> None:
    # The closed forms (IEEE Std 952 and the core's allan module): quantisation step q gives
    # q / (2 tau), white density N gives N / sqrt(tau), bias instability B the floor 0.664 B,
    # rate random walk K gives K sqrt(tau / 3). Their sum, noise-free, must fit back exactly.
    q, n, b, k = 2e-6, 3e-6, 4e-7, 5e-9
    curve = adev(np.random.default_rng(0).normal(size=400_000), DT)
    tau = curve.tau_s
    exact = np.sqrt((q / (2 * tau)) ** 2 + n**2 / tau + (0.664 * b) ** 2 + k**2 * tau / 3.0)
    f = fit_noise(replace(curve, sigma=exact))
    # 0.664 is sqrt(2 ln 2 / pi) to 3 digits: 1e-3 on B; the rest to rounding.
    assert f.quantization == pytest.approx(q, rel=1e-6)
    assert f.white == pytest.approx(n, rel=1e-6)
    assert f.flat == pytest.approx(b, rel=1e-3)
    assert f.random_walk == pytest.approx(k, rel=1e-6)


def test_rate_random_walk_within_its_confidence() -> None:
    # K = 0.5 deg/h/sqrt(h) crosses the white noise (0.002 deg/sqrt(h)) at tau = sqrt(3) N / K
    # = 25 s, so it carries 1.5 decades of the 1-hour log: ~6 % (1 sigma), bounded at 15 %.
    log = _still({"gyro": {"arw_dpsh": 0.002, "rrw_dph_per_sqrt_h": 0.5}}, seed=5)
    for axis in range(3):
        f = fit_noise(adev(log.dtheta[:, axis], DT))
        k = f.random_walk / u.DEG_PER_HOUR_PER_SQRT_HOUR
        _within(k, f.sigma["random_walk"] / u.DEG_PER_HOUR_PER_SQRT_HOUR, 0.5, 0.15)
        _within(f.white / u.DEG_PER_SQRT_HOUR, f.sigma["white"] / u.DEG_PER_SQRT_HOUR, 0.002, 0.01)


def _gauss_markov_adev(sigma: float, tau_c: float, tau: np.ndarray) -> np.ndarray:
    # sigma^2(tau) = sigma_m^2 (2x - 3 + 4 e^-x - e^-2x) / x^2, x = tau / tau_c (derived in the
    # core's allan module from R(s) = sigma_m^2 e^(-|s|/tau_c)); x >= 1e-4 here, no cancellation.
    x = tau / tau_c
    return sigma * np.sqrt(2.0 * x - 3.0 + 4.0 * np.exp(-x) - np.exp(-2.0 * x)) / x


def test_gauss_markov_bias_instability_within_its_confidence() -> None:
    # A first-order Gauss-Markov bias is not a flicker floor: its Allan deviation rises like a
    # random walk below tau_c, peaks at 0.6174 sigma_m (tau = 1.893 tau_c) and falls like
    # white noise beyond. The four-term model reads its rising side as RRW and its top as the
    # floor. The value the estimator converges to is therefore the fit of the model to the
    # closed-form curve (white + GM, same tau grid and edf): the simulated log's estimate
    # must sit within the estimator's band of it, and the floor can never exceed the peak.
    arw, sigma_m, tau_c = 0.002, 0.05, 50.0
    log = _still({"gyro": {"arw_dpsh": arw, "markov": {"sigma_dph": sigma_m, "tau_s": tau_c}}}, 7)
    for axis in range(3):
        curve = adev(log.dtheta[:, axis], DT)
        f = fit_noise(curve)
        truth = np.hypot(
            _gauss_markov_adev(sigma_m, tau_c, curve.tau_s), arw * 60.0 / np.sqrt(curve.tau_s)
        )
        expected = fit_noise(replace(curve, sigma=truth * u.DEG_PER_HOUR))
        b = f.flat / u.DEG_PER_HOUR
        _within(b, f.sigma["flat"] / u.DEG_PER_HOUR, expected.flat / u.DEG_PER_HOUR, 0.3)
        assert BIAS_INSTABILITY_FACTOR * b <= 0.6174 * sigma_m
        # The rising side: RRW of the projection, and the white noise exactly.
        k = f.random_walk / u.DEG_PER_HOUR_PER_SQRT_HOUR
        k_exp = expected.random_walk / u.DEG_PER_HOUR_PER_SQRT_HOUR
        _within(k, f.sigma["random_walk"] / u.DEG_PER_HOUR_PER_SQRT_HOUR, k_exp, 0.3)
        _within(f.white / u.DEG_PER_SQRT_HOUR, f.sigma["white"] / u.DEG_PER_SQRT_HOUR, arw, 0.01)


def test_quantization_step_within_its_confidence() -> None:
    # Round-off of the accumulated increment with step q gives sigma = q / (2 tau) when the
    # round-off errors are independent: the white noise must move the sum by about a step per
    # sample. Gyro: 0.01 deg/sqrt(h) is 0.06" per 10 ms sample against q = 0.1"; accel:
    # 20 ug/sqrt(Hz) is 2.0e-5 m/s per sample against q = 2e-5 m/s. Then the consecutive
    # round-off errors correlate by exp(-2 pi^2 (0.6)^2) < 1e-3: independent.
    log = _still(
        {
            "gyro": {"arw_dpsh": 0.01, "quantization_arcsec": 0.1},
            "accel": {"vrw_ug_per_sqrt_hz": 20.0, "quantization_mps": 2e-5},
        },
        seed=3,
    )
    for axis in range(3):
        g = fit_noise(adev(log.dtheta[:, axis], DT))
        _within(g.quantization / u.ARCSEC, g.sigma["quantization"] / u.ARCSEC, 0.1, 0.05)
        _within(g.white / u.DEG_PER_SQRT_HOUR, g.sigma["white"] / u.DEG_PER_SQRT_HOUR, 0.01, 0.02)
        a = fit_noise(adev(log.dv[:, axis], DT))
        _within(a.quantization, a.sigma["quantization"], 2e-5, 0.05)


def test_binding_matches_the_definition() -> None:
    # Independent of the core: half the mean square difference of consecutive tau-averages of
    # the rate, taken at every start sample (the overlapping estimator), by numpy.
    rng = np.random.default_rng(1)
    x = rng.normal(size=2001) * 1e-3 + 5e-4
    dt = 0.01
    tau, sigma, count = _core.allan_deviation(x, dt, [1, 3, 10, 500])
    for t, s, n in zip(tau, sigma, count, strict=True):
        m = round(t / dt)
        means = np.convolve(x, np.ones(m), mode="valid") / (m * dt)
        d = means[m:] - means[:-m]
        assert n == len(d)
        assert s == pytest.approx(math.sqrt(0.5 * np.mean(d**2)), rel=1e-9)
    # A cluster with no second difference is left out.
    assert len(_core.allan_deviation(x, dt, [1001]).__getitem__(0)) == 0
    with pytest.raises(_core.InputError, match="dt: expected a finite number > 0"):
        _core.allan_deviation(x, 0.0, [1])
    bad = x.copy()
    bad[7] = np.nan
    with pytest.raises(_core.InputError, match=r"increments\[7\]"):
        _core.allan_deviation(bad, dt, [1])


def test_cli_writes_curves_plot_and_a_sensor_file_that_aligns(cli, tmp_path: Path) -> None:
    log_path = tmp_path / "still.npz"
    write_log(log_path, _still(WHITE, seed=11))
    out = tmp_path / "allan"
    r = cli("allan", log_path, "--out", out)
    assert r.rc == 0, r.err
    d = json.loads((out / "allan.json").read_text())
    assert d["method"] == "the whole log" and d["samples"] == 360_000
    z = d["gyro"]["z"]
    assert abs(z["fit"]["arw_dpsh"]["value"] / 0.002 - 1.0) < 0.1
    lo, hi = z["fit"]["arw_dpsh"]["ci95"]
    assert lo <= z["fit"]["arw_dpsh"]["value"] <= hi
    c = z["curve"]
    tau = np.array(c["tau_s"])
    adev_dph = np.array(c["adev_dph"])
    assert len(adev_dph) == len(tau) == len(c["edf"]) == len(c["adev_lo68_dph"])
    assert np.all(np.array(c["adev_lo68_dph"]) < adev_dph)
    assert np.all(adev_dph < np.array(c["adev_hi68_dph"]))
    # White noise: sigma(tau) = N / sqrt(tau), N = 0.002 deg/sqrt(h) = 0.12 deg/h sqrt(s);
    # every point inside its own 99.99 % band (68 % band x 4: Wilson-Hilferty, large edf).
    half = (np.array(c["adev_hi68_dph"]) - np.array(c["adev_lo68_dph"])) / 2.0
    assert np.all(np.abs(adev_dph - 0.12 / np.sqrt(tau)) < 4.0 * half)
    assert set(d["accel"]["x"]["fit"]) == {
        "quantization_mps",
        "vrw_ug_per_sqrt_hz",
        "bias_instability_ug",
        "random_walk_ug_per_sqrt_h",
    }
    # The sensor file: read by the config models and the filter tuning as written.
    sensor = out / "sensor.toml"
    spec = load_sensor(sensor)
    tuning = Tuning.from_sensor(sensor)
    for i, axis in enumerate("xyz"):
        arw = d["gyro"][axis]["fit"]["arw_dpsh"]["value"]
        vrw = d["accel"][axis]["fit"]["vrw_ug_per_sqrt_hz"]["value"]
        assert spec.gyro.arw_dpsh[i] == pytest.approx(arw, rel=1e-12)
        assert tuning.arw_dpsh[i] == pytest.approx(max(arw, 1e-5), rel=1e-12)
        assert tuning.vrw_ug_per_sqrt_hz[i] == pytest.approx(max(vrw, 0.1), rel=1e-12)
    # ... simulates, and aligns a turning log within 3 sigma of the simulated heading.
    turning = tmp_path / "turning.csv"
    r = cli(
        "simulate", "--scheme", "improved", "--duration-s", "300", "--heading-deg", "30",
        "--sensor", sensor, "--seed", "2", "--out", turning,
    )  # fmt: skip
    assert r.rc == 0, r.err
    res = tmp_path / "align.json"
    r = cli("align", turning, "--lat-deg", "39.9", "--sensor", sensor, "--json", res)
    assert r.rc == 0, r.err
    a = json.loads(res.read_text())["carrier"]
    err_arcsec = ((a["heading_deg"] - 30.0 + 180.0) % 360.0 - 180.0) * 3600.0
    assert abs(err_arcsec) < 3.0 * a["heading_sigma_arcsec"], (err_arcsec, a)
    # The plot: PNG and SVG with labelled axes and the data drawn.
    png = (out / "allan.png").read_bytes()
    svg = (out / "allan.svg").read_text()
    assert png.startswith(b"\x89PNG")
    for label in ("cluster time tau (s)", "Allan deviation (deg/h)", "Allan deviation (µg)"):
        assert label in svg
    assert svg.count("<path") > 50


def test_plot_draws_the_points(white_result: AllanResult) -> None:
    # The z-axis points and fit are drawn in matplotlib's C2 green (#2ca02c): that colour must
    # be in both panels (gyro left, accelerometer right); a blank panel has none.
    import io

    import matplotlib.image as mpimg

    png, _ = render_figure(white_result)
    img = mpimg.imread(io.BytesIO(png))[..., :3]
    green = np.all(np.abs(img - np.array([0x2C, 0xA0, 0x2C]) / 255.0) < 0.02, axis=-1)
    half = img.shape[1] // 2
    assert green[:, :half].sum() > 100 and green[:, half:].sum() > 100


def _turning(seed: int, duration_s: float) -> ImuLog:
    spec = SensorSpec.model_validate(WHITE)
    return simulate("improved", lat_deg=39.9, rate_hz=RATE_HZ, duration_s=duration_s,
                    sensor=spec, seed=seed)  # fmt: skip


def test_turning_log_is_refused_with_the_fix(cli, tmp_path: Path) -> None:
    log_path = tmp_path / "turning.csv"
    write_log(log_path, _turning(1, 60.0))
    out = tmp_path / "out"
    line = assert_user_error(cli("allan", log_path, "--out", out), str(log_path), "turns")
    assert "--still-only" in line
    assert not out.exists()
    # Still-only on a log without a still minute: no segment, and nothing written.
    out.mkdir()
    assert_user_error(
        cli("allan", log_path, "--out", out, "--still-only"), "no still segment", "60 s"
    )
    assert no_files_left(out)


def test_still_only_pools_the_still_segments(cli, tmp_path: Path) -> None:
    # 600 s still, 120 s turning (the improved scheme), 600 s still: the detector must find
    # the two still stretches to within its 1 s window (plus the 1 s trimmed at each edge)
    # and the pooled curve must give the white noise as a single log does.
    a = _still(WHITE, seed=21, duration_s=600.0)
    b = _turning(22, 120.0)
    c = _still(WHITE, seed=23, duration_s=600.0)
    parts = (a, b, c)
    t = np.concatenate([p.t + k for p, k in zip(parts, (0.0, 600.0, 720.0), strict=True)])
    log = ImuLog(
        t=t,
        dtheta=np.concatenate([p.dtheta for p in parts]),
        dv=np.concatenate([p.dv for p in parts]),
        source="joined",
    )
    segs = [(s * DT, e * DT) for s, e in still_segments(log)]
    assert len(segs) == 2
    for (s, e), (s0, e0) in zip(segs, ((0.0, 600.0), (720.0, 1320.0)), strict=True):
        assert abs(s - s0) <= 2.0 and abs(e - e0) <= 2.0
    path = tmp_path / "joined.npz"
    write_log(path, log)
    assert_user_error(cli("allan", path, "--out", tmp_path / "x"), "turns", "--still-only")
    out = tmp_path / "still"
    r = cli("allan", path, "--out", out, "--still-only")
    assert r.rc == 0, r.err
    d = json.loads((out / "allan.json").read_text())
    assert d["method"].startswith("2 still segments")
    assert len(d["used_segments_s"]) == 2
    for axis in "xyz":
        arw = d["gyro"][axis]["fit"]["arw_dpsh"]
        assert abs(arw["value"] / 0.002 - 1.0) < 0.10
        assert abs(arw["value"] - 0.002) <= K_SIGMA * arw["sigma"]
    assert read_log(path).t.shape == t.shape


def test_bad_input_is_one_line(cli, tmp_path: Path) -> None:
    bad = tmp_path / "bad.imu"
    bad.write_text("% c\n0 0 0 0 0 0\n34 108 380 0 10 9.78\n0.1 0.1 0.1 125 125 125\n1 2 3 4 5\n")
    out = tmp_path / "out"
    assert_user_error(cli("allan", bad, "--out", out), "bad.imu", "line 5", "expected 6 fields")
    assert_user_error(cli("allan", tmp_path / "none.imu", "--out", out), "no such file")
    short = tmp_path / "short.imu"
    short.write_text("0 0 0 0 0 0\n34 108 380 0 10 9.78\n0.1 0.1 0.1 125 125 125\n1 2 3 4 5 6\n")
    assert_user_error(cli("allan", short, "--out", out), "short.imu", "expected at least 100")
    nan = tmp_path / "nan.npz"
    log = _still(WHITE, seed=1, duration_s=100.0)
    log.dtheta[50, 1] = np.nan
    write_log(nan, log)
    assert_user_error(cli("allan", nan, "--out", out), "nan.npz", "dthy", "finite")
    good = tmp_path / "still.npz"
    write_log(good, _still(WHITE, seed=1, duration_s=100.0))
    assert_user_error(
        cli("allan", good, "--out", out, "--fit-tau-min-s", "5", "--fit-tau-max-s", "1"),
        "--fit-tau-min-s",
    )
    assert_user_error(
        cli("allan", good, "--out", out, "--fit-tau-min-s", "20"),
        "still.npz: gyro x:",
        "Allan points to fit",
    )
    assert not out.exists()


def test_help_names_every_option(cli) -> None:
    r = cli("allan", "--help")
    assert r.rc == 0
    for opt in ("--out", "--still-only", "--min-still-s", "--fit-tau-min-s", "--fit-tau-max-s"):
        assert opt in r.out
