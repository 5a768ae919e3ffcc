"""End-to-end alignment benchmark: the command, the in-process API and the Monte Carlo path.

Rows (issue #17's table):

* ``rotalign align`` on a 2-hour 100 Hz CSV (720,000 samples), the whole command as a user runs
  it (a fresh Python process: start-up, CSV parsing, validation, coarse and fine alignment,
  JSON output), against pyarrow reading the same CSV in the same run; and the API call alone;
* ``rotalign align`` of a 480 s log, the whole command (start-up dominates);
* in-process alignments of a 480 s @100 Hz log already in memory: the 12-state filter (a
  sensor with noise and constant biases only, encoder off) and the 28-state one (the paper's
  sensor file: its scale factors, asymmetries, misalignments and ramp as considered states,
  the encoder aid and its rotation-axis states), in samples/s;
* the Monte Carlo of the paper sensor through ``rotalign.montecarlo`` (simulate + align,
  480 s, both cores), in runs/s and CPU per run, with the share the Python path adds to the
  core's own time. ``--mc-runs N`` sets the count (default 1000, the issue's row; 0 skips it).

Prints medians and CPU times (``time.process_time`` of this process and its threads, the
children's user + system time for the commands): on a shared machine the CPU time is the figure
other processes do not inflate.

The package is byte-compiled first (``compileall``): an installed rotalign has its bytecode
(pip compiles at install), while a checkout run with ``PYTHONDONTWRITEBYTECODE`` set would
compile every module from source on every command (about 50 ms of a 480 s alignment).
"""

from __future__ import annotations

import argparse
import compileall
import itertools
import os
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from rotalign import montecarlo as mc_module
from rotalign import simulate, write_log
from rotalign.align import AlignOptions, Tuning, align
from rotalign.montecarlo import monte_carlo

SAMPLES = 720_000

# docs/theory.md section 7's sensor: white noise and constant biases only, so the filter has
# its 12 base states and nothing to consider.
SECTION7_SENSOR = """
[gyro]
bias_dph = 0.02
arw_dpsh = 0.001
[accel]
bias_ug = 50.0
vrw_ug_per_sqrt_hz = 10.0
"""


def median_time(n: int, f: Callable[[], Any]) -> float:
    """Median wall time of n calls of f, s."""
    times = []
    for _ in range(n):
        t0 = time.perf_counter()
        f()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def command_time(n: int, cmd: list[str]) -> tuple[float, float]:
    """Median wall time and least CPU time (user + system) of n runs of a command, s."""
    walls, cpus = [], []
    for _ in range(n):
        t0, c0 = time.perf_counter(), os.times()
        subprocess.run(cmd, check=True, capture_output=True)
        c1 = os.times()
        walls.append(time.perf_counter() - t0)
        cpus.append(c1.children_user - c0.children_user + c1.children_system - c0.children_system)
    return statistics.median(walls), min(cpus)


def cli_rows(d: Path) -> None:
    """Time the whole command on a 2 h and a 480 s CSV, and pyarrow reading the 2 h one."""
    path = d / "two_hours.csv"
    log = simulate("improved", duration_s=7200.0, rate_hz=100.0, sensor="paper", seed=1)
    write_log(path, log)
    short = d / "short.csv"
    write_log(short, simulate("improved", duration_s=480.0, rate_hz=100.0, sensor="paper", seed=2))
    out = d / "r.json"
    exe = Path(sys.executable).with_name("rotalign")
    cmd = [str(exe), "align", str(path), "--lat-deg", "39.9", "--json", str(out)]
    subprocess.run(cmd, check=True, capture_output=True)  # warm the page cache
    t_cli, cpu_cli = command_time(5, cmd)
    t_api = median_time(5, lambda: align(path, lat_deg=39.9))
    rate_cli = SAMPLES / t_cli / 1e6
    print(
        f"rotalign align, 2 h @100 Hz CSV (720,000 samples), whole command  median {t_cli:6.3f} s"
        f"  {rate_cli:5.2f} M samples/s  (issue target 1.5 M samples/s; least CPU {cpu_cli:5.3f} s)"
    )
    try:
        from pyarrow import csv as pa_csv

        # The log's header comments ('# key = value' lines) are skipped as rows.
        with path.open(encoding="utf-8") as fh:
            comments = sum(1 for _ in itertools.takewhile(lambda line: line.startswith("#"), fh))
        skip = pa_csv.ReadOptions(skip_rows=comments)
        t_pa = median_time(5, lambda: pa_csv.read_csv(path, read_options=skip))
        print(
            f"pyarrow.csv.read_csv of the same file{'':30}median {t_pa:6.3f} s"
            f"  the command takes {t_cli / t_pa:4.1f}x it (issue target 1.5x)"
        )
    except ImportError:
        print("pyarrow not installed: the command's ratio to a bare CSV read is not measured")
    print(
        "rotalign.align.align(path) in-process (read + validate + align)      "
        f"median {t_api:6.3f} s  {SAMPLES / t_api / 1e6:5.2f} M samples/s"
    )
    cmd_short = [str(exe), "align", str(short), "--lat-deg", "39.9"]
    subprocess.run(cmd_short, check=True, capture_output=True)
    t_short, cpu_short = command_time(9, cmd_short)
    print(
        f"rotalign align, 480 s @100 Hz CSV, whole command{'':19}median {t_short:6.3f} s"
        f"  (issue target 0.25 s; least CPU {cpu_short:5.3f} s)"
    )


