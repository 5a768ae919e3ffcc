"""Sweep throughput: runs/s of the sweep engine on a Dask LocalCluster with 1 and 2 workers.

A sweep of 12 design points x 40 seeds (480 runs of 480 s at 100 Hz, the paper's IMU) is run
into a fresh directory with 1 worker, then 2; the time counts everything a user waits for
(cluster start, scheduling, parquet parts, merge, summaries and plots), and the in-process
threads executor with 2 threads is shown beside it. Prints runs/s and the 2-to-1 ratio (2.0
is the ideal on 2 free cores) and the machine's load average, since other processes share
the cores.
"""

from __future__ import annotations

import os
import tempfile
import time
from pathlib import Path

from rotalign.sweep import SweepSpec, run_sweep

SPEC = SweepSpec(
    base={
        "sensor": "paper",
        "duration_s": 480.0,
        "imu_rate_hz": 100.0,
        "turn_on_gyro_dph": 0.02,
        "turn_on_accel_ug": 50.0,
    },
    axes={"scheme": ["typical", "improved"], "rate_dps": [6.0, 9.0, 12.0, 18.0, 24.0, 36.0]},
    seeds=40,
    seed=1,
    batch=10,
)
RUNS = SPEC.size * SPEC.seeds


def timed(executor: str, workers: int) -> float:
    with tempfile.TemporaryDirectory() as d:
        t0 = time.perf_counter()
        r = run_sweep(SPEC, Path(d) / "out", executor=executor, workers=workers)
        dt = time.perf_counter() - t0
    assert r.added == RUNS and r.summary["runs"]["failed"] == 0
    return dt


def main() -> None:
    results = {}
    for executor, workers in (("dask", 1), ("dask", 2), ("threads", 2)):
        dt = timed(executor, workers)
        results[(executor, workers)] = RUNS / dt
        print(
            f"rotalign sweep, {SPEC.size} points x {SPEC.seeds} seeds = {RUNS} runs (480 s @100 Hz)"
            f", {executor} x {workers}: {dt:6.2f} s  {RUNS / dt:6.1f} runs/s"
        )
    ratio = results[("dask", 2)] / results[("dask", 1)]
    print(f"dask 2 workers / 1 worker: {ratio:.2f} (ideal 2.0 on 2 free cores)")
    # Wall-clock rates mean little on a shared machine: show how busy it was.
    load = ", ".join(f"{x:.1f}" for x in os.getloadavg())
    print(f"load average (1, 5, 15 min) {load} on {os.cpu_count()} cores")


if __name__ == "__main__":
    main()
