"""The sweep on Dask: real `dask scheduler` / `dask worker` processes on loopback, a
LocalCluster with 1 and 2 workers, and a worker killed mid-run: identical rows, none missing,
none duplicated. Every process started here is ended in a finally block."""

from __future__ import annotations

import os
import shutil
import socket
import subprocess
import sys
import threading
import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

import pyarrow.parquet as pq
import pytest

from rotalign.sweep import load_spec, run_sweep

EXAMPLES = Path(__file__).parent.parent / "examples"
DASK = str(Path(sys.executable).with_name("dask"))
RESULTS = ("status", "heading_err_arcsec", "heading_sigma_arcsec", "pitch_err_arcsec")
RESULTS += ("pitch_sigma_arcsec", "roll_err_arcsec", "roll_sigma_arcsec")
START_TIMEOUT_S = 60

pytestmark = pytest.mark.skipif(not Path(DASK).exists(), reason="the dask command is missing")


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def _stop(p: subprocess.Popen[bytes]) -> None:
    if p.poll() is None:
        p.terminate()
        try:
            p.wait(timeout=10)
        except subprocess.TimeoutExpired:
            p.kill()
            p.wait(timeout=10)


@contextmanager
def cluster(workers: int, tmp: Path) -> Iterator[tuple[str, list[subprocess.Popen[bytes]]]]:
    """A scheduler and ``workers`` single-threaded workers (no nanny: a killed one stays dead)."""
    from distributed import Client

    port = _free_port()
    addr = f"tcp://127.0.0.1:{port}"
    env = {**os.environ, "DASK_DISTRIBUTED__WORKER__DAEMON": "False"}
    procs: list[subprocess.Popen[bytes]] = []
    log = (tmp / "dask.log").open("ab")
    try:
        procs.append(
            subprocess.Popen(
                [DASK, "scheduler", "--host", "127.0.0.1", "--port", str(port)]
                + ["--no-dashboard", "--no-show"],
                stdout=log,
                stderr=log,
                env=env,
                cwd=tmp,
            )
        )
        workers_p = [
            subprocess.Popen(
                [DASK, "worker", addr, "--nthreads", "1", "--no-nanny", "--host", "127.0.0.1"]
                + ["--no-dashboard", "--death-timeout", "60"],
                stdout=log,
                stderr=log,
                env=env,
                cwd=tmp,
            )
            for _ in range(workers)
        ]
        procs += workers_p
        with Client(addr, timeout=START_TIMEOUT_S) as c:
            c.wait_for_workers(workers, timeout=START_TIMEOUT_S)
        yield addr, workers_p
    finally:
        for p in reversed(procs):
            _stop(p)
        log.close()


def _keyed(out: Path) -> dict[tuple[str, int], tuple[object, ...]]:
    t = pq.read_table(out / "runs.parquet").to_pydict()
    keys = list(zip(t["point_hash"], t["seed"], strict=True))
    assert len(keys) == len(set(keys)), "a run is in runs.parquet twice"
    return {k: tuple(t[c][i] for c in RESULTS) for i, k in enumerate(keys)}


def test_cli_on_real_scheduler_and_worker_processes_and_rerun_adds_no_row(
    cli, tmp_path: Path
) -> None:
    spec = EXAMPLES / "sweep-small.toml"
    out = tmp_path / "out"
    with cluster(1, tmp_path) as (addr, _):
        r = cli("sweep", spec, "--scheduler", addr, "--out", out)
        assert r.rc == 0, r.err
        assert "32 runs ok, 0 failed, 32 new" in r.out
        first = _keyed(out)
        assert len(first) == 8 * 4  # every design point x seed
        again = cli("sweep", spec, "--scheduler", addr, "--out", out)
        assert again.rc == 0, again.err
        assert "0 new" in again.out
    assert _keyed(out) == first


KILL_SPEC = """
[sweep]
seeds = 6
batch = 1
seed = 3
[base]
sensor = "paper"
duration_s = 480
imu_rate_hz = 200
turn_on_gyro_dph = 0.02
[axes]
scheme = ["typical", "improved"]
rate_dps = [9, 18, 36]
"""


def test_one_worker_two_workers_and_a_killed_worker_give_the_same_rows(tmp_path: Path) -> None:
    spec_path = tmp_path / "kill.toml"
    spec_path.write_text(KILL_SPEC)
    spec = load_spec(spec_path)
    expected = {(p.key, s) for p in spec.points() for s in _seeds(spec)}
    one, two, killed = (tmp_path / n for n in ("one", "two", "killed"))
    run_sweep(spec, one, workers=1)
    run_sweep(spec, two, workers=2)
    with cluster(2, tmp_path) as (addr, workers):
        victim = workers[0]
        state: dict[str, object] = {}

        def kill_when_running() -> None:
            # Kill the first worker as soon as results start arriving, while tasks remain.
            deadline = time.monotonic() + START_TIMEOUT_S
            parts = killed / "parts"
            while time.monotonic() < deadline:
                if parts.exists() and any(parts.glob("*.parquet")):
                    state["parts_at_kill"] = len(list(parts.glob("*.parquet")))
                    state["alive"] = victim.poll() is None
                    victim.kill()
                    return
                time.sleep(0.005)

        watcher = threading.Thread(target=kill_when_running)
        watcher.start()
        try:
            result = run_sweep(spec, killed, scheduler=addr)
        finally:
            watcher.join(timeout=START_TIMEOUT_S)
        assert state.get("alive") is True, "the worker was not killed while the sweep ran"
        assert int(state["parts_at_kill"]) < len(expected)  # type: ignore[call-overload]
        assert victim.poll() is not None
        assert result.summary["runs"] == {"ok": len(expected), "failed": 0}
    a, b, c = _keyed(one), _keyed(two), _keyed(killed)
    assert set(a) == expected
    assert a == b == c  # bit for bit, by (point hash, seed)
    shutil.rmtree(tmp_path / "one")


def _seeds(spec) -> list[int]:
    from rotalign._core import run_seed

    return [run_seed(spec.seed, i) for i in range(spec.seeds)]
