"""The sweep engine in-process (threads executor): physics through the axes, reproducibility,
resume without duplicates, failed runs recorded."""

from __future__ import annotations

import math
from pathlib import Path

import pyarrow.parquet as pq
import pytest

import rotalign.sweep.task as task_mod
from rotalign.montecarlo import chi_ratio_band
from rotalign.sweep import Criterion, SweepSpec, load_spec, run_sweep
from rotalign.sweep.store import Store

OMEGA_IE = 7.292115e-5  # rad/s, WGS-84
ARCSEC = math.pi / 180.0 / 3600.0


def _by(result, **params):
    hits = [
        e for e in result.summary["points"] if all(e["params"][k] == v for k, v in params.items())
    ]
    assert len(hits) == 1, params
    return hits[0]


def test_asymmetry_and_encoder_axes_give_the_known_deterministic_heading() -> None:
    # Noise-free IMU with only the rotation-axis asymmetry 7 ppm, scheme (c), 480 s at 39.9 N,
    # the 12-state filter: the heading error accumulates about half of 42 moves x 7e-6 x pi,
    # -96" (the paper's y-gyro case, derived independently in the physics notes); the encoder
    # heading measurement makes the axis errors observable and leaves about -0.1". The filter
    # covariance depends on the data only through the attitude it linearises about (a 96"
    # = 5e-4 rad change), so sigma agrees with and without the error to well within 1e-4.
    spec = SweepSpec(
        base={"sensor": "ideal", "tune": "navigation-grade", "scheme": "improved"},
        axes={
            "sensor.gyro.asymmetry_ppm": [[0.0, 0.0, 0.0], [0.0, 0.0, 7.0]],
            "align.encoder": ["off", "heading"],
        },
        seeds=1,
    )
    r = run_sweep(spec, executor="threads", workers=2)
    asym = "sensor.gyro.asymmetry_ppm"
    off7 = _by(r, **{asym: "[0.0,0.0,7.0]", "align.encoder": "off"})
    on7 = _by(r, **{asym: "[0.0,0.0,7.0]", "align.encoder": "heading"})
    off0 = _by(r, **{asym: "[0.0,0.0,0.0]", "align.encoder": "off"})
    # 3 % covers the notes' rounding to whole arcsec and the period phase at 480 s.
    assert off7["heading_mean_arcsec"] == pytest.approx(-96.0, rel=0.03)
    assert abs(on7["heading_mean_arcsec"]) < 1.0
    assert abs(off0["heading_mean_arcsec"]) < 0.5  # an ideal IMU: only integration round-off
    assert off7["heading_sigma_arcsec"] == pytest.approx(off0["heading_sigma_arcsec"], rel=1e-4)


def test_noise_only_rms_follows_the_bound_and_the_filter_sigma() -> None:
    # ARW 0.001 deg/sqrt(h), VRW 10 ug/sqrt(Hz) and fresh turn-on biases drawn from the
    # filter's own priors (0.02 deg/h, 50 ug), so truth and model agree: the bound
    # N/(Omega cos L sqrt(T)) is computed here from the constants and scales as 1/sqrt(T),
    # exactly 2x from 480 s to 120 s; at 480 s the RMS over 30 seeds of a consistent filter lies
    # in the two-sided 99 % chi-square band of its sigma.
    seeds = 30
    spec = SweepSpec(
        base={
            "sensor": "ideal",
            "sensor.gyro.arw_dpsh": 0.001,
            "sensor.accel.vrw_ug_per_sqrt_hz": 10.0,
            "tune": "navigation-grade",
            "imu_rate_hz": 50.0,
        },
        axes={"duration_s": [120.0, 480.0]},
        seeds=seeds,
        seed=7,
        batch=10,
    )
    r = run_sweep(spec, executor="threads", workers=2)
    n = 0.001 * math.pi / 180.0 / 60.0  # rad/sqrt(s)
    lo, hi = chi_ratio_band(seeds, 0.99)
    for e in r.summary["points"]:
        t = e["params"]["duration_s"]
        bound = n / (OMEGA_IE * math.cos(math.radians(39.9)) * math.sqrt(t)) / ARCSEC
        assert e["noise_bound_arcsec"] == pytest.approx(bound, rel=1e-6)
        assert e["ok"] == seeds and e["failed"] == 0
        ratio = e["heading_rms_arcsec"] / e["heading_sigma_arcsec"]
        # At 120 s sigma still carries part of the 0.5 deg heading prior, larger than the coarse
        # stage's real error, so the filter may only be conservative there (RMS below sigma).
        assert (lo if t == 480.0 else 0.0) <= ratio <= hi, (t, ratio, lo, hi)
        # The filter cannot beat the white-noise limit (it is a lower bound, within 5 %).
        assert e["heading_sigma_arcsec"] >= 0.95 * bound
    short, long_ = (_by(r, duration_s=t) for t in (120.0, 480.0))
    assert short["noise_bound_arcsec"] / long_["noise_bound_arcsec"] == pytest.approx(2.0)
    assert r.summary["best"]["params"]["duration_s"] == 480.0


