"""Run a sweep end to end: resume from ``OUT``, execute the missing runs, summarise, plot.

``OUT`` receives ``runs.parquet`` (one row per run), ``points.csv`` (one row per design point),
``summary.json`` (the best design by the criterion, its neighbours, the flat set, every point),
``axes.png`` and ``heatmap.png``, and ``spec.json`` (the sweep as read). Without ``out`` the
rows are kept in memory (the paper report uses this).

API
---
SweepResult, run_sweep(spec, out=None, ...)
"""

from __future__ import annotations

import csv
import io
import json
import math
import os
import threading
import time
import uuid
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from rotalign._core import run_seed
from rotalign.sweep.engine import Counts, Progress, execute, plan
from rotalign.sweep.plots import load_plotting, plot_axes, plot_heatmap
from rotalign.sweep.spec import Point, SweepSpec, _normal
from rotalign.sweep.store import Store
from rotalign.sweep.summary import summarize
from rotalign.sweep.task import ROW_FIELDS, Task

__all__ = ["SweepResult", "run_sweep"]

#: Seconds between merges of the finished parts into runs.parquet while a sweep runs.
_MERGE_EVERY_S = 30.0


@dataclass(frozen=True)
class SweepResult:
    """A finished sweep.

    Attributes
    ----------
    spec : SweepSpec
        The sweep.
    points : list of Point
        Its design points, in grid order.
    rows : dict
        Each point hash's rows (columns as lists; ``ROW_FIELDS``).
    summary : dict
        What ``summarize`` returns.
    added : int
        Rows written by this call (0 when everything was already done).
    """

    spec: SweepSpec
    points: list[Point]
    rows: dict[str, dict[str, list[Any]]]
    summary: dict[str, Any]
    added: int


def _json_safe(obj: Any) -> Any:
    if isinstance(obj, float):
        return obj if math.isfinite(obj) else None
    if isinstance(obj, dict):
        return {str(k): _json_safe(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_json_safe(v) for v in obj]
    return obj


def _write_text(path: Path, text: str) -> None:
    tmp = path.with_name(f".{path.name}.{uuid.uuid4().hex[:8]}.tmp")
    try:
        tmp.write_text(text, encoding="utf-8")
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)


def _points_csv(summary: dict[str, Any]) -> str:
    stats = [
        "key",
        "ok",
        "failed",
        "heading_rms_arcsec",
        "heading_rms_lo_arcsec",
        "heading_rms_hi_arcsec",
        "heading_mean_arcsec",
        "heading_sigma_arcsec",
        "pitch_rms_arcsec",
        "roll_rms_arcsec",
        "noise_bound_arcsec",
        "t_target_s",
        "criterion",
    ]
    params = list(summary["points"][0]["params"]) if summary["points"] else []
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(params + stats)
    for e in summary["points"]:
        w.writerow([e["params"][k] for k in params] + [e[k] for k in stats])
    return buf.getvalue()


def _by_point(table: Any, wanted: set[tuple[str, int]]) -> dict[str, dict[str, list[Any]]]:
    out: dict[str, dict[str, list[Any]]] = {}
    if table is None:
        return out
    d = table.select(list(ROW_FIELDS)).to_pydict()
    for i, h in enumerate(d["point_hash"]):
        if (h, int(d["seed"][i])) not in wanted:
            continue  # a run of an earlier spec (another point or seed) stays on disk only
        rows = out.setdefault(h, {k: [] for k in ROW_FIELDS})
        for k in ROW_FIELDS:
            rows[k].append(d[k][i])
    return out


def _write_outputs(out: Path, spec: SweepSpec, summary: dict[str, Any]) -> None:
    spec_doc = {
        "source": spec.source,
        "seeds": spec.seeds,
        "seed": spec.seed,
        "batch": spec.batch,
        "history_step_s": spec.history_step_s,
        "criterion": _normal(spec.criterion.__dict__),
        "base": _normal(spec.base),
        "axes": _normal(spec.axes),
    }
    _write_text(out / "spec.json", json.dumps(_json_safe(spec_doc), indent=2, sort_keys=True))
    _write_text(out / "summary.json", json.dumps(_json_safe(summary), indent=2, sort_keys=True))
    _write_text(out / "points.csv", _points_csv(summary))
    plot_axes(summary, out / "axes.png")
    swept = [k for k, v in spec.axes.items() if len(v) > 1]
    heat = spec.heatmap or (tuple(swept[:2]) if len(swept) >= 2 else ())
    if len(heat) == 2:
        plot_heatmap(summary, (heat[0], heat[1]), out / "heatmap.png")


def run_sweep(
    spec: SweepSpec,
    out: Path | None = None,
    *,
    executor: str = "dask",
    scheduler: str | None = None,
    workers: int | None = None,
    progress: Progress | None = None,
    retry_failed: bool = False,
) -> SweepResult:
    """Run (or resume) a sweep.

    Parameters
    ----------
    spec : SweepSpec
        The sweep.
    out : pathlib.Path, optional
        Output directory; runs already in it are skipped. None: in memory, nothing written.
    executor : str
        ``"dask"`` (LocalCluster or ``scheduler``) or ``"threads"`` (this process).
    scheduler : str, optional
        Address of an existing Dask scheduler, ``tcp://HOST:PORT``.
    workers : int, optional
        Local workers (default one per core).
    progress : callable, optional
        ``progress(counts)`` with done, running, failed and total runs.
    retry_failed : bool
        Run again the runs recorded as failed (a success replaces the failed row).

    Returns
    -------
    SweepResult
        Rows, statistics and the best design.
    """
    points = spec.points()
    seeds = [run_seed(spec.seed, i) for i in range(spec.seeds)]
    wanted = {(p.key, s) for p in points for s in seeds}
    store = Store(out) if out is not None else None
    memory: dict[str, dict[str, list[Any]]] = {}
    if store is not None:
        store.check_columns(points)
    done = store.done_keys(retry_failed) if store is not None else set()
    tasks = plan(spec, points, done)
    total = len(points) * spec.seeds
    counts = Counts(total=total, done=total - sum(t.count for t in tasks))
    added = 0

    last_merge = time.monotonic()
    if out is not None and tasks:
        # The figures are drawn after the last run: their library (about 0.4 s of CPU) loads
        # while the runs go, not in the serial tail that bounds the speed-up over workers.
        threading.Thread(target=load_plotting, name="rotalign-load-plotting", daemon=True).start()

    def on_rows(task: Task, cols: dict[str, list[Any]]) -> None:
        nonlocal added, last_merge
        if store is not None:
            added += store.write_part(task.point, cols)
            if time.monotonic() - last_merge > _MERGE_EVERY_S:
                store.merge()
                last_merge = time.monotonic()
            return
        rows = memory.setdefault(task.point.key, {k: [] for k in ROW_FIELDS})
        for k in ROW_FIELDS:
            rows[k].extend(cols[k])
        added += len(cols["point_hash"])

    try:
        execute(
            tasks,
            on_rows,
            counts,
            executor=executor,
            scheduler=scheduler,
            workers=workers,
            progress=progress,
        )
    finally:
        table = store.merge() if store is not None else None
    rows = _by_point(table, wanted) if store is not None else memory
    for r in rows.values():
        order = sorted(range(len(r["run"])), key=lambda i: r["run"][i])
        for k in ROW_FIELDS:
            r[k] = [r[k][i] for i in order]
    summary = summarize(spec, points, rows)
    if out is not None:
        _write_outputs(Path(out), spec, summary)
    return SweepResult(spec, points, rows, summary, added)
