"""End-to-end alignment benchmark: `rotalign align` on a 2-hour 100 Hz CSV (720,000 samples).

Target (issue): more than 1 M samples/s including reading the CSV. Measures the whole command
as a user runs it (a fresh Python process: start-up, CSV parsing, validation, coarse and fine
alignment, JSON output), and, in-process, the API call alone. Also the Monte Carlo Python path
(100 runs of the improved scheme through ``rotalign.montecarlo``). Prints medians and ratios.
"""

from __future__ import annotations

import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from rotalign import simulate, write_log
from rotalign.align import align
from rotalign.montecarlo import monte_carlo

SAMPLES = 720_000


def median_time(n: int, f) -> float:  # noqa: ANN001 - a tiny timing helper
    times = []
    for _ in range(n):
        t0 = time.perf_counter()
        f()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def main() -> None:
    with tempfile.TemporaryDirectory() as d:
        path = Path(d) / "two_hours.csv"
        log = simulate("improved", duration_s=7200.0, rate_hz=100.0, sensor="paper", seed=1)
        write_log(path, log)
        out = Path(d) / "r.json"
        exe = Path(sys.executable).with_name("rotalign")
        cmd = [str(exe), "align", str(path), "--lat-deg", "39.9", "--json", str(out)]
        subprocess.run(cmd, check=True, capture_output=True)  # warm the page cache
        t_cli = median_time(5, lambda: subprocess.run(cmd, check=True, capture_output=True))
        t_api = median_time(5, lambda: align(path, lat_deg=39.9))
    rate_cli = SAMPLES / t_cli / 1e6
    print(
        f"rotalign align, 2 h @100 Hz CSV (720,000 samples), whole command  median {t_cli:6.3f} s"
        f"  {rate_cli:5.2f} M samples/s  ratio to the 1 M samples/s target {rate_cli:.2f}"
    )
    print(
        "rotalign.align.align(path) in-process (read + validate + align)      "
        f"median {t_api:6.3f} s"
        f"  {SAMPLES / t_api / 1e6:5.2f} M samples/s"
    )
    t_mc = median_time(3, lambda: monte_carlo("improved", runs=100, seed=1, sensor="paper"))
    print(
        "rotalign.montecarlo, 100 runs improved 480 s @100 Hz (simulate + align) "
        f"median {t_mc:6.2f} s"
        f"  {100 / t_mc:5.1f} runs/s  (1000 runs projected {10 * t_mc:5.1f} s, budget 30 s)"
    )


if __name__ == "__main__":
    main()
