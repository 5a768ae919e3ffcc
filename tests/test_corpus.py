"""Issue #7 must-show: no confident wrong answer on the fault corpus (tests/corpus.py).

Each log goes through the user's path, ``rotalign align LOG --lat-deg ... --json OUT``, and
the answer is compared with the truth the simulator wrote into the log's metadata: the IMU
attitude at the last sample (``truth.imu_end``) and the carrier attitude (``truth.carrier``),
heading error wrapped to +-180 deg, pitch and roll as differences, all against 5 times the
1-sigma the aligner printed beside them. 5 sigma: a Gaussian error exceeds it with
probability 6e-7, so across the ~40 attitudes of the corpus (fixed seeds) an honest sigma
never fails, while a warning-free error beyond it is the confident wrong answer the issue
forbids.

Outcomes (see tests/corpus.py for the kinds):
* mistake: refused (non-zero exit, one stderr line ``rotalign: error: ...``, no JSON), or a
  warning with one of the case's codes whose stderr line names the contract's fix, or every
  attitude right within 5 sigma;
* hard: aligned (exit 0), every attitude right within 5 sigma unless a warning with one of the
  case's codes names the cause; other warnings may accompany;
* clean: aligned, no warning at all (JSON or stderr), every attitude right within 5 sigma.

``--strict`` (exit 3 on any warning, JSON still written) is checked on one clean and one
mistaken log.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest

from conftest import Run
from corpus import CASES, Case, generate

# The option each finding's stderr line names as the fix (issue #7 contract); codes whose fix
# is not an option (informational findings, "raise the IMU rate") are not listed.
FIX = {
    "encoder_sense": "--theta-sign",
    "encoder_units": "--theta-units",
    "encoder_scale": "--theta-scale",
    "encoder_latency": "--encoder-latency-s",
    "encoder_held": "--end-s",
    "records_lost": "--end-s",
    "latitude_mismatch": "--lat-deg",
    "imu_axes_mismatch": "--accel-axes",
    "gyro_units": "--gyro-units",
    "gravity_magnitude": "--accel-units",
    "axis_not_up": "--imu-",  # --imu-frame or --imu-axes
    "time_base": "--time-units",
    "coarse_sigma_large": "--coarse-s",
    "innovation_velocity": "--sigma-v-mps",
    "innovation_encoder": "--encoder",
}
N_SIGMA = 5.0


def _wrap_deg(x: float) -> float:
    return (x + 180.0) % 360.0 - 180.0


def _misses(result: dict[str, Any], truth: dict[str, Any]) -> list[str]:
    """Return every printed attitude component outside 5 sigma of the truth, described."""
    out = []
    frames = [("imu", truth["imu_end"])]
    if "carrier" in result:
        frames.append(("carrier", truth["carrier"]))
    for frame, true in frames:
        est = result[frame]
        for axis in ("heading", "pitch", "roll"):
            err = est[f"{axis}_deg"] - true[f"{axis}_deg"]
            err_arcsec = (_wrap_deg(err) if axis == "heading" else err) * 3600.0
            sigma = est[f"{axis}_sigma_arcsec"]
            if not abs(err_arcsec) <= N_SIGMA * sigma:
                out.append(f'{frame} {axis}: error {err_arcsec:+.1f}" vs sigma {sigma:.2f}"')
    return out


def _codes(result: dict[str, Any]) -> set[str]:
    return {w["code"] for w in result.get("warnings", []) if isinstance(w, dict) and "code" in w}


def _align(cli: Any, case: Case, tmp_path: Path) -> tuple[Run, Path, dict[str, Any]]:
    log = generate(case, tmp_path)
    out = tmp_path / f"{case.name}.json"
    from rotalign.readers import read_log

    truth = read_log(log).meta["truth"]
    return cli(*case.align_args(log, out)), out, truth


def _refused(run: Run, out: Path) -> bool:
    if run.rc == 0:
        return False
    assert "Traceback" not in run.err, run.err
    assert len(run.err_lines) == 1, run.err
    assert run.err_lines[0].startswith("rotalign: error: "), run.err
    assert not out.exists(), "a refused alignment must not leave its JSON"
    return True


def _named(run: Run, result: dict[str, Any], case: Case) -> bool:
    """True when a warning with one of the case's codes is present and names its fix."""
    hit = _codes(result) & case.codes
    if not hit:
        return False
    fixes = [FIX[c] for c in hit if c in FIX]
    assert not fixes or any(f in run.err for f in fixes), (hit, run.err)
    return True


