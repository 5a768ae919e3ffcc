"""Peak memory of `rotalign align` on long CSV logs, whole process: 4 h at 100 Hz, 2 h at 200 Hz.

Writes each log (ideal sensor, scheme improved; 1.44 M rows) to a temporary directory, runs
the command in a child process and prints the child's maximum resident set size against the
300 MB target.
The CSV is streamed into the core in 16 MB chunks, so the figure is the arrays plus the
interpreter, not the text.
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

TARGET_MB = 300.0
CASES = ((4.0, 100.0), (2.0, 200.0))


def measure(hours: float, rate_hz: float) -> None:
    """Simulate, write and align one log; print the align process's peak memory."""
    exe = Path(sys.executable).with_name("rotalign")
    with tempfile.TemporaryDirectory() as d:
        csv = Path(d) / "bench.csv"
        # The log is made by its own process (rotalign simulate), and this one imports
        # nothing large: a forked child starts as a copy of its parent, and that copy would
        # count in the child's peak before exec.
        subprocess.run(
            [
                str(exe),
                "simulate",
                "--duration-s",
                str(hours * 3600.0),
                "--imu-rate-hz",
                str(rate_hz),
                "--out",
                str(csv),
            ],
            check=True,
            stdout=subprocess.DEVNULL,
        )
        mb_file = csv.stat().st_size / 1e6
        t0 = time.perf_counter()
        child = subprocess.Popen(
            [str(exe), "align", str(csv), "--lat-deg", "39.9"], stdout=subprocess.DEVNULL
        )
        _, status, usage = os.wait4(child.pid, 0)
        child.returncode = os.waitstatus_to_exitcode(status)
        wall = time.perf_counter() - t0
        if child.returncode != 0:
            raise SystemExit(f"memory_bench: rotalign align failed ({child.returncode})")
    # ru_maxrss is in KiB on Linux.
    peak_mb = usage.ru_maxrss * 1024 / 1e6
    print(
        f"memory_bench: rotalign align, {hours:g} h at {rate_hz:g} Hz CSV ({mb_file:.0f} MB): "
        f"peak RSS {peak_mb:.0f} MB (target < {TARGET_MB:g} MB: "
        f"{'met' if peak_mb < TARGET_MB else 'NOT met'}), wall {wall:.1f} s"
    )


def main() -> None:
    for hours, rate_hz in CASES:
        measure(hours, rate_hz)


if __name__ == "__main__":
    main()
