"""Python-side I/O benchmark: write and read a 2-hour 100 Hz log (720,000 rows) via files.

Measures what the alignment benchmark pays for reading: file bytes -> core parser -> numpy
arrays (read_log), plus the atomic write (write_log) and the simulation itself. Prints
figures and the ratio to the targets (read > 3 M rows/s; alignment needs > 1 M samples/s
including reading).
"""

from __future__ import annotations

import statistics
import tempfile
import time
from pathlib import Path

from rotalign import read_log, simulate, write_log


def best_of(n: int, f):  # noqa: ANN001, ANN201 - a tiny timing helper
    times = []
    out = None
    for _ in range(n):
        t0 = time.perf_counter()
        out = f()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), out


def main() -> None:
    sim_s, log = best_of(3, lambda: simulate("improved", duration_s=7200.0, rate_hz=100.0))
    rows = len(log)
    with tempfile.TemporaryDirectory() as d:
        csv = Path(d) / "bench.csv"
        npz = Path(d) / "bench.npz"
        w_s, _ = best_of(5, lambda: write_log(csv, log))
        r_s, back = best_of(5, lambda: read_log(csv))
        assert len(back) == rows
        wn_s, _ = best_of(5, lambda: write_log(npz, log))
        rn_s, _ = best_of(5, lambda: read_log(npz))
        mb = csv.stat().st_size / 1e6
    print(f"io_bench: {rows} rows (2 h at 100 Hz, ideal sensor, scheme improved), CSV {mb:.1f} MB")
    print(f"  simulate     median {sim_s * 1e3:7.1f} ms  {rows / sim_s / 1e6:6.2f} M samples/s")
    print(f"  write_log csv median {w_s * 1e3:7.1f} ms  {rows / w_s / 1e6:6.2f} M rows/s")
    print(f"  read_log  csv median {r_s * 1e3:7.1f} ms  {rows / r_s / 1e6:6.2f} M rows/s")
    print(f"  write_log npz median {wn_s * 1e3:7.1f} ms  {rows / wn_s / 1e6:6.2f} M rows/s")
    print(f"  read_log  npz median {rn_s * 1e3:7.1f} ms  {rows / rn_s / 1e6:6.2f} M rows/s")
    print(f"  read_log csv vs 3 M rows/s target: {rows / r_s / 3e6:.2f}x")


if __name__ == "__main__":
    main()
