"""Issue #7, the coarse stage and its hand-over, through the CLI: the three logs that came out
confidently wrong (20 s ideal log; a 10 s coarse window on a two-position log; 89.5 deg N) now
give a carrier heading within 3 sigma of the truth; a coarse sigma beyond the linear filter's
range gets the wide (Gaussian-sum) answer, and a heading the data leave flat is refused.

Each check is one run at a fixed seed: for an honest sigma |error|/sigma < 3 fails with
probability 0.27 % per run (the Monte Carlo consistency is tested in the cargo tests
`coarse_honest` and `align_handover`). The carrier heading is 30 deg: the old solve returned
a heading near 0 on short windows whatever the truth, so a carrier heading of 0 hid it.
"""

from __future__ import annotations

import json
import re
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest

from conftest import Run, assert_user_error


def _heading_z(
    cli: Callable[..., Run], tmp_path: Path, sim: list[str], align: list[str]
) -> dict[str, Any]:
    log, out = tmp_path / "log.npz", tmp_path / "out.json"
    assert cli("simulate", *sim, "--heading-deg", "30", "--out", log).rc == 0
    r = cli("align", log, *align, "--json", out)
    assert r.rc == 0, r.err
    d = json.loads(out.read_text())
    c = d["carrier"]
    err = ((c["heading_deg"] - 30.0 + 180.0) % 360.0 - 180.0) * 3600.0
    return {"err": err, "sigma": c["heading_sigma_arcsec"], "coarse": d["coarse"]}


@pytest.mark.parametrize(
    ("sim", "align"),
    [
        # Was -80,047" off with sigma 1,474" (54 sigma): the coarse solve lost the heading.
        (["--duration-s", "20", "--sensor", "ideal"], ["--lat-deg", "39.9"]),
        # Was +3,289" off with sigma 58.6": a 0.5 deg prior after a 4,350" (1-sigma) coarse.
        (
            ["--sensor", "paper", "--scheme", "two-position", "--seed", "3"],
            ["--lat-deg", "39.9", "--coarse-s", "10"],
        ),
        # Was +19,829" off with sigma 1,680": the heading information falls as cos L.
        (["--sensor", "paper", "--lat-deg", "89.5", "--seed", "4"], ["--lat-deg", "89.5"]),
    ],
    ids=["ideal-20s", "two-position-coarse-10s", "paper-89.5N"],
)
def test_heading_within_three_sigma(
    cli: Callable[..., Run], tmp_path: Path, sim: list[str], align: list[str]
) -> None:
    r = _heading_z(cli, tmp_path, sim, align)
    assert abs(r["err"]) < 3.0 * r["sigma"], r


def test_ideal_log_is_far_inside_its_sigma(cli: Callable[..., Run], tmp_path: Path) -> None:
    # Error-free data: the coarse start is exact to the strapdown's own error (< 1"), and the
    # fine filter adds nothing, so the error is a tiny fraction of the prior-limited sigma.
    r = _heading_z(
        cli, tmp_path, ["--duration-s", "20", "--sensor", "ideal"], ["--lat-deg", "39.9"]
    )
    assert abs(r["err"]) < 0.01 * r["sigma"], r


def test_coarse_sigma_beyond_the_linear_range_gets_a_wide_answer(
    cli: Callable[..., Run], tmp_path: Path
) -> None:
    # 89.5 deg N, a 20 s log (10 s coarse window): the coarse heading sigma is far beyond the
    # linear filter's 20 deg. It was refused; the Gaussian sum over the whole circle now answers
    # (the FOG's 0.02 deg/h bias against 0.13 deg/h of horizontal Earth rate leaves the heading
    # determined to tens of degrees), the JSON and the terminal say so, and the sigma covers
    # the error (one run at a fixed seed: 0.27 % for an honest sigma).
    sim = ["--duration-s", "20", "--lat-deg", "89.5"]
    r = _heading_z(cli, tmp_path, sim, ["--lat-deg", "89.5"])
    assert abs(r["err"]) < 3.0 * r["sigma"], r
    d = json.loads((tmp_path / "out.json").read_text())
    assert d["diagnostics"]["wide_heading_components"] == 12
    run = cli("align", tmp_path / "log.npz", "--lat-deg", "89.5")
    assert "Gaussian sum of 12 fine filters" in run.out and "what the data allow" in run.out
    # The warning says the circle was searched; the coarse window no longer matters, so it does
    # not advise --coarse-s, and a linearised sigma beyond half a turn is not printed as an angle.
    assert "coarse_sigma_large" in run.err and "whole circle was searched" in run.err
    assert "--coarse-s" not in run.err
    assert re.search(r"1-sigma \((beyond 180|\d{1,3}(\.\d+)?) deg\)", run.err), run.err


