"""Sweep throughput: runs/s of the sweep engine on a Dask LocalCluster with 1 and 2 workers.

A sweep of 12 design points x 40 seeds (480 runs of 480 s at 100 Hz, the paper's IMU) is run
into a fresh directory with 1 worker, then 2. The wall time counts what a user waits for
(scheduling, parquet parts, merges, summaries and plots; the cluster is started before the
clock). Beside it: the CPU seconds the workers and the driver used, i.e. the cost per run
whatever else loads the machine, and the in-process threads executor with 2 threads. Prints
runs/s, the 2-to-1 ratio (2.0 is the ideal on 2 free cores) and the machine's load average,
since other processes share the cores.

The serial tail (``runner._write_outputs``: spec, summary, points and the figures, after the
last run) is timed on its own: with the workers' CPU W and the tail T, 2 workers cannot beat
(W + T) / (W / 2 + T) however free the cores are. The bound is printed beside the ratio.
"""

from __future__ import annotations

import os
import tempfile
import time
from pathlib import Path
from typing import Any

from rotalign.sweep import SweepSpec, run_sweep
from rotalign.sweep import runner as _runner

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


def _cpu_s() -> float:
    import psutil

    t = psutil.Process().cpu_times()
    return float(t.user + t.system)


TAIL = [0.0]
_write_outputs = _runner._write_outputs


def _timed_outputs(*args: Any) -> None:
    t0 = time.perf_counter()
    try:
        _write_outputs(*args)
    finally:
        TAIL[0] = time.perf_counter() - t0


_runner._write_outputs = _timed_outputs


def timed_dask(workers: int) -> tuple[float, float, float]:
    """Return the wall time on a fresh LocalCluster and the workers' and driver's CPU, s."""
    from distributed import Client, LocalCluster

    cluster = LocalCluster(
        n_workers=workers, threads_per_worker=1, host="127.0.0.1", dashboard_address=None
    )
    try:
        with Client(cluster) as client, tempfile.TemporaryDirectory() as d:
            t0, c0 = time.perf_counter(), _cpu_s()
            r = run_sweep(SPEC, Path(d) / "out", scheduler=cluster.scheduler_address)
            dt, driver = time.perf_counter() - t0, _cpu_s() - c0
            cpu = sum(client.run(_cpu_s).values())
    finally:
        cluster.close()
    assert r.added == RUNS and r.summary["runs"]["failed"] == 0
    return dt, cpu, driver


def timed_threads(workers: int) -> float:
    with tempfile.TemporaryDirectory() as d:
        t0 = time.perf_counter()
        r = run_sweep(SPEC, Path(d) / "out", executor="threads", workers=workers)
        dt = time.perf_counter() - t0
    assert r.added == RUNS and r.summary["runs"]["failed"] == 0
    return dt


def main() -> None:
    head = f"rotalign sweep, {SPEC.size} points x {SPEC.seeds} seeds = {RUNS} runs (480 s @100 Hz)"
    rates, cpus, tails = {}, {}, {}
    for workers in (1, 2):
        dt, cpu, driver = timed_dask(workers)
        rates[workers], cpus[workers], tails[workers] = RUNS / dt, cpu, TAIL[0]
        print(
            f"{head}, dask x {workers}: {dt:6.2f} s  {RUNS / dt:6.1f} runs/s  (CPU: workers "
            f"{cpu:5.1f} s, driver {driver:4.1f} s; {RUNS / cpu:5.1f} runs per worker CPU-second;"
            f" outputs after the last run {TAIL[0]:4.2f} s)"
        )
    dt = timed_threads(2)
    print(f"{head}, in-process threads x 2: {dt:6.2f} s  {RUNS / dt:6.1f} runs/s")
    w, tail = cpus[1], min(tails.values())
    print(
        f"dask 2 workers / 1 worker: {rates[2] / rates[1]:.2f} (ideal 2.0 on 2 free cores; the "
        f"serial outputs bound it to {(w + tail) / (w / 2 + tail):.2f}; CPU per run "
        f"{cpus[1] / RUNS * 1e3:.0f} ms with 1 worker, {cpus[2] / RUNS * 1e3:.0f} ms with 2)"
    )
    # Wall-clock rates mean little on a shared machine: show how busy it was.
    load = ", ".join(f"{x:.1f}" for x in os.getloadavg())
    print(f"load average (1, 5, 15 min) {load} on {os.cpu_count()} cores")


if __name__ == "__main__":
    main()