def _small(tmp_path: Path, seeds: int = 3, batch: int = 2) -> SweepSpec:
    p = tmp_path / "s.toml"
    p.write_text(
        f"[sweep]\nseeds = {seeds}\nbatch = {batch}\nseed = 5\n"
        "[base]\nduration_s = 40\nimu_rate_hz = 20\nsensor = 'paper'\n"
        "[axes]\nscheme = ['typical', 'improved']\nrate_dps = [9, 18]\n"
    )
    return load_spec(p)


def _rows(result) -> dict[tuple[str, int], tuple[float, ...]]:
    out = {}
    for h, rows in result.rows.items():
        for i, s in enumerate(rows["seed"]):
            out[(h, s)] = tuple(rows[k][i] for k in ("heading_err_arcsec", "heading_sigma_arcsec"))
    return out


def test_any_subset_and_any_batching_reproduce_each_run(tmp_path: Path) -> None:
    full = run_sweep(_small(tmp_path, seeds=5, batch=5), executor="threads")
    part = run_sweep(_small(tmp_path, seeds=3, batch=1), executor="threads")
    a, b = _rows(full), _rows(part)
    assert len(a) == 4 * 5 and len(b) == 4 * 3
    assert {k: a[k] for k in b} == b  # bit for bit: seeds depend only on (base seed, run)


def test_rerun_on_the_same_out_resumes_and_never_duplicates(tmp_path: Path) -> None:
    out = tmp_path / "out"
    spec = _small(tmp_path)
    first = run_sweep(spec, out, executor="threads")
    assert first.added == 12
    again = run_sweep(spec, out, executor="threads")
    assert again.added == 0
    table = pq.read_table(out / "runs.parquet")
    assert table.num_rows == 12
    # Lose a third of the rows (as if those tasks had not finished): only they are rerun.
    keep = table.slice(0, 8)
    pq.write_table(keep, out / "runs.parquet")
    resumed = run_sweep(spec, out, executor="threads")
    assert resumed.added == 4
    assert _rows(resumed) == _rows(first)
    keys = pq.read_table(out / "runs.parquet").select(["point_hash", "seed"]).to_pylist()
    assert len(keys) == len({(k["point_hash"], k["seed"]) for k in keys}) == 12
    for name in ("points.csv", "summary.json", "axes.png", "heatmap.png", "spec.json"):
        assert (out / name).stat().st_size > 0


def test_parts_left_by_a_crash_are_merged_once(tmp_path: Path) -> None:
    out = tmp_path / "out"
    spec = _small(tmp_path)
    run_sweep(spec, out, executor="threads")
    store = Store(out)
    # A crash after the merge wrote runs.parquet but before it removed the parts: the same rows
    # twice on disk. The next merge keeps one of each.
    p = spec.points()[0]
    rows = task_mod.run_task(task_mod.Task(p, spec.seed, 0, 3, spec.history_step_s))
    store.write_part(p, rows)
    assert store.merge().num_rows == 12