def in_process_rows(d: Path) -> None:
    """Time the 12- and 28-state alignments of a 480 s log in memory."""
    sensor7 = d / "section7.toml"
    sensor7.write_text(SECTION7_SENSOR, encoding="utf-8")
    samples = 48_000
    rows = [
        (
            "12 states (noise and biases only, encoder off)",
            simulate("improved", duration_s=480.0, rate_hz=100.0, sensor=str(sensor7), seed=7),
            Tuning.from_sensor(sensor7),
            AlignOptions(encoder="off"),
        ),
        (
            "28 states (paper sensor file considered, encoder aid)",
            simulate("improved", duration_s=480.0, rate_hz=100.0, sensor="paper", seed=7),
            Tuning.from_sensor("paper"),
            AlignOptions(),
        ),
    ]
    for name, log, tuning, opts in rows:
        align(log, lat_deg=39.9, tuning=tuning, options=opts)  # warm-up
        walls, cpus = [], []
        for _ in range(11):
            c0, t0 = time.process_time(), time.perf_counter()
            align(log, lat_deg=39.9, tuning=tuning, options=opts)
            walls.append(time.perf_counter() - t0)
            cpus.append(time.process_time() - c0)
        t, c = statistics.median(walls), statistics.median(cpus)
        print(
            f"align() 480 s @100 Hz in memory, {name:<52} median {t * 1e3:7.1f} ms"
            f"  {samples / t / 1e6:5.2f} M samples/s  (CPU {c * 1e3:6.1f} ms)"
        )


def monte_carlo_row(runs: int) -> None:
    """Time the paper sensor's Monte Carlo: runs/s, CPU per run, the Python path's share."""
    core_time = [0.0]
    real = mc_module._core.montecarlo

    def timed(*args: Any) -> Any:
        t0 = time.perf_counter()
        try:
            return real(*args)
        finally:
            core_time[0] += time.perf_counter() - t0

    monte_carlo("improved", runs=4, seed=1, sensor="paper")  # warm-up
    mc_module._core.montecarlo = timed
    try:
        c0, t0 = time.process_time(), time.perf_counter()
        monte_carlo("improved", runs=runs, seed=1, sensor="paper")
        wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    finally:
        mc_module._core.montecarlo = real
    print(
        f"rotalign.montecarlo, {runs} runs paper sensor, improved 480 s @100 Hz"
        f"  total {wall:6.2f} s  {runs / wall:5.1f} runs/s  CPU {cpu / runs * 1e3:5.1f} ms per run"
        f"  ({cpu / wall:3.1f} cores busy; the Python path adds"
        f" {100 * (wall / core_time[0] - 1):4.1f} % to the core's time)"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--mc-runs", type=int, default=1000, help="0 skips the Monte Carlo row")
    parser.add_argument("--skip-cli", action="store_true", help="skip the command-line rows")
    args = parser.parse_args()
    compileall.compile_dir(Path(mc_module.__file__).parent, quiet=1)
    with tempfile.TemporaryDirectory() as tmp:
        d = Path(tmp)
        if not args.skip_cli:
            cli_rows(d)
        in_process_rows(d)
    if args.mc_runs > 0:
        monte_carlo_row(args.mc_runs)


if __name__ == "__main__":
    main()