@pytest.mark.parametrize("case", CASES, ids=[c.name for c in CASES])
def test_corpus_case(cli: Any, tmp_path: Path, case: Case) -> None:
    run, out, truth = _align(cli, case, tmp_path)
    if case.kind == "mistake" and _refused(run, out):
        return
    assert run.rc == 0, (case.name, run.rc, run.err)
    result = json.loads(out.read_text())
    misses = _misses(result, truth)
    codes = _codes(result)
    detail = (case.what, misses, sorted(codes), result.get("warnings"))
    if case.kind == "clean":
        # No finding at all: none in the JSON and no warning line on stderr.
        assert result.get("warnings", []) == [] and run.err_lines == [], (*detail, run.err)
        assert not misses, detail
    elif misses:
        assert _named(run, result, case), detail


@pytest.mark.parametrize("name", ["clean_improved", "encoder_reversed"])
def test_strict_exits_3_on_a_warning(cli: Any, tmp_path: Path, name: str) -> None:
    # Contract: --strict exits 3 on any warning and still writes the JSON; a clean log exits 0.
    # A mistake may instead be refused (exit 2, no JSON).
    case = next(c for c in CASES if c.name == name)
    log = generate(case, tmp_path)
    out = tmp_path / "strict.json"
    run = cli(*case.align_args(log, out), "--strict")
    if case.kind == "clean":
        assert run.rc == 0, run.err
        return
    if run.rc != 3 and _refused(run, out):
        assert "--strict" not in run.err, run.err  # refused for the log, not for the option
        return
    assert run.rc == 3, (run.rc, run.err)
    assert _codes(json.loads(out.read_text())) & case.codes


def test_corpus_is_the_must_show() -> None:
    # At least 16 logs, every mistake and hard case of the issue, every clean control, and
    # unique names (the file stems and the test ids).
    names = [c.name for c in CASES]
    assert len(names) >= 16 and len(set(names)) == len(names)
    kinds = {k: sum(c.kind == k for c in CASES) for k in ("mistake", "hard", "clean")}
    assert kinds == {"mistake": 10, "hard": 7, "clean": 6}
    for c in CASES:
        # A mistake names its cause; a control has nothing to name.
        assert bool(c.codes) == (c.kind == "mistake") or c.name == "tilted_imu_axis", c.name
        assert all(code in _CONTRACT for code in c.codes), c.name


def test_generated_logs_carry_the_fault(tmp_path: Path) -> None:
    # The corpus really contains what it says: an odd sample count, the burst, a 20 s log, the
    # time base in ms, the flipped gyro and the FRD axes (mean specific force along -z).
    from rotalign.readers import read_log

    by = {c.name: c for c in CASES}
    assert len(read_log(generate(by["odd_samples"], tmp_path))) % 2 == 1
    assert len(read_log(generate(by["log_20s"], tmp_path))) == 2000
    ms = read_log(generate(by["time_in_ms"], tmp_path))
    assert ms.t[1] - ms.t[0] == pytest.approx(10.0)
    frd = read_log(generate(by["frd_read_as_rfu"], tmp_path))
    assert frd.dv[:, 2].sum() < 0 and abs(frd.dv[:, 2].mean()) * 100 == pytest.approx(9.8, abs=0.01)
    burst = read_log(generate(by["vibration_burst"], tmp_path))
    t0, t1 = burst.meta["burst_s"]
    assert t1 - t0 == pytest.approx(2.0) and burst.meta["corpus"]["transform_seed"] == 204
    flip = read_log(generate(by["gyro_z_flipped"], tmp_path))
    clean = read_log(generate(by["clean_improved"], tmp_path))
    # Same scheme, the z increments reversed: the gyro-integrated table angle runs against theta.
    assert flip.dtheta[:, 2].sum() * (flip.theta[-1] - flip.theta[0]) < 0
    assert clean.dtheta[:, 2].sum() * (clean.theta[-1] - clean.theta[0]) > 0


_CONTRACT = {
    "encoder_sense",
    "encoder_units",
    "encoder_scale",
    "encoder_latency",
    "encoder_held",
    "records_lost",
    "latitude_mismatch",
    "imu_axes_mismatch",
    "gyro_units",
    "gravity_magnitude",
    "axis_not_up",
    "time_base",
    "not_turning",
    "bias_outside_prior",
    "coarse_sigma_large",
    "heading_prior_tight",
    "tuning_mismatch",
    "coning",
    "innovation_velocity",
    "innovation_encoder",
    "disturbance",
    "short_window",
    "axis_tilt",
}
