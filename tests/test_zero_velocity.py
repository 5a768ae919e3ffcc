"""The zero-velocity monitor (issue #14, Build 4): a noise model that does not overbound.

On a still base the innovation of v = 0 at the rotation axis is the accelerometer noise of one
0.1 s filter step (the tuning's VRW, in the state) plus the base's micro-motion, a velocity noise
bounded at every sample (sigma_v, read from the log: the intercept of the accelerometers'
cluster line). A fixed 1 mm/s overbounded a still FOG 30-fold (mean NIS 0.015, a disturbance
seen only at 10 mm/s); now the mean NIS is 1 on every grade and a 0.5 mm/s bump is caught. The
disturbance shapes are those of ``bench/disturbance_power.py``.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path

import pytest

from conftest import Run, load_script
from rotalign.align import AlignOptions, align
from rotalign.io import write_log
from rotalign.sim import simulate

power = load_script("bench/disturbance_power.py")

MONITORS = {"innovation_velocity", "disturbance"}


def _log(grade: str, seed: int, scheme: str = "improved") -> object:
    return simulate(
        scheme,
        lat_deg=45.0,
        duration_s=480.0,
        sensor=grade,
        seed=seed,
        heading_deg=30.0,
        pitch_deg=0.7,
        roll_deg=-0.4,
    )


@pytest.mark.parametrize("grade", ["mems", "paper", "rlg"])
def test_clean_logs_give_a_mean_nis_of_one_on_every_grade(grade: str) -> None:
    # 14,400 scalar updates of chi2_1 (480 s, 3 axes, 0.1 s): the mean has a sigma of
    # sqrt(2/14,400) = 0.012, so [0.94, 1.06] is a 5-sigma band. The old 1 mm/s gave 0.015
    # (FOG), 0.03 (RLG) and 0.15 (MEMS): below the band by 80 sigma and more.
    r = align(_log(grade, 41), lat_deg=45.0, height_m=50.0, tuning=grade)
    nis = r.diagnostics["zero_velocity_mean_nis"]
    assert 0.94 < nis < 1.06, nis
    assert not {w.code for w in r.warnings} & MONITORS, r.warnings
    old = align(
        _log(grade, 41),
        lat_deg=45.0,
        height_m=50.0,
        tuning=grade,
        options=AlignOptions(velocity_noise_mps=0.001),
    )
    assert old.diagnostics["zero_velocity_mean_nis"] < 0.2


@pytest.mark.parametrize("shape", ["bump", "walk"])
def test_a_person_on_the_base_is_caught_where_it_was_not(shape: str) -> None:
    # A 0.5 mm/s peak (the paper FOG, whose one-step noise is 31 um/s): a bump changes the
    # velocity by up to 0.31 mm/s within one step, a 2 Hz walk by 0.59 mm/s, 10-19 sigma and
    # beyond the 5.6-sigma family gate. The old 1 mm/s saw nothing below 5-10 mm/s
    # (bench/disturbance_power.py). The heading stays within 3 sigma.
    log = power.disturbed(_log("paper", 42), shape, 0.5e-3)
    r = align(log, lat_deg=45.0, height_m=50.0, tuning="paper")
    found = [(w.code, list(w.intervals)) for w in r.warnings]
    assert power.caught(found, power.SHAPES[shape][1]), r.warnings
    truth = log.meta["truth"]["imu_end"]["heading_deg"]  # type: ignore[attr-defined]
    err = ((r.imu.heading_deg - truth + 180.0) % 360.0 - 180.0) * 3600.0
    assert abs(err) < 3.0 * r.imu.heading_sigma_arcsec, err
    old = align(
        log,
        lat_deg=45.0,
        height_m=50.0,
        tuning="paper",
        options=AlignOptions(velocity_noise_mps=1e-3),
    )
    assert not power.caught([(w.code, list(w.intervals)) for w in old.warnings], 10.0)


def test_noisier_accelerometers_than_tuned_are_named_and_the_advice_works(
    cli: Callable[..., Run], tmp_path: Path
) -> None:
    # The paper FOG's accelerometers at 13 ug/sqrt(Hz) tuned as 10 (1.3x: below the 1.5x of
    # tuning_mismatch): the zero-velocity NIS is 1.69 throughout, above every window's chi2
    # bound (1.33 for 300 updates at 1e-3 over 48 windows), so innovation_velocity names
    # --vrw-ugrthz; following it with the sensor's 13 leaves no monitor warning.
    from rotalign.config import load_sensor

    paper = load_sensor("paper")
    noisy = paper.model_copy(
        update={"accel": paper.accel.model_copy(update={"vrw_ug_per_sqrt_hz": (13.0,) * 3})}
    )
    log = simulate("improved", lat_deg=39.9, duration_s=480.0, sensor=noisy, seed=43)
    path = tmp_path / "fog.csv"
    write_log(path, log)
    site = ("--lat-deg", "39.9", "--sensor", "paper")
    r = cli("align", path, *site, "--json", tmp_path / "a.json")
    assert r.rc == 0, r.err
    d = json.loads((tmp_path / "a.json").read_text())
    (w,) = [w for w in d["warnings"] if w["code"] == "innovation_velocity"]
    assert "--vrw-ugrthz" in w["message"] and w["windows_flagged"] == w["windows"], w
    r = cli("align", path, *site, "--vrw-ugrthz", "13", "--json", tmp_path / "b.json")
    assert r.rc == 0, r.err
    d = json.loads((tmp_path / "b.json").read_text())
    assert not {w["code"] for w in d["warnings"]} & MONITORS, d["warnings"]
