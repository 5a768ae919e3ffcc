"""The commands' documented contract on good input."""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np

from rotalign import builtin_schemes, read_log


def test_schemes_one_line_each(cli) -> None:
    r = cli("schemes")
    assert r.rc == 0
    lines = r.out.splitlines()
    infos = builtin_schemes()
    assert len(lines) == len(infos)
    for line, info in zip(lines, infos, strict=True):
        assert line.startswith(info.name)
        assert info.description in line
        for alias in info.aliases:
            assert alias in line


def test_every_command_has_help(cli) -> None:
    for cmd in ("schemes", "analyze", "simulate"):
        r = cli(cmd, "--help")
        assert r.rc == 0 and "Usage:" in r.out
    r = cli("simulate", "--help")
    for opt in (
        "--rate-dps",
        "--dwell-s",
        "--duration-s",
        "--imu-rate-hz",
        "--lat-deg",
        "--heading-deg",
        "--pitch-deg",
        "--roll-deg",
        "--sensor",
        "--seed",
        "--out",
    ):
        assert opt in r.out


def test_analyze_prints_period_and_writes_json(cli, tmp_path: Path) -> None:
    out = tmp_path / "a.json"
    r = cli("analyze", "--scheme", "improved", "--rate-dps", "18", "--dwell-s", "1", "--json", out)
    assert r.rc == 0, r.err
    # docs/theory.md §3.1: T_p = 45.2605 s, printed in seconds.
    printed = re.search(r"^\s*period\s+([0-9.]+) s\s*$", r.out, re.MULTILINE)
    assert printed and abs(float(printed.group(1)) - 45.2605) < 5e-5
    data = json.loads(out.read_text())
    assert abs(data["schedule"]["period_s"] - 45.2605) < 5e-5
    # 480 s holds 10.6 periods; the nearest boundaries are 10 and 11 periods (docs/theory.md §3.2).
    assert [round(x, 1) for x in data["schedule"]["windows_on_period_boundaries_s"]] == [
        452.6,
        497.9,
    ]


def test_simulate_writes_the_design_csv_with_theta(cli, tmp_path: Path) -> None:
    out = tmp_path / "sub" / "LOG.csv"
    out.parent.mkdir()  # output directories are never created silently (test_output_paths.py)
    r = cli(
        "simulate",
        "--scheme",
        "c",
        "--rate-dps",
        "18",
        "--dwell-s",
        "1",
        "--duration-s",
        "12",
        "--imu-rate-hz",
        "100",
        "--lat-deg",
        "39.9",
        "--heading-deg",
        "90",
        "--pitch-deg",
        "0",
        "--roll-deg",
        "0",
        "--sensor",
        "ideal",
        "--seed",
        "7",
        "--out",
        out,
    )
    assert r.rc == 0, r.err
    text = out.read_text().splitlines()
    header = next(line for line in text if not line.startswith("#"))
    assert header == "t,dthx,dthy,dthz,dvx,dvy,dvz,theta"
    assert "# seed = 7" in text
    log = read_log(out)
    assert len(log) == 1200
    assert np.allclose(np.diff(log.t), 0.01, rtol=0, atol=1e-12)
    # Heading 90 deg (east), theta = 0 at the start: the IMU front axis (y) points east, so the
    # horizontal Earth rate (north) appears on -x in the first samples: Rz(-0) C_n^b [0, W cos L].
    w_x0 = log.dtheta[0, 0] / 0.01
    assert w_x0 < 0 and abs(w_x0 + 7.292115e-5 * np.cos(np.radians(39.9))) < 1e-9


def test_simulate_npz(cli, tmp_path: Path) -> None:
    out = tmp_path / "log.npz"
    r = cli("simulate", "--duration-s", "12", "--imu-rate-hz", "50", "--out", out)
    assert r.rc == 0, r.err
    log = read_log(out)
    assert len(log) == 600 and log.theta is not None and log.meta["seed"] == 0
