"""The sweep engine: plan the runs still missing, execute them as batched tasks, store rows.

Executors: ``"dask"`` (an in-process ``LocalCluster`` of ``workers`` single-threaded worker
processes, default one per core, or the existing cluster at ``scheduler``) and ``"threads"``
(this process, ``workers`` threads; the core releases the GIL). Either way a task is a range
of runs of one point and the core runs it on one thread, so workers never oversubscribe the
cores, and a run's result depends only on its point and seed.

A task lost with its worker is rescheduled by Dask (and retried twice more if it raised); a
task that still fails is recorded as failed rows carrying the error.

API
---
plan(spec, points, done) -> list[Task]
execute(tasks, on_rows, executor=..., scheduler=..., workers=..., progress=...)
Counts
"""

from __future__ import annotations

import os
import signal
import threading
from collections.abc import Callable, Iterator
from concurrent.futures import FIRST_COMPLETED, ThreadPoolExecutor
from concurrent.futures import wait as wait_threads
from contextlib import contextmanager
from dataclasses import dataclass
from typing import Any

from rotalign._core import run_seed
from rotalign._errors import ConfigError
from rotalign.sweep.spec import Point, SweepSpec
from rotalign.sweep.task import Task, failed_rows, run_task

__all__ = ["EXECUTORS", "Counts", "execute", "plan"]

EXECUTORS = ("dask", "threads")
#: Seconds between progress updates (and polls of the scheduler for running tasks).
_POLL_S = 0.5
#: Seconds to wait for an existing scheduler before giving up.
_CONNECT_TIMEOUT_S = 20


@dataclass
class Counts:
    """Runs of the sweep: total, done (ok or failed, this session or before), running, failed."""

    total: int
    done: int = 0
    running: int = 0
    failed: int = 0


Progress = Callable[[Counts], None]
OnRows = Callable[[Task, dict[str, list[Any]]], None]


def plan(spec: SweepSpec, points: list[Point], done: set[tuple[str, int]]) -> list[Task]:
    """Return the tasks for the runs of ``points`` not in ``done``.

    Missing runs of a point are grouped into contiguous ranges of at most ``spec.batch``.
    """
    tasks = []
    for p in points:
        missing = [i for i in range(spec.seeds) if (p.key, run_seed(spec.seed, i)) not in done]
        start = 0
        while start < len(missing):
            end = start
            while (
                end + 1 < len(missing)
                and missing[end + 1] == missing[end] + 1
                and end + 1 - start < spec.batch
            ):
                end += 1
            first = missing[start]
            tasks.append(Task(p, spec.seed, first, end - start + 1, spec.history_step_s))
            start = end + 1
    return tasks


def _n_failed(cols: dict[str, list[Any]]) -> int:
    return sum(1 for s in cols["status"] if s != "ok")


@contextmanager
def _client(scheduler: str | None, workers: int | None) -> Iterator[Any]:
    import logging

    from distributed import Client, LocalCluster

    if scheduler is not None:
        try:
            client = Client(scheduler, timeout=_CONNECT_TIMEOUT_S)
        except (OSError, TimeoutError, ValueError) as e:
            raise ConfigError(f"--scheduler {scheduler}: cannot connect ({e})") from None
        try:
            yield client
        finally:
            client.close()
        return
    n = workers or os.cpu_count() or 1
    # The worker processes inherit an ignored SIGINT, so Ctrl-C stops this process (which then
    # closes the cluster) without every worker printing its own traceback.
    main = threading.current_thread() is threading.main_thread()  # signals: main thread only
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN) if main else None
    try:
        cluster = LocalCluster(
            n_workers=n,
            threads_per_worker=1,
            processes=True,
            host="127.0.0.1",
            dashboard_address=None,
            silence_logs=logging.ERROR,
        )
    finally:
        if main:
            signal.signal(signal.SIGINT, previous)
    client = Client(cluster)
    try:
        yield client
    finally:
        client.close()
        cluster.close()


def _execute_dask(
    tasks: list[Task],
    on_rows: OnRows,
    counts: Counts,
    progress: Progress,
    scheduler: str | None,
    workers: int | None,
) -> None:
    from distributed import wait

    with _client(scheduler, workers) as client:
        futures = {client.submit(run_task, t, key=t.key, pure=False, retries=2): t for t in tasks}
        by_key = {f.key: t for f, t in futures.items()}
        pending = set(futures)
        while pending:
            try:
                finished, pending = wait(pending, timeout=_POLL_S, return_when="FIRST_COMPLETED")
            except TimeoutError:
                finished = set()
            for f in finished:
                t = futures[f]
                if f.status == "finished":
                    cols = f.result()
                else:
                    err = f.exception()
                    cols = failed_rows(
                        t.point,
                        t.seed,
                        range(t.first, t.first + t.count),
                        f"task failed: {type(err).__name__}: {err}",
                    )
                on_rows(t, cols)
                counts.done += t.count
                counts.failed += _n_failed(cols)
                f.release()
            busy = {k for keys in client.processing().values() for k in keys}
            counts.running = sum(by_key[k].count for k in busy if k in by_key)
            progress(counts)


def _execute_threads(
    tasks: list[Task], on_rows: OnRows, counts: Counts, progress: Progress, workers: int | None
) -> None:
    n = workers or os.cpu_count() or 1
    with ThreadPoolExecutor(max_workers=n) as pool:
        futures = {pool.submit(run_task, t): t for t in tasks}
        pending = set(futures)
        while pending:
            finished, pending = wait_threads(pending, timeout=_POLL_S, return_when=FIRST_COMPLETED)
            for f in finished:
                t = futures[f]
                cols = f.result()
                on_rows(t, cols)
                counts.done += t.count
                counts.failed += _n_failed(cols)
            counts.running = sum(futures[f].count for f in pending if f.running())
            progress(counts)


def execute(
    tasks: list[Task],
    on_rows: OnRows,
    counts: Counts,
    *,
    executor: str = "dask",
    scheduler: str | None = None,
    workers: int | None = None,
    progress: Progress | None = None,
) -> None:
    """Run ``tasks``; hand each task's rows to ``on_rows`` as it finishes.

    Parameters
    ----------
    tasks : list of Task
        What to run.
    on_rows : callable
        ``on_rows(task, columns)``, called in this process as each task finishes.
    counts : Counts
        Updated in place (``done`` may start above 0 for a resumed sweep).
    executor : str
        ``"dask"`` or ``"threads"``.
    scheduler : str, optional
        Address of an existing Dask scheduler (``tcp://HOST:PORT``); default a LocalCluster.
    workers : int, optional
        Local workers (processes for Dask, threads otherwise); default one per core.
    progress : callable, optional
        ``progress(counts)``, called about twice a second.
    """
    if executor not in EXECUTORS:
        raise ConfigError(f"executor: expected {' or '.join(EXECUTORS)}, got {executor!r}")
    if workers is not None and not (isinstance(workers, int) and workers >= 1):
        raise ConfigError(f"workers: expected an integer >= 1, got {workers!r}")
    if scheduler is not None and executor != "dask":
        raise ConfigError("scheduler: only the dask executor connects to a scheduler")
    report = progress or (lambda c: None)
    report(counts)
    if not tasks:
        return
    if executor == "dask":
        _execute_dask(tasks, on_rows, counts, report, scheduler, workers)
    else:
        _execute_threads(tasks, on_rows, counts, report, workers)
    counts.running = 0
    report(counts)
