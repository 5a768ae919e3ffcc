"""Output paths: '-' is stdout (the table then goes to stderr); missing directories are errors."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

import rotalign
from conftest import assert_user_error


@pytest.fixture(scope="module")
def log_file(tmp_path_factory: pytest.TempPathFactory) -> Path:
    # 60 s at 20 Hz: long enough for coarse + fine, short enough to align in a fraction of a s.
    log = rotalign.simulate(
        "improved", lat_deg=39.9, heading_deg=30.0, rate_hz=20.0, duration_s=60.0, seed=2
    )
    path = tmp_path_factory.mktemp("paths") / "LOG.csv"
    rotalign.write_log(path, log)
    return path


def test_json_dash_prints_only_json_and_moves_the_table_to_stderr(cli, log_file: Path) -> None:
    r = cli("align", log_file, "--lat-deg", "39.9", "--json", "-")
    assert r.rc == 0, r.err
    doc = json.loads(r.out)  # stdout is nothing but the document
    assert doc["carrier"]["heading_deg"] == pytest.approx(30.0, abs=1.0)
    assert "Attitude at t =" in r.err
    assert not (Path.cwd() / "-").exists()


def test_history_dash_prints_the_csv(cli, log_file: Path) -> None:
    r = cli("align", log_file, "--lat-deg", "39.9", "--history", "-")
    assert r.rc == 0, r.err
    lines = r.out.splitlines()
    assert lines[0].startswith("t_s,heading_deg,pitch_deg,roll_deg")
    # One record per second (history_every_s = 1) over a 60 s log.
    assert len(lines) - 1 == 60
    assert "Attitude at t =" in r.err


def test_both_to_stdout_is_refused(cli, log_file: Path) -> None:
    r = cli("align", log_file, "--lat-deg", "39.9", "--json", "-", "--history", "-")
    assert_user_error(r, "--history", "only one of --json and --history")
    assert r.out == ""


@pytest.mark.parametrize("option", ["--json", "--history"])
def test_missing_directory_is_an_error_and_is_not_created(
    cli, log_file: Path, tmp_path: Path, option: str
) -> None:
    target = tmp_path / "typo" / "out.json"
    r = cli("align", log_file, "--lat-deg", "39.9", option, target)
    assert_user_error(r, option, f"directory {target.parent} does not exist")
    assert not target.parent.exists()
    assert r.out == ""  # refused while parsing: no work done, no table printed


def test_simulate_out_and_analyze_json_refuse_missing_directories(cli, tmp_path: Path) -> None:
    r = cli("simulate", "--duration-s", "20", "--out", tmp_path / "nope" / "x.csv")
    assert_user_error(r, "--out", "does not exist")
    assert_user_error(cli("analyze", "--json", tmp_path / "nope" / "a.json"), "--json")
    assert not (tmp_path / "nope").exists()


def test_simulate_out_is_never_stdout(cli) -> None:
    r = cli("simulate", "--duration-s", "20", "--out", "-")
    assert_user_error(r, "--out: expected a file name")
    assert not (Path.cwd() / "-").exists()


def test_analyze_json_dash(cli) -> None:
    r = cli("analyze", "--duration-s", "120", "--json", "-")
    assert r.rc == 0, r.err
    doc = json.loads(r.out)  # stdout holds only the document; the tables went to stderr
    assert doc["window_s"] == 120.0
    assert "predicted heading error" in r.err


def test_plot_directory_may_be_new_but_not_its_parent(cli, log_file: Path, tmp_path: Path) -> None:
    r = cli("align", log_file, "--lat-deg", "39.9", "--plot", tmp_path / "a" / "figs")
    assert_user_error(r, "--plot", "does not exist")
    assert not (tmp_path / "a").exists()
    r = cli("align", log_file, "--lat-deg", "39.9", "--plot", tmp_path / "figs")
    assert r.rc == 0, r.err
    assert (tmp_path / "figs" / "attitude.png").is_file()


def test_montecarlo_json_dash(cli) -> None:
    r = cli("montecarlo", "--runs", "2", "--duration-s", "30", "--imu-rate-hz", "20", "--json", "-")
    assert r.rc == 0, r.err
    doc = json.loads(r.out)
    assert doc["summary"]["runs"] == 2 and doc["config"]["seed"] == 1
    assert "final IMU errors" in r.err
