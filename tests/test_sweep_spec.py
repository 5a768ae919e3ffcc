"""The sweep file: parsing, design-point keys, and the one-line errors of bad input."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from conftest import assert_user_error
from rotalign._errors import ConfigError
from rotalign.sweep import load_spec
from rotalign.sweep.store import Store

EXAMPLES = Path(__file__).parent.parent / "examples"


def _write(tmp_path: Path, text: str, name: str = "s.toml") -> Path:
    p = tmp_path / name
    p.write_text(text, encoding="utf-8")
    return p


BASE = """
[sweep]
seeds = 2
[base]
duration_s = 30
imu_rate_hz = 20
"""


def test_examples_load_and_have_the_documented_size() -> None:
    small = load_spec(EXAMPLES / "sweep-small.toml")
    assert (small.size, small.seeds) == (8, 4)
    big = load_spec(EXAMPLES / "sweep-paper-imu.toml")
    assert (big.size, big.seeds) == (2 * 6 * 4 * 2, 30)
    cont = load_spec(EXAMPLES / "sweep-continuous.toml")
    assert (cont.size, cont.seeds) == (6 * 2, 30)


def test_grid_is_the_product_of_the_axes_and_keys_are_distinct(tmp_path: Path) -> None:
    spec = load_spec(
        _write(tmp_path, BASE + '[axes]\nscheme = ["typical", "improved"]\nrate_dps = [9, 18, 36]')
    )
    pts = spec.points()
    assert len(pts) == 6
    assert len({p.key for p in pts}) == 6
    # Last axis fastest, and the index names each value's position.
    assert [p.params["rate_dps"] for p in pts[:3]] == [9.0, 18.0, 36.0]
    assert pts[4].index == (1, 1)


def test_key_ignores_number_spelling_and_follows_every_setting(tmp_path: Path) -> None:
    a = load_spec(_write(tmp_path, BASE + "[axes]\nrate_dps = [18]", "a.toml")).points()[0]
    b = load_spec(_write(tmp_path, BASE + "[axes]\nrate_dps = [18.0]", "b.toml")).points()[0]
    assert a.key == b.key  # 18 and 18.0 are the same design
    # A fixed value is part of the design too: another latitude is another point.
    c_text = BASE.replace("[base]", "[base]\nlat_deg = 30") + "[axes]\nrate_dps = [18]"
    c = load_spec(_write(tmp_path, c_text, "c.toml")).points()[0]
    assert c.key != a.key
    # The same value given through a sensor override as the preset already has: same design.
    d_text = BASE + '[axes]\nrate_dps = [18]\n"sensor.gyro.arw_dpsh" = [0.001]'
    d = load_spec(_write(tmp_path, d_text, "d.toml")).points()[0]
    assert d.key == a.key


def test_overrides_reach_sensor_tuning_and_options(tmp_path: Path) -> None:
    text = BASE + (
        '[axes]\n"sensor.gyro.asymmetry_ppm" = [[0, 0, 7]]\n"tune.arw_dpsh" = [0.002]\n'
        '"align.encoder" = ["off"]\n"align.passes" = [3]\n'
    )
    p = load_spec(_write(tmp_path, text)).points()[0]
    assert p.sensor.gyro.asymmetry_ppm == (0.0, 0.0, 7.0)
    assert p.tuning.arw_dpsh == (0.002, 0.002, 0.002)
    assert (p.options.encoder, p.options.passes) == ("off", 3)


@pytest.mark.parametrize(
    ("body", "needles"),
    [
        ("[axes]\nspeed = [1]", ("axes.speed", "unknown parameter")),
        ("[axes]\nrate_dps = 18", ("axes.rate_dps", "non-empty list")),
        ("[axes]\nrate_dps = [18, 18.0]", ("axes.rate_dps", "distinct")),
        ("[axes]\nrate_dps = [9, -1]", ("rate_dps = -1", "rate_dps", "> 0")),
        ('[axes]\n"align.encoder" = ["sometimes"]', ("align.encoder", "encoder")),
        ('[axes]\n"sensor.gyro.arw" = [1]', ("arw",)),
        ('[axes]\n"tune.colour" = [1]', ("tune.colour",)),
        ("[axes]\nrate_dps = [9]\n[criterion]\nkind = 'fastest'", ("criterion.kind",)),
        ("[axes]\nrate_dps = [9]\n[plots]\nheatmap = ['rate_dps']", ("plots.heatmap",)),
        ("[extra]\nx = 1", ("extra", "unknown table")),
    ],
)
def test_bad_sweep_files_fail_with_one_line_naming_file_and_field(
    cli, tmp_path: Path, body: str, needles: tuple[str, ...]
) -> None:
    spec = _write(tmp_path, BASE + body)
    out = tmp_path / "out"
    line = assert_user_error(cli("sweep", spec, "--out", out), str(spec), *needles)
    assert "Traceback" not in line
    assert not out.exists()  # nothing is written for a spec that does not load


def test_bad_sweep_settings_name_the_field(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match=r"sweep.seeds: expected an integer >= 1"):
        load_spec(_write(tmp_path, "[sweep]\nseeds = 0\n[axes]\nrate_dps = [9]"))
    with pytest.raises(ConfigError, match="no such file"):
        load_spec(tmp_path / "missing.toml")
    with pytest.raises(ConfigError, match="invalid TOML"):
        load_spec(_write(tmp_path, "[axes\n"))


def test_workers_with_scheduler_is_refused(cli, tmp_path: Path) -> None:
    spec = _write(tmp_path, BASE + "[axes]\nrate_dps = [9]")
    r = cli("sweep", spec, "--scheduler", "tcp://127.0.0.1:1", "--workers", "2")
    assert_user_error(r, "--workers")


def test_unreachable_scheduler_is_one_line(cli, tmp_path: Path, monkeypatch) -> None:
    import rotalign.sweep.engine as engine

    # Nothing listens on port 9 (discard) of loopback here; keep the wait short.
    monkeypatch.setattr(engine, "_CONNECT_TIMEOUT_S", 2)
    spec = _write(tmp_path, BASE + "[axes]\nrate_dps = [9]")
    r = cli("sweep", spec, "--scheduler", "tcp://127.0.0.1:9", "--out", tmp_path / "o")
    assert_user_error(r, "--scheduler tcp://127.0.0.1:9", "cannot connect")
    # The output directory holds no rows (only the empty parts folder).
    assert not (tmp_path / "o" / "runs.parquet").exists()


def test_out_that_is_a_file_is_refused(cli, tmp_path: Path) -> None:
    spec = _write(tmp_path, BASE + "[axes]\nrate_dps = [9]")
    f = tmp_path / "file"
    f.write_text("x")
    assert_user_error(cli("sweep", spec, "--out", f), "--out", str(f), "is a file")


def test_corrupt_runs_parquet_is_one_line(cli, tmp_path: Path) -> None:
    spec = _write(tmp_path, BASE + "[axes]\nrate_dps = [9]")
    out = tmp_path / "o"
    Store(out)
    (out / "runs.parquet").write_bytes(b"not parquet")
    assert_user_error(cli("sweep", spec, "--out", out), "runs.parquet", "cannot read")


def test_montecarlo_jobs_does_not_change_results(cli, tmp_path: Path) -> None:
    args = ["montecarlo", "--runs", "3", "--duration-s", "30", "--imu-rate-hz", "20"]
    one, two = tmp_path / "one.json", tmp_path / "two.json"
    assert cli(*args, "--jobs", "1", "--json", one).rc == 0
    assert cli(*args, "--jobs", "2", "--json", two).rc == 0
    a, b = json.loads(one.read_text()), json.loads(two.read_text())
    assert a["runs"] == b["runs"]  # each run's seed and errors, bit for bit
    assert_user_error(cli(*args, "--jobs", "0"), "--jobs")


def test_a_parameter_that_changed_type_in_the_same_out_is_one_line(cli, tmp_path: Path) -> None:
    # `sense` takes "ccw"/"cw" or +1/-1: a text column in one sweep and a number in the next
    # cannot share runs.parquet. The second sweep stops with one line before running anything
    # and leaves the first one's rows as they were.
    out = tmp_path / "o"
    a = _write(tmp_path, BASE + '[axes]\nsense = ["ccw"]', "a.toml")
    b = _write(tmp_path, BASE + "[axes]\nsense = [-1]", "b.toml")
    assert cli("sweep", a, "--out", out, "--workers", "1").rc == 0
    before = (out / "runs.parquet").read_bytes()
    r = cli("sweep", b, "--out", out, "--workers", "1")
    assert_user_error(r, str(out), "parameter sense", "another --out")
    assert (out / "runs.parquet").read_bytes() == before
