"""A moored ship (issue #15): sea-state files, the swaying simulator's truth, base detection.

The simulator's increments are tested against finite differences and a 480 s strapdown run in
the core (``sea.rs``); here: the sea-state files' errors, the truth the metadata records against
the sea state's own closed form, and the detector on still logs of every grade (no false
alarm, no change) and on the issue's sea states (found, and named as the cause).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from importlib import resources
from pathlib import Path

import numpy as np
import pytest

from conftest import DATA, Run, assert_user_error
from rotalign._errors import ConfigError
from rotalign.align import align
from rotalign.base import detect_base
from rotalign.readers import read_log
from rotalign.sea import SEA_PRESETS, load_sea
from rotalign.sim import simulate

ARM = (0.5, 2.0, 3.0)  # the IMU position from the ship's centre of rotation, m


def _wave(w: object, t: float, amplitude: str) -> float:
    return float(getattr(w, amplitude)) * math.sin(
        2.0 * math.pi * t / float(w.period_s) + math.radians(w.phase_deg)
    )


@pytest.mark.parametrize(
    ("text", "needle"),
    [
        ("pitch = [{amplitude_deg = 50, period_s = 9}]", "pitch[0].amplitude_deg: expected"),
        ("roll = [{amplitude_deg = 1, period_s = 0.2}]", "roll[0].period_s: expected a period"),
        # A unit mistake names the field the motion needs.
        ("heave = [{amplitude_deg = 1, period_s = 8}]", "heave[0].amplitude_m: missing"),
        ("swell = []", "swell: unknown field"),
        ("yaw = 3", "yaw: expected a list"),
        # A motion given by its spectrum: errors name the motion's field.
        (
            'roll = {spectrum = "jonswap", significant_amplitude_deg = 2}',
            "roll.peak_period_s: missing",
        ),
        (
            'roll = {spectrum = "bretschneider", significant_amplitude_deg = 2, peak_period_s = 9}',
            "roll.spectrum: input should be",
        ),
        (
            'heave = {spectrum = "jonswap", significant_amplitude_deg = 1, peak_period_s = 8}',
            "heave.significant_amplitude_m: missing",
        ),
        (
            'pitch = {spectrum = "pierson-moskowitz", significant_amplitude_deg = 1, '
            "peak_period_s = 8, gamma = 5}",
            "pitch.gamma: JONSWAP's peak enhancement",
        ),
        (
            'yaw = {spectrum = "jonswap", significant_amplitude_deg = 1, peak_period_s = 20, '
            "components = 40.0}",
            "yaw.components: expected a whole number",
        ),
        (
            'pitch = {spectrum = "jonswap", significant_amplitude_deg = 1, peak_period_s = 1.5}',
            "pitch.peak_period_s: expected a peak period",
        ),
    ],
)
def test_bad_sea_files_are_one_line_errors_naming_the_field(
    tmp_path: Path, cli: Callable[..., Run], text: str, needle: str
) -> None:
    f = tmp_path / "sea.toml"
    f.write_text(text + "\n")
    out = tmp_path / "x.csv"
    line = assert_user_error(cli("simulate", "--sea", f, "--out", out), str(f), needle)
    assert "Traceback" not in line
    assert not out.exists()


def test_unknown_sea_preset_lists_the_presets(tmp_path: Path, cli: Callable[..., Run]) -> None:
    run = cli("simulate", "--sea", "stormy", "--out", tmp_path / "x.csv")
    assert_user_error(run, "stormy", *SEA_PRESETS)


def test_a_spectrum_sea_is_drawn_found_and_aligned_within_sigma(tmp_path: Path) -> None:
    # A calm quay written as spectra (JONSWAP roll and pitch, Pierson-Moskowitz yaw and heave).
    # The record keeps the drawn lines and says where they came from; the detector finds the
    # sway with its dominant line near the roll's peak (a random sea's strongest line is one
    # of the lines near the peak: within the peak's half width of 0.09 omega_p plus the
    # periodogram's resolution T^2/480 s); the default alignment takes the swaying-base model
    # and is right within 3 sigma (a 0.3 % two-sided chance per angle for an honest sigma).
    sea = tmp_path / "quay.toml"
    sea.write_text(
        'description = "a quay"\n'
        'roll = {spectrum = "jonswap", significant_amplitude_deg = 2.0, peak_period_s = 11.0,'
        " gamma = 5.0, seed = 3}\n"
        'pitch = {spectrum = "jonswap", significant_amplitude_deg = 1.0, peak_period_s = 8.0,'
        " seed = 4}\n"
        'yaw = {spectrum = "pierson-moskowitz", significant_amplitude_deg = 0.6,'
        " peak_period_s = 25.0, components = 20, seed = 5}\n"
        'heave = {spectrum = "pierson-moskowitz", significant_amplitude_m = 0.2,'
        " peak_period_s = 8.0, seed = 6}\n"
    )
    spec = load_sea(sea)
    assert len(spec.roll) == 40 and len(spec.yaw) == 20
    assert spec.description.startswith("a quay; pitch 1 deg significant, jonswap gamma 3.3")
    roll_var = sum(w.amplitude_deg**2 / 2.0 for w in spec.roll)
    assert roll_var == pytest.approx(1.0, rel=1e-12)  # (A_s / 2)^2 = 1 deg^2
    log = simulate("improved", sensor="paper", seed=16, sea=sea, lever_arm_to_motion_centre_m=ARM)
    assert log.meta["sea"]["description"] == spec.description
    base = detect_base(log)
    assert base.model == "swaying", base
    assert base.roll is not None and base.roll.swaying
    assert abs(base.roll.period_s - 11.0) < 0.09 * 11.0 + 11.0**2 / 480.0, base.roll
    r = align(log, lat_deg=39.9, tuning="paper")
    assert r.base is not None and r.base.model == "swaying"
    assert [w.code for w in r.warnings] == [], r.warnings
    truth = log.meta["truth"]["imu_end"]
    imu = r.imu.to_dict()
    for name in ("heading", "pitch", "roll"):
        err = (imu[f"{name}_deg"] - truth[f"{name}_deg"] + 180.0) % 360.0 - 180.0
        assert abs(err) * 3600.0 < 3.0 * imu[f"{name}_sigma_arcsec"], (name, err, imu)


def test_metadata_records_the_sway_and_the_attitude_at_the_last_sample() -> None:
    # The carrier's attitude at the end is the sea state's own closed form (PSINS Euler
    # angles about the mean attitude: heading = mean - yaw), independent of the generator.
    log = simulate(
        "improved",
        sensor="ideal",
        duration_s=37.3,
        heading_deg=30.0,
        sea="moderate",
        lever_arm_to_motion_centre_m=ARM,
    )
    sea = load_sea("moderate")
    t = float(log.t[-1])
    end = log.meta["truth"]["carrier_end"]
    pitch = sum(_wave(w, t, "amplitude_deg") for w in sea.pitch)
    roll = sum(_wave(w, t, "amplitude_deg") for w in sea.roll)
    yaw = sum(_wave(w, t, "amplitude_deg") for w in sea.yaw)
    # Round trip through a DCM: 1e-9 deg.
    assert end["pitch_deg"] == pytest.approx(pitch, abs=1e-9)
    assert end["roll_deg"] == pytest.approx(roll, abs=1e-9)
    assert end["heading_deg"] == pytest.approx(30.0 - yaw, abs=1e-9)
    assert log.meta["sea"]["name"] == "moderate"
    assert log.meta["sea"]["lever_arm_to_motion_centre_m"] == list(ARM)
    # The IMU's velocity: heave dominates; v_up = sum(a w cos) + the lever arm's share
    # (|omega x l| <= 2 deg/s x 3.6 m = 0.13 m/s), so within 0.15 m/s of the heave rate.
    heave_rate = sum(
        w.amplitude_m
        * 2.0
        * math.pi
        / w.period_s
        * math.cos(2.0 * math.pi * t / w.period_s + math.radians(w.phase_deg))
        for w in sea.heave
    )
    assert log.meta["truth"]["velocity_end_mps"][2] == pytest.approx(heave_rate, abs=0.15)


@pytest.mark.parametrize("sensor", ["mems", "paper", "rlg"])
def test_still_logs_of_every_grade_stay_still(sensor: str) -> None:
    # On a still base the residual is the sensor noise: its robust scale over the predicted
    # noise is 1 +- sqrt(2/N) (N = 479 blocks: +-0.07; quantised RLG gyros read 0.2-0.3,
    # their block means being far quieter than white noise of the same sample scatter);
    # the threshold is 3.
    log = simulate("improved", sensor=sensor, seed=11, pitch_deg=1.0, roll_deg=-0.7)
    base = detect_base(log)
    assert base.model == "still", base
    for line in (base.pitch, base.roll, base.yaw, base.heave):
        assert line is not None
        assert line.rms < 1.5 * line.noise, (sensor, line)


@pytest.mark.parametrize("sea", ["calm", "moderate", "rough", "anchor"])
def test_every_sea_state_is_found_on_the_paper_fog(sea: str) -> None:
    log = simulate("improved", sensor="paper", seed=12, sea=sea, lever_arm_to_motion_centre_m=ARM)
    base = detect_base(log)
    assert base.model == "swaying", base
    spec = load_sea(sea)
    if sea == "anchor":
        # Only the yaw swings: 2 deg over the log; a linear trend is a z-gyro bias to the
        # detector, the rest is a half-cosine's curvature, hundreds of arcsec.
        assert base.yaw is not None and base.yaw.swaying
        assert base.yaw_wander_arcsec is not None and base.yaw_wander_arcsec > 100.0
        return
    # The dominant lines: periods within the periodogram's resolution T^2/480 s, amplitudes
    # within 15 % (one line per channel; Euler coupling and leakage are below a few %).
    for got, waves in ((base.pitch, spec.pitch), (base.roll, spec.roll), (base.yaw, spec.yaw)):
        assert got is not None and got.swaying
        main = max(waves, key=lambda w: w.amplitude_deg)
        assert abs(got.period_s - main.period_s) < main.period_s**2 / 480.0 + 0.2, (got, main)
        assert got.amplitude == pytest.approx(main.amplitude_deg, rel=0.15)


def test_default_align_uses_the_swaying_base_model_and_is_right_within_sigma(
    tmp_path: Path, cli: Callable[..., Run]
) -> None:
    log = tmp_path / "calm.csv"
    made = cli(
        "simulate",
        "--sensor",
        "paper",
        "--seed",
        "13",
        "--sea",
        "calm",
        "--lever-arm-to-motion-centre-m",
        *map(str, ARM),
        "--out",
        log,
    )
    assert made.rc == 0, made.err
    js = tmp_path / "a.json"
    run = cli("align", log, "--sensor", "paper", "--lat-deg", "39.9", "--json", js)
    import json

    out = json.loads(js.read_text())
    assert out["base"]["model"] == "swaying"
    assert out["base"]["handled_by"].startswith("swaying-base model")
    # The model handles calm sea: no warning at all (none naming a wrong cause, and no
    # base_swaying: the answer is valid), and the heading, pitch and roll at the last sample
    # within 3 sigma of the truth (a 0.3 % two-sided chance per angle for an honest sigma).
    assert out["warnings"] == [], out["warnings"]
    meta = json.loads(js.read_text())["config"]["log"]
    assert meta["has_theta"]
    truth = read_log(log).meta["truth"]["imu_end"]
    imu = out["imu"]
    for name in ("heading", "pitch", "roll"):
        err = (imu[f"{name}_deg"] - truth[f"{name}_deg"] + 180.0) % 360.0 - 180.0
        assert abs(err) * 3600.0 < 3.0 * imu[f"{name}_sigma_arcsec"], (name, err, imu)
    line = run.out + run.err
    assert "base: swaying (detected:" in line and "swaying-base model" in line
    # The advice "--base still only if the motion is not the carrier's", followed: the
    # still-base checks speak again, and the base is recorded as given.
    js2 = tmp_path / "b.json"
    cli("align", log, "--sensor", "paper", "--lat-deg", "39.9", "--base", "still", "--json", js2)
    out2 = json.loads(js2.read_text())
    assert out2["base"] == {**out2["base"], "model": "still", "source": "given"}
    assert "base_swaying" not in [w["code"] for w in out2["warnings"]]


def test_a_swaying_log_without_the_encoder_angle_keeps_the_warning() -> None:
    # The one case the swaying-base model cannot take: without theta the carrier's rate is not
    # separable from the table's. The still-base answer then carries base_swaying, which says
    # so and names the fix, and no still-base check names a wrong cause.
    from dataclasses import replace

    log = simulate("improved", sensor="paper", seed=5, sea="calm", lever_arm_to_motion_centre_m=ARM)
    r = align(replace(log, theta=None), lat_deg=39.9, tuning="paper")
    assert r.base is not None and r.base.swaying and not r.base.handled_by
    codes = [w.code for w in r.warnings]
    assert codes[0] == "base_swaying", codes
    assert "encoder angle" in r.warnings[0].message
    assert not {"axis_tilt", "latitude_mismatch"} & set(codes), codes


@pytest.mark.parametrize("sensor", ["mems", "paper", "rlg"])
def test_a_still_log_is_aligned_exactly_as_before(sensor: str) -> None:
    # The detector only reads the log and a still base takes no sway state: the answer with
    # --base auto equals --base still to the last bit on every grade (the issue's "not more
    # than 0.1 sigma" with margin), and no warning is added.
    log = simulate("improved", sensor=sensor, seed=14, duration_s=240.0)
    auto = align(log, lat_deg=39.9, tuning=sensor)
    still = align(log, lat_deg=39.9, tuning=sensor, base="still")
    assert auto.base is not None and auto.base.model == "still"
    assert auto.imu.to_dict() == still.imu.to_dict()
    assert [w.code for w in auto.warnings] == [w.code for w in still.warnings]


@pytest.mark.parametrize(
    ("sea", "aid", "limit"), [("calm", "heading", 1.5), ("rough", "off", None)]
)
def test_sea_monte_carlo_subset_is_honest_and_near_the_bound(
    sea: str, aid: str, limit: float | None
) -> None:
    # A cheap subset of bench/sea_mc.py (60 runs per row there): 16 runs, the sea's phases
    # drawn per run. RMS/sigma of heading, pitch and roll inside the two-sided 99 % chi-square
    # band of 16 runs ([0.56, 1.46]); in calm sea with the aid the heading RMS below 1.5x the
    # still-base bound times the band's upper edge (a true RMS at the limit exceeds that with
    # 0.5 %; the bench measures 1.15x on 60 runs). Rough sea without the aid is the hardest
    # honesty case (the largest linear motion, no yaw information).
    from rotalign.align import AlignOptions
    from rotalign.montecarlo import chi_ratio_band, monte_carlo

    runs = 16
    mc = monte_carlo(
        "improved",
        runs=runs,
        seed=15,
        sensor="paper",
        sea=sea,
        lever_arm_to_motion_centre_m=ARM,
        options=AlignOptions(encoder=aid),
        sea_phases="random",
    )
    assert mc.config["base"] == "swaying"
    lo, hi = chi_ratio_band(runs)
    rms = np.sqrt(np.mean(mc.error_arcsec**2, axis=0))
    sigma = np.sqrt(np.mean(mc.sigma_arcsec**2, axis=0))
    for ratio in rms / sigma:
        assert lo <= ratio <= hi, (rms, sigma, lo, hi)
    if limit is not None:
        assert rms[0] <= limit * mc.noise_bound_arcsec * hi, (rms, mc.noise_bound_arcsec)


def test_rough_sea_heading_does_not_depend_on_the_xy_scale_anisotropy() -> None:
    # The x/y gyro scale factors' anisotropy (s_x - s_y)/2 turns the sway rate at twice the
    # table angle; the rough sea's rolls (9 s, 12 s) beat with 2-theta's 10 s on the improved
    # scheme (18 deg/s) and rectify it into a drift. The sway makes it observable and the
    # filter estimates it, so two sensors that differ only in it (5 ppm and -20 ppm, the same
    # seeds: the same noise and sea) must give nearly the same heading. Considered instead of
    # estimated, the pair differs by the full sensitivity, about 9 arcsec per ppm here (over
    # 1 sigma for the 25 ppm apart); estimated, only the posterior's share remains. Gate: the
    # paired difference's RMS below a quarter of the heading sigma.
    from rotalign.align import AlignOptions
    from rotalign.config import load_sensor
    from rotalign.montecarlo import monte_carlo

    paper = load_sensor("paper")

    def heading(scale_ppm: list[float]) -> tuple[np.ndarray, float]:
        gyro = paper.gyro.model_copy(update={"scale_factor_ppm": scale_ppm})
        mc = monte_carlo(
            "improved",
            runs=6,
            seed=15,
            sea="rough",
            sensor=paper.model_copy(update={"gyro": gyro}),
            tuning="paper",
            lever_arm_to_motion_centre_m=ARM,
            options=AlignOptions(encoder="off"),
            sea_phases="random",
        )
        return mc.error_arcsec[:, 0], float(np.sqrt(np.mean(mc.sigma_arcsec[:, 0] ** 2)))

    (a, sigma), (b, _) = heading([20.0, 10.0, 15.0]), heading([-5.0, 35.0, 15.0])
    assert np.sqrt(np.mean((a - b) ** 2)) < 0.25 * sigma, (a - b, sigma)


#: Coupling 1-sigma sets, arcsec: the paper sensor's, and one whose cross-couplings (xy, yx,
#: zx, zy) are six times its axis misalignments (xz, yz), the one figure a tuning carries.
COUPLING_SETS = {
    "paper": dict.fromkeys(("xy", "xz", "yx", "yz", "zx", "zy"), 10.0),
    "cross 60": {"xy": 60.0, "xz": 10.0, "yx": 60.0, "yz": 10.0, "zx": 60.0, "zy": 60.0},
}


@pytest.mark.parametrize("couplings", sorted(COUPLING_SETS))
def test_coarse_stage_sigma_holds_at_sea_with_the_couplings_drawn_per_unit(
    tmp_path: Path, couplings: str
) -> None:
    # The coarse stage at sea solves for the six gyro cross-couplings with the tuning's prior
    # (each the sensor file's value, at least the axis misalignment): the sway's rates through
    # them rectify into a drift the still model reads as heading. A coupling is a constant of
    # the instrument, so each run is one unit with its own couplings drawn from the file's
    # values (and its own sea phases and noise), tuned by that file, and the coarse
    # attitude at the log's start against the coarse sigma must give RMS/sigma of heading,
    # pitch and roll inside the two-sided 99 % chi-square band of 16 runs ([0.56, 1.46]; one
    # level sigma for pitch and roll). The couplings' share of the velocity is checked against
    # the strapdown in the core (coarse::sea tests). 240 s logs: the coarse window is 120 s.
    # With one prior for all six (the tuning's 10" axis figure), "cross 60" gave heading
    # RMS/sigma 5.0 on 24 runs (the prior pulls the large couplings to zero).
    from rotalign.align import AlignOptions
    from rotalign.montecarlo import chi_ratio_band, monte_carlo, with_drawn_couplings

    sigma = COUPLING_SETS[couplings]
    text = (resources.files("rotalign") / "data" / "sensors" / "paper.toml").read_text()
    line = next(x for x in text.splitlines() if x.startswith("misalignment_arcsec"))
    sensor = tmp_path / "sensor.toml"
    values = ", ".join(f"{k} = {v}" for k, v in sigma.items())
    sensor.write_text(text.replace(line, f"misalignment_arcsec = {{ {values} }}"))
    runs, rng = 16, np.random.default_rng(15)
    err, sig = [], []
    for i in range(runs):
        mc = monte_carlo(
            "improved",
            runs=1,
            first=i,
            seed=15,
            duration_s=240.0,
            sensor=with_drawn_couplings(sensor, sigma, rng),
            tuning=sensor,
            sea="calm",
            lever_arm_to_motion_centre_m=ARM,
            options=AlignOptions(encoder="off"),
            sea_phases="random",
        )
        err.append(mc.coarse_error_arcsec[0])
        sig.append(mc.coarse_sigma_arcsec[0])
    lo, hi = chi_ratio_band(runs)
    ratio = np.sqrt(np.mean(np.square(err), axis=0) / np.mean(np.square(sig), axis=0))
    assert np.all((ratio >= lo) & (ratio <= hi)), (ratio, lo, hi)


def test_the_recorded_rlg_vehicle_log_reads_still() -> None:
    # PSINS's ring-laser log of a still vehicle with disturbance bursts (people boarding):
    # bursts are not sway, and the robust scale ignores them (its first 480 s do show a
    # 0.01 deg / 3 s rocking above the RLG's noise; see docs/guide.md, "On a ship").
    log = read_log(DATA / "psins-lasergyro" / "lasergyro.imu")
    assert detect_base(log).model == "still"
    assert np.isfinite(log.dtheta).all()


def test_montecarlo_at_sea_records_the_sea_and_a_still_sea_changes_nothing() -> None:
    from rotalign.montecarlo import monte_carlo
    from rotalign.sea import SeaSpec

    kw = {"runs": 2, "duration_s": 90.0, "rate_hz": 50.0, "sensor": "paper"}
    still = monte_carlo("improved", **kw)  # type: ignore[arg-type]
    # A sea state with no motion is a still carrier: the same closed-form truth, bit for bit.
    calm_water = monte_carlo("improved", sea=SeaSpec(), **kw)  # type: ignore[arg-type]
    np.testing.assert_array_equal(still.error_arcsec, calm_water.error_arcsec)
    moving = monte_carlo(
        "improved",
        sea="calm",
        lever_arm_to_motion_centre_m=ARM,
        **kw,  # type: ignore[arg-type]
    )
    assert moving.config["sea"]["name"] == "calm"
    assert moving.config["sea"]["lever_arm_to_motion_centre_m"] == list(ARM)


def test_sea_phases_random_draws_a_new_sea_per_run_and_fixed_repeats_one(
    tmp_path: Path, cli: Callable[..., Run]
) -> None:
    # An ideal sensor has no noise: two runs on one sea realisation ("fixed") must give the
    # same errors to the bit (the runs differ only by their seeds' noise, here none), two runs
    # on their own seas ("random", the default of the API, the command and the sweep) must
    # not. The command records which it used.
    import json

    common = [
        "montecarlo",
        "--sensor",
        "ideal",
        "--runs",
        "2",
        "--duration-s",
        "90",
        "--imu-rate-hz",
        "50",
        "--sea",
        "calm",
        "--lever-arm-to-motion-centre-m",
        *map(str, ARM),
    ]
    errors = {}
    for phases in ("fixed", None):
        out = tmp_path / f"{phases}.json"
        extra = [] if phases is None else ["--sea-phases", phases]
        run = cli(*common, *extra, "--json", out)
        assert run.rc == 0, run.err
        d = json.loads(out.read_text())
        assert d["config"]["sea_phases"] == (phases or "random")
        errors[phases] = np.array(d["runs"]["error_arcsec"])
    assert np.array_equal(errors["fixed"][0], errors["fixed"][1])
    assert not np.allclose(errors[None][0], errors[None][1])


def test_sweep_axes_gain_the_sea_state_and_the_lever_arm(tmp_path: Path) -> None:
    from rotalign.sweep.spec import load_spec

    f = tmp_path / "s.toml"
    f.write_text(
        '[sweep]\nseeds = 1\n[base]\nduration_s = 120.0\n[axes]\nsea = ["none", "calm"]\n'
        "lever_arm_to_motion_centre_m = [[0.0, 0.0, 0.0], [0.5, 2.0, 3.0]]\n"
    )
    points = load_spec(f).points()
    assert len(points) == 4
    by = {(str(p.params["sea"]), p.motion_lever): p for p in points}
    assert by[("none", (0.0, 0.0, 0.0))].sea is None
    assert by[("calm", (0.5, 2.0, 3.0))].sea == load_sea("calm")
    # A still point keeps the key it had before sea states existed (stores stay resumable).
    g = tmp_path / "t.toml"
    g.write_text("[sweep]\nseeds = 1\n[base]\nduration_s = 120.0\n")
    assert load_spec(g).points()[0].key == by[("none", (0.0, 0.0, 0.0))].key
    assert len({p.key for p in points}) == 4
    # The sea's phases: random by default, fixed when asked, part of a swaying point's key.
    assert by[("calm", (0.5, 2.0, 3.0))].sea_phases == "random"
    h = tmp_path / "u.toml"
    h.write_text(f.read_text().replace("[axes]", '[axes]\nsea_phases = ["random", "fixed"]'))
    # 8 points, 7 keys: on the still carrier without a lever arm the phases change nothing.
    assert len({p.key for p in load_spec(h).points()}) == 7
    bad = tmp_path / "v.toml"
    bad.write_text(f.read_text().replace("[base]", '[base]\nsea_phases = "sometimes"'))
    with pytest.raises(ConfigError, match="sea_phases: expected random or fixed"):
        load_spec(bad).points()


def test_a_swing_at_anchor_is_aligned_with_an_honest_sigma() -> None:
    # The gyros follow a slow yaw exactly; only the encoder aid (a constant carrier heading)
    # breaks. Default options detect the swing and turn the aid off: no warning, and the
    # answer within its sigma. 12 runs: RMS/sigma of heading, pitch, roll inside the two-sided
    # 99 % chi-square band of N = 12 ([0.53, 1.53]); with the aid on it is ~15 (docs/guide.md).
    from rotalign.align import AlignOptions
    from rotalign.montecarlo import chi_ratio_band, monte_carlo

    log = simulate(
        "improved", sensor="paper", seed=21, sea="anchor", lever_arm_to_motion_centre_m=ARM
    )
    r = align(log, lat_deg=39.9, tuning="paper")
    assert r.base is not None and r.base.slow_yaw_only and r.base.handled_by
    assert r.config["options"]["encoder_used"] == "off"
    assert r.warnings == []
    mc = monte_carlo(
        "improved",
        runs=12,
        seed=21,
        sensor="paper",
        sea="anchor",
        lever_arm_to_motion_centre_m=ARM,
        options=AlignOptions(encoder="off"),
    )
    lo, hi = chi_ratio_band(12)
    rms = np.sqrt(np.mean(mc.error_arcsec**2, axis=0))
    sigma = np.sqrt(np.mean(mc.sigma_arcsec**2, axis=0))
    for ratio in rms / sigma:
        assert lo <= ratio <= hi, (rms, sigma, lo, hi)
