"""Bad input on the command line: exit 2, one stderr line naming the field, no output left."""

from __future__ import annotations

from pathlib import Path

import pytest

from conftest import assert_user_error, no_files_left

SIM = ["simulate", "--duration-s", "20", "--imu-rate-hz", "50"]


@pytest.mark.parametrize("rate", ["0", "-18"])
def test_zero_and_negative_rates_are_refused(cli, tmp_path: Path, rate: str) -> None:
    out = tmp_path / "out"
    out.mkdir()
    line = assert_user_error(cli(*SIM, "--rate-dps", rate, "--out", out / "x.csv"), "--rate-dps")
    assert line.endswith(f"expected a number > 0, got {float(rate)}")
    assert no_files_left(out)
    assert_user_error(cli("analyze", "--rate-dps", rate), "--rate-dps", "expected a number > 0")


def test_unknown_scheme_lists_the_builtins(cli, tmp_path: Path) -> None:
    line = assert_user_error(cli("analyze", "--scheme", "spinny"), "spinny")
    for name in ("static", "two-position", "continuous", "typical", "improved"):
        assert name in line
    assert no_files_left(tmp_path)
    r = cli(*SIM, "--scheme", "spinny", "--out", tmp_path / "x.csv")
    assert_user_error(r, "scheme: expected one of")
    assert no_files_left(tmp_path)


def test_nan_latitude_is_refused(cli, tmp_path: Path) -> None:
    r = cli(*SIM, "--lat-deg", "nan", "--out", tmp_path / "x.csv")
    line = assert_user_error(r)
    assert line == "rotalign: error: --lat-deg: expected a finite number, got 'nan'"
    assert no_files_left(tmp_path)


def test_latitude_out_of_range_is_refused(cli, tmp_path: Path) -> None:
    r = cli(*SIM, "--lat-deg", "95", "--out", tmp_path / "x.csv")
    # The option as typed, and the range as it is: open at the poles (heading undefined there).
    assert_user_error(r, "--lat-deg", "strictly between -90 and 90")
    assert no_files_left(tmp_path)


def test_not_a_number_option(cli) -> None:
    assert_user_error(cli("analyze", "--dwell-s", "long"), "--dwell-s", "expected a number")


def _sensor(tmp_path: Path, text: str) -> Path:
    p = tmp_path / "sensor.toml"
    p.write_text(text)
    return p


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        # A wrong-unit field name is unknown, and the message lists the accepted names.
        ("[gyro]\narw = 0.001\n", "gyro.arw: unknown field (accepted: bias_dph,"),
        ("[gyro]\nbias_radps = 1e-7\n", "gyro.bias_radps: unknown field (accepted: bias_dph,"),
        ("[accel]\nbias_mg = 0.05\n", "accel.bias_mg: unknown field (accepted: bias_ug,"),
        ('[gyro]\narw_dpsh = "fast"\n', "gyro.arw_dpsh: expected a number >= 0, got 'fast'"),
        ("[gyro]\narw_dpsh = -0.001\n", "gyro.arw_dpsh: expected a number >= 0, got -0.001"),
        ("[gyro.ramp]\ndelta_dph = 0.005\n", "gyro.ramp.duration_s: missing (required)"),
        ("[gyro]\nscale_factor_ppm = [1, 2]\n", "gyro.scale_factor_ppm: expected a number"),
        ("[gyro]\nasymmetry_ppm = 7\nasymmetry_datasheet_ppm = 14\n", "gyro: expected asymm"),
        ("[gyro\n", "invalid TOML"),
    ],
)
def test_bad_sensor_files_name_file_and_field(cli, tmp_path: Path, text: str, expected: str):
    p = _sensor(tmp_path, text)
    out = tmp_path / "out"
    out.mkdir()
    line = assert_user_error(cli(*SIM, "--sensor", p, "--out", out / "x.csv"), expected)
    assert f"{p}: " in line
    assert no_files_left(out)


def test_missing_sensor_file(cli, tmp_path: Path) -> None:
    r = cli(*SIM, "--sensor", tmp_path / "nope.toml", "--out", tmp_path / "x.csv")
    assert_user_error(
        r, "nope.toml: no such sensor file or preset (presets: ideal, paper, mems, rlg)"
    )


def _schedule(tmp_path: Path, text: str, name: str = "scheme.toml") -> Path:
    p = tmp_path / name
    p.write_text(text)
    return p


def test_schedule_that_does_not_close_is_refused(cli, tmp_path: Path) -> None:
    p = _schedule(tmp_path, "repeat = true\nsteps = [{move_deg = 180}, {dwell_s = 1}]\n")
    out = tmp_path / "out"
    out.mkdir()
    line = assert_user_error(cli(*SIM, "--scheme", p, "--out", out / "x.csv"))
    assert line == (
        f"rotalign: error: {p}: steps: the repeated schedule does not close "
        "(net 180 deg, expected a multiple of 360)"
    )
    assert no_files_left(out)


def test_schedule_step_with_move_and_dwell_is_refused(cli, tmp_path: Path) -> None:
    text = (
        "steps = [{move_deg = 180}, {dwell_s = 1}, {move_deg = -180, dwell_s = 1}, {dwell_s = 1}]"
    )
    p = _schedule(tmp_path, text)
    line = assert_user_error(cli("analyze", "--scheme", p))
    assert line == f"rotalign: error: {p}: steps[2]: expected exactly one of move_deg or dwell_s"


def test_schedule_json_wrong_type(cli, tmp_path: Path) -> None:
    p = _schedule(tmp_path, '{"steps": [{"move_deg": 360}], "repeat": "yes"}', "s.json")
    assert_user_error(cli("analyze", "--scheme", p), f"{p}: repeat: expected true or false")


def test_drive_given_twice_is_refused(cli) -> None:
    r = cli("analyze", "--accel-dps2", "57", "--torque-nm", "1.4")
    assert_user_error(r, "expected accel_dps2 or inertia_kgm2 + torque_nm, not both")


def test_console_script_exit_status(tmp_path: Path) -> None:
    # The real process: exit status 2 and one line, as a shell sees it.
    import subprocess
    import sys

    r = subprocess.run(
        [sys.executable, "-m", "rotalign.cli", "analyze", "--rate-dps", "0"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert r.returncode == 2
    assert r.stderr.strip().splitlines() == [
        "rotalign: error: --rate-dps: expected a number > 0, got 0.0"
    ]


def test_missing_output_option(cli) -> None:
    line = assert_user_error(cli("simulate", "--duration-s", "20"))
    assert line == "rotalign: error: Missing option '--out'."


def test_huge_logs_are_refused_before_allocating(cli, tmp_path: Path) -> None:
    # 1e9 s at 10 kHz is 1e13 samples: refused with a message, not an allocation failure.
    r = cli("simulate", "--duration-s", "1e9", "--imu-rate-hz", "10000", "--out", tmp_path / "x")
    assert_user_error(r, "duration x imu rate: expected at most 100000000 samples")
    assert no_files_left(tmp_path)
    assert_user_error(cli("analyze", "--duration-s", "1e9"), "--duration-s: expected a number in")


def test_no_command_prints_the_overview(cli) -> None:
    r = cli()
    assert r.rc == 2
    assert "Commands:" in r.out and "simulate" in r.out
