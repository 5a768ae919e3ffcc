"""The sweep's results on disk: ``OUT/runs.parquet``, fed by part files as tasks finish.

Each finished task is written at once to ``OUT/parts/`` (temporary file, then rename), so a
crash loses at most the tasks still running. ``merge`` (every 30 s while a sweep runs, and at
its end) folds the parts into ``runs.parquet``
(again through a temporary file and a rename) and removes them; a run is keyed by
(``point_hash``, ``seed``) and kept once: an ``ok`` row wins over a ``failed`` one, otherwise
the first written. A restarted sweep reads the keys already there and runs only the rest.

API
---
Store(out), Store.done_keys(retry_failed), Store.write_part(point, cols), Store.merge(),
Store.table()
"""

from __future__ import annotations

import os
import uuid
from pathlib import Path
from typing import Any

import pyarrow as pa
import pyarrow.parquet as pq

from rotalign._errors import ConfigError
from rotalign.sweep.spec import Point

__all__ = ["Store"]

RUNS = "runs.parquet"
PARTS = "parts"


class Store:
    """Results of a sweep in ``out``.

    Parameters
    ----------
    out : pathlib.Path
        The output directory (created).
    """

    def __init__(self, out: Path) -> None:
        self.out = Path(out)
        if self.out.exists() and not self.out.is_dir():
            raise ConfigError(f"{self.out}: expected a directory for the sweep's output")
        (self.out / PARTS).mkdir(parents=True, exist_ok=True)

    @property
    def runs_path(self) -> Path:
        """``OUT/runs.parquet``."""
        return self.out / RUNS

    def _parts(self) -> list[Path]:
        return sorted((self.out / PARTS).glob("*.parquet"))

    def _read(self, path: Path) -> pa.Table:
        try:
            return pq.read_table(path)
        except (OSError, pa.ArrowInvalid) as e:
            raise ConfigError(f"{path}: cannot read the results ({e})") from None

    def table(self) -> pa.Table | None:
        """Every row on disk (``runs.parquet`` and the parts, deduplicated), or None."""
        tables = [self._read(p) for p in [self.runs_path, *self._parts()] if p.exists()]
        if not tables:
            return None
        try:
            merged = pa.concat_tables(tables, promote_options="default")
        except (pa.ArrowInvalid, pa.ArrowTypeError) as e:
            raise ConfigError(
                f"{self.out}: the rows on disk do not fit together (an earlier sweep gave a "
                f"parameter another type: {e}); use another --out"
            ) from None
        return _dedupe(merged)

    def check_columns(self, points: list[Point]) -> None:
        """Refuse points whose parameters would change the type of a column already on disk."""
        t = self.table()
        if t is None:
            return
        for p in points:
            for k, v in p.params.items():
                if k in t.schema.names and t.schema.field(k).type != pa.array([v]).type:
                    raise ConfigError(
                        f"{self.out}: parameter {k} = {v!r} is a {pa.array([v]).type} here but "
                        f"a {t.schema.field(k).type} in the rows already on disk; use another --out"
                    )

    def done_keys(self, retry_failed: bool = False) -> set[tuple[str, int]]:
        """Keys (point hash, seed) already on disk (failed ones too unless ``retry_failed``)."""
        t = self.table()
        if t is None:
            return set()
        d = t.select(["point_hash", "seed", "status"]).to_pydict()
        return {
            (h, int(s))
            for h, s, st in zip(d["point_hash"], d["seed"], d["status"], strict=True)
            if st == "ok" or not retry_failed
        }

    def write_part(self, point: Point, cols: dict[str, list[Any]]) -> int:
        """Write one task's rows (with the point's parameters as columns); return the count."""
        n = len(cols["point_hash"])
        if n == 0:
            return 0
        data: dict[str, Any] = {k: [v] * n for k, v in point.params.items()}
        data.update(cols)
        table = pa.table({k: pa.array(v, type=_type(k)) for k, v in data.items()})
        name = f"{point.key}-{cols['run'][0]}-{uuid.uuid4().hex[:8]}.parquet"
        _atomic_write(table, self.out / PARTS / name)
        return n

    def merge(self) -> pa.Table | None:
        """Fold the parts into ``runs.parquet``; return the merged table (None if empty)."""
        parts = self._parts()
        t = self.table()
        if t is None:
            return None
        if parts or not self.runs_path.exists():
            _atomic_write(t, self.runs_path)
        for p in parts:
            p.unlink(missing_ok=True)
        return t


_LIST = pa.list_(pa.float64())
_FIXED = {
    "point_hash": pa.string(),
    "run": pa.int64(),
    "seed": pa.uint64(),
    "status": pa.string(),
    "error": pa.string(),
    "hist_t_s": _LIST,
    "heading_hist_err_arcsec": _LIST,
    "heading_hist_sigma_arcsec": _LIST,
}


def _type(name: str) -> pa.DataType | None:
    """Return the fixed type of a result column (a column of NaNs must still be float64)."""
    if name in _FIXED:
        return _FIXED[name]
    if name.endswith("_arcsec") or name == "t_end_s":
        return pa.float64()
    return None


def _dedupe(t: pa.Table) -> pa.Table:
    """Keep one row per (point_hash, seed): an ok row first, else the earliest."""
    d = t.select(["point_hash", "seed", "status"]).to_pydict()
    best: dict[tuple[str, int], int] = {}
    for i, (h, s, st) in enumerate(zip(d["point_hash"], d["seed"], d["status"], strict=True)):
        k = (h, int(s))
        j = best.get(k)
        if j is None or (st == "ok" and d["status"][j] != "ok"):
            best[k] = i
    keep = sorted(best.values())
    return t.take(pa.array(keep, type=pa.int64())) if len(keep) != t.num_rows else t


def _atomic_write(table: pa.Table, path: Path) -> None:
    tmp = path.with_name(f".{path.name}.{uuid.uuid4().hex[:8]}.tmp")
    try:
        pq.write_table(table, tmp)
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)