def test_wide_answer_advice_a_scheme_that_turns_narrows_it(
    cli: Callable[..., Run], tmp_path: Path
) -> None:
    # A still tactical MEMS (3 deg/h) at 70 deg N: its heading is bias-limited to
    # b/(Omega cos L) ~ 35 deg, beyond the linear range, and the warning advises a scheme that
    # turns. Followed (the two-position scheme, same sensor and seed), the x/y biases cancel
    # between the two azimuths and sigma falls to a few degrees (the wide-path Monte Carlo of
    # docs/alignment.md: 40.5 -> 4.6 deg RMS); 3x is a margin far below that ratio, which the
    # sensor's spec sets rather than the run's noise.
    sigmas = {}
    for scheme in ("static", "two-position"):
        log, out = tmp_path / f"{scheme}.npz", tmp_path / f"{scheme}.json"
        sim = ["--sensor", "mems", "--scheme", scheme, "--lat-deg", "70", "--seed", "3"]
        assert cli("simulate", *sim, "--out", log).rc == 0
        run = cli("align", log, "--sensor", "mems", "--lat-deg", "70", "--json", out)
        assert run.rc == 0, run.err
        if scheme == "static":
            assert "a scheme that turns" in run.err, run.err
        sigmas[scheme] = json.loads(out.read_text())["carrier"]["heading_sigma_arcsec"]
    assert sigmas["two-position"] < sigmas["static"] / 3.0, sigmas


def test_flat_heading_is_refused(cli: Callable[..., Run], tmp_path: Path) -> None:
    # A still MEMS (3 deg/h) at 89.5 deg N for 20 s: the Earth rate's horizontal share is 2 % of
    # the bias, every heading fits the data alike, and the alignment is refused with the fix.
    log, out = tmp_path / "log.npz", tmp_path / "out.json"
    sim = ["--sensor", "mems", "--scheme", "static", "--duration-s", "20", "--lat-deg", "89.5"]
    assert cli("simulate", *sim, "--out", log).rc == 0
    run = cli("align", log, "--sensor", "mems", "--lat-deg", "89.5", "--json", out)
    assert_user_error(run, "coarse alignment", "heading 1-sigma", "not determined", "longer log")
    # The coarse window leaves the heading open here: its linearised sigma (thousands of
    # degrees) is said as that, not printed as an angle.
    assert "beyond 180 deg" in run.err and not re.search(r"\d{4,} deg", run.err), run.err
    assert not out.exists()
    # An explicit prior takes the responsibility and runs.
    prior = ["--heading-prior-deg", "10", "--json", out]
    assert cli("align", log, "--sensor", "mems", "--lat-deg", "89.5", *prior).rc == 0


def test_prior_tighter_than_the_coarse_sigma_is_said_and_widened(
    cli: Callable[..., Run], tmp_path: Path
) -> None:
    # Issue #14: --heading-prior-deg 0.001 on the paper's FOG was 249" off with sigma 4" and no
    # warning. The filter starts from the coarse heading, whose own 1-sigma after a 60 s window
    # at 39.9 deg is hundreds of arcsec: a 3.6" prior of that start error is not knowledge. It
    # is now replaced by the default (3x the coarse sigma), with a warning naming the option,
    # and the answer is within 3 sigma (one run, fixed seed: 0.27 % for an honest sigma).
    sim = ["--sensor", "paper", "--scheme", "two-position", "--seed", "5"]
    tight = _heading_z(cli, tmp_path, sim, ["--lat-deg", "39.9", "--heading-prior-deg", "0.001"])
    d = json.loads((tmp_path / "out.json").read_text())
    codes = [w["code"] for w in d["warnings"]]
    assert codes == ["heading_prior_tight"], d["warnings"]
    assert "--heading-prior-deg" in d["warnings"][0]["message"]
    assert abs(tight["err"]) < 3.0 * tight["sigma"], tight
    # Following the advice (dropping the option) gives the same answer without the warning.
    free = _heading_z(cli, tmp_path, sim, ["--lat-deg", "39.9"])
    assert json.loads((tmp_path / "out.json").read_text())["warnings"] == []
    # (Not to the bit: the replaced prior is 3x the coarse heading sigma alone, the free run's the
    # coarse stage's full covariance with its level and bias cross terms; 0.003 sigma apart.)
    assert free["err"] == pytest.approx(tight["err"], abs=1e-2 * free["sigma"])


@pytest.mark.parametrize("sensor", ["paper", "rlg", "mems"])
def test_two_position_with_the_move_after_the_coarse_window_is_answered(
    cli: Callable[..., Run], tmp_path: Path, sensor: str
) -> None:
    # Issue #14 Build 5: a two-position log at 70 deg N whose 60 s coarse window ends before the
    # move (at 240 s) was refused on the MEMS: the window alone is a still one, and its heading
    # sigma is the bias's eps/(Omega cos L) = 37 deg. The Gaussian sum hands the fine filter,
    # which sees the move, a start inside its range: answered within 3 sigma (one fixed-seed
    # run per grade, 0.27 % each for an honest sigma), the MEMS with the wide path said.
    sim = ["--sensor", sensor, "--scheme", "two-position", "--lat-deg", "70", "--seed", "3"]
    sim += ["--imu-rate-hz", "50"]
    r = _heading_z(cli, tmp_path, sim, ["--sensor", sensor, "--lat-deg", "70"])
    assert r["coarse"]["duration_s"] < 240.0
    assert abs(r["err"]) < 3.0 * r["sigma"], r
    d = json.loads((tmp_path / "out.json").read_text())
    assert ("wide_heading_components" in d["diagnostics"]) == (sensor == "mems")
