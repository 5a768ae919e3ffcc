"""One task of a sweep: a contiguous range of runs of one design point, executed by the core.

The task is a plain picklable value, so it runs the same in this process, in a local Dask
worker or on a cluster that has rotalign installed. It never raises for a run that fails: the
range is retried one run at a time and each failing run becomes a row with its error.

API
---
Task, run_task(task) -> dict of columns, ROW_FIELDS
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from rotalign.sweep.spec import Point

__all__ = ["ROW_FIELDS", "Task", "failed_rows", "run_task"]

#: Result columns of every row, besides the design point's parameters.
ROW_FIELDS = (
    "point_hash",
    "run",
    "seed",
    "status",
    "error",
    "heading_err_arcsec",
    "heading_sigma_arcsec",
    "pitch_err_arcsec",
    "pitch_sigma_arcsec",
    "roll_err_arcsec",
    "roll_sigma_arcsec",
    "noise_bound_arcsec",
    "t_end_s",
    "hist_t_s",
    "heading_hist_err_arcsec",
    "heading_hist_sigma_arcsec",
)


@dataclass(frozen=True)
class Task:
    """Runs ``first .. first + count - 1`` of one design point.

    Attributes
    ----------
    point : Point
        The design point.
    seed : int
        The sweep's base seed.
    first, count : int
        The run range.
    history_step_s : float
        Spacing of the kept heading history, s.
    threads : int or None
        Threads of the core for this task (None: all cores).
    """

    point: Point
    seed: int
    first: int
    count: int
    history_step_s: float
    threads: int | None = 1

    @property
    def key(self) -> str:
        """Dask key of the task (unique within a sweep)."""
        return f"rotalign-sweep-{self.point.key}-{self.seed}-{self.first}-{self.count}"


def _study(task: Task, first: int, count: int) -> Any:
    from rotalign.montecarlo import monte_carlo

    p = task.point
    r = p.run
    return monte_carlo(
        p.scheme,
        runs=count,
        first=first,
        seed=task.seed,
        lat_deg=r["lat_deg"],
        height_m=r["height_m"],
        heading_deg=r["heading_deg"],
        pitch_deg=r["pitch_deg"],
        roll_deg=r["roll_deg"],
        rate_hz=r["imu_rate_hz"],
        duration_s=r["duration_s"],
        sensor=p.sensor,
        tuning=p.tuning,
        options=p.options,
        turn_on_gyro_dph=r["turn_on_gyro_dph"],
        turn_on_accel_ug=r["turn_on_accel_ug"],
        batch=count,
        jobs=task.threads,
        sea=p.sea,
        lever_arm_to_motion_centre_m=p.motion_lever,
        sea_phases=p.sea_phases,
    )


def _history_index(t: np.ndarray, step: float) -> np.ndarray:
    """Return the first history index at or after each multiple of ``step``, and the last."""
    if t.size == 0:
        return np.zeros(0, dtype=int)
    marks = np.arange(step, t[-1] + 1e-9, step)
    idx = np.unique(np.concatenate([np.searchsorted(t, marks - 1e-9), [t.size - 1]]))
    return idx[idx < t.size]


def _ok_rows(task: Task, mc: Any) -> dict[str, list[Any]]:
    idx = _history_index(np.asarray(mc.history_t_s), task.history_step_s)
    t = [float(x) for x in np.asarray(mc.history_t_s)[idx]]
    n = len(mc.seeds)
    cols: dict[str, list[Any]] = {k: [] for k in ROW_FIELDS}
    for i in range(n):
        err, sig = mc.error_arcsec[i], mc.sigma_arcsec[i]
        cols["point_hash"].append(task.point.key)
        cols["run"].append(task.first + len(cols["run"]))
        cols["seed"].append(int(mc.seeds[i]))
        cols["status"].append("ok")
        cols["error"].append("")
        for j, axis in enumerate(("heading", "pitch", "roll")):
            cols[f"{axis}_err_arcsec"].append(float(err[j]))
            cols[f"{axis}_sigma_arcsec"].append(float(sig[j]))
        cols["noise_bound_arcsec"].append(float(mc.noise_bound_arcsec))
        cols["t_end_s"].append(float(mc.history_t_s[-1]) if len(t) else float("nan"))
        cols["hist_t_s"].append(t)
        cols["heading_hist_err_arcsec"].append(
            [float(x) for x in mc.history_error_arcsec[i, idx, 0]]
        )
        cols["heading_hist_sigma_arcsec"].append(
            [float(x) for x in mc.history_sigma_arcsec[i, idx, 0]]
        )
    return cols


def failed_rows(point: Point, seed: int, runs: range, error: str) -> dict[str, list[Any]]:
    """Return rows recording that ``runs`` of ``point`` failed with ``error`` (NaN results)."""
    from rotalign._core import run_seed

    nan = float("nan")
    cols: dict[str, list[Any]] = {k: [] for k in ROW_FIELDS}
    for i in runs:
        cols["point_hash"].append(point.key)
        cols["run"].append(i)
        cols["seed"].append(int(run_seed(seed, i)))
        cols["status"].append("failed")
        cols["error"].append(" ".join(error.split()))
        for k in ROW_FIELDS[5:13]:
            cols[k].append(nan)
        for k in ROW_FIELDS[13:]:
            cols[k].append([])
    return cols


def _merge(a: dict[str, list[Any]], b: dict[str, list[Any]]) -> dict[str, list[Any]]:
    return {k: a[k] + b[k] for k in ROW_FIELDS}


def run_task(task: Task) -> dict[str, list[Any]]:
    """Run a task's range; return its rows as columns (one row per run, failures included).

    Parameters
    ----------
    task : Task
        What to run.

    Returns
    -------
    dict of str to list
        Columns ``ROW_FIELDS`` (parameters are added by the store).
    """
    try:
        return _ok_rows(task, _study(task, task.first, task.count))
    except Exception:  # noqa: BLE001 - find which runs fail and record each one's error
        pass
    cols: dict[str, list[Any]] = {k: [] for k in ROW_FIELDS}
    for i in range(task.first, task.first + task.count):
        one = Task(task.point, task.seed, i, 1, task.history_step_s, task.threads)
        try:
            part = _ok_rows(one, _study(one, i, 1))
        except Exception as e:  # noqa: BLE001 - a failed run is a row, never a lost one
            part = failed_rows(task.point, task.seed, range(i, i + 1), f"{type(e).__name__}: {e}")
        cols = _merge(cols, part)
    return cols