def test_a_failed_run_is_a_row_with_its_error_and_can_be_retried(
    tmp_path: Path, monkeypatch
) -> None:
    out = tmp_path / "out"
    spec = _small(tmp_path, seeds=3, batch=3)
    bad = spec.points()[1].key
    real = task_mod._study

    def flaky(task, first, count):
        if task.point.key == bad and first <= 1 < first + count:
            raise ValueError("simulated core failure at run 1")
        return real(task, first, count)

    monkeypatch.setattr(task_mod, "_study", flaky)
    r = run_sweep(spec, out, executor="threads")
    assert r.added == 12 and r.summary["runs"] == {"ok": 11, "failed": 1}
    rows = r.rows[bad]
    assert rows["status"] == ["ok", "failed", "ok"]  # runs 0 and 2 of the batch still count
    assert rows["error"][1] == "ValueError: simulated core failure at run 1"
    assert math.isnan(rows["heading_err_arcsec"][1])
    # A plain rerun keeps the record; --retry-failed reruns it and the success replaces it.
    assert run_sweep(spec, out, executor="threads").added == 0
    monkeypatch.setattr(task_mod, "_study", real)
    fixed = run_sweep(spec, out, executor="threads", retry_failed=True)
    assert fixed.added == 1
    assert fixed.summary["runs"] == {"ok": 12, "failed": 0}
    assert pq.read_table(out / "runs.parquet").num_rows == 12


def test_time_to_target_criterion_picks_the_fastest_point() -> None:
    # Noise only, so the RMS heading falls as 1/sqrt(t) at every point: the longer window can
    # only reach a target earlier or at the same time, never later. The target 150" sits
    # between the 60 s and 480 s levels of a navigation-grade IMU (bound 69" at 480 s, 196" at
    # 60 s), so both points reach it.
    spec = SweepSpec(
        base={"sensor": "ideal", "sensor.gyro.arw_dpsh": 0.001, "imu_rate_hz": 20.0},
        axes={"scheme": ["improved", "typical"]},
        seeds=8,
        criterion=Criterion("time_to_target", 150.0),
        history_step_s=5.0,
    )
    r = run_sweep(spec, executor="threads")
    times = [e["t_target_s"] for e in r.summary["points"]]
    assert all(math.isfinite(t) and 0 < t <= 480.0 for t in times)
    assert r.summary["best"]["t_target_s"] == min(times)


def test_fewer_seeds_on_the_same_out_reuse_runs_and_count_only_the_spec_s(tmp_path: Path) -> None:
    out = tmp_path / "out"
    run_sweep(_small(tmp_path, seeds=5, batch=5), out, executor="threads")
    # The point hashes do not depend on the seed count, and run i's seed only on (seed, i):
    # three seeds are already there, and the summary counts those three, not the five.
    r = run_sweep(_small(tmp_path, seeds=3, batch=3), out, executor="threads")
    assert r.added == 0
    assert {e["ok"] for e in r.summary["points"]} == {3}
    assert pq.read_table(out / "runs.parquet").num_rows == 4 * 5


def test_merging_while_running_keeps_every_row_once(tmp_path: Path, monkeypatch) -> None:
    import rotalign.sweep.runner as runner

    seen: list[int] = []
    real_merge = Store.merge

    def counting_merge(self):
        t = real_merge(self)
        seen.append(0 if t is None else t.num_rows)
        return t

    # Merge after every task: runs.parquet grows as tasks finish, and ends with each run once.
    monkeypatch.setattr(runner, "_MERGE_EVERY_S", -1.0)
    monkeypatch.setattr(Store, "merge", counting_merge)
    out = tmp_path / "out"
    r = run_sweep(_small(tmp_path, seeds=3, batch=3), out, executor="threads", workers=1)
    assert r.added == 12
    assert seen == sorted(seen) and seen[0] < 12 and seen[-1] == 12
    assert not any((out / "parts").iterdir())
    assert pq.read_table(out / "runs.parquet").num_rows == 12
