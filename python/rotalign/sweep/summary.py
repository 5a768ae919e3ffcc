"""Per-point statistics of a sweep, the best design, its neighbours and how flat the optimum is.

For each design point over its successful runs: RMS, mean and RMS of the filter's 1-sigma of
the final heading (pitch and roll RMS too), a 95 % chi-square interval of the true RMS
(``RMS / hi .. RMS / lo`` with ``chi_ratio_band``), the white-noise bound N/(Omega cos L sqrt(T))
and the time after which the RMS heading error stays at or below the criterion's target.

The optimum counts as flat along the points whose 95 % interval overlaps the best one's: with
the seeds run, they cannot be told apart from it.

API
---
PointStats, summarize(spec, points, table) -> dict, point_stats(...)
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from rotalign.montecarlo import chi_ratio_band
from rotalign.schema import SCHEMA_VERSION
from rotalign.sweep.spec import Point, SweepSpec

__all__ = ["CONFIDENCE", "PointStats", "point_stats", "summarize"]

#: Two-sided confidence of the RMS intervals.
CONFIDENCE = 0.95


@dataclass(frozen=True)
class PointStats:
    """Statistics of one design point (arcsec, s); NaN where no run succeeded."""

    key: str
    ok: int
    failed: int
    heading_rms_arcsec: float
    heading_rms_lo_arcsec: float
    heading_rms_hi_arcsec: float
    heading_mean_arcsec: float
    heading_sigma_arcsec: float
    pitch_rms_arcsec: float
    roll_rms_arcsec: float
    noise_bound_arcsec: float
    t_target_s: float
    criterion: float


def _rms(x: np.ndarray) -> float:
    return float(np.sqrt(np.mean(np.square(x)))) if x.size else math.nan


def _t_target(t: list[float], hist: list[list[float]], target: float) -> float:
    """Return the first history time after which the RMS stays <= target (NaN: never)."""
    if not hist or not t:
        return math.nan
    m = min(len(h) for h in hist)
    rms = np.sqrt(np.mean(np.square(np.asarray([h[:m] for h in hist])), axis=0))
    above = np.nonzero(rms > target)[0]
    if above.size == 0:
        return float(t[0])
    k = int(above[-1]) + 1
    return float(t[k]) if k < m else math.nan


def point_stats(spec: SweepSpec, point: Point, rows: dict[str, list[Any]]) -> PointStats:
    """Return the statistics of one point from its rows (columns as lists)."""
    ok = [i for i, s in enumerate(rows["status"]) if s == "ok"]
    failed = len(rows["status"]) - len(ok)

    def col(name: str) -> np.ndarray:
        return np.asarray([rows[name][i] for i in ok], dtype=float)

    h = col("heading_err_arcsec")
    rms = _rms(h)
    lo_r, hi_r = chi_ratio_band(len(ok), CONFIDENCE) if ok else (math.nan, math.nan)
    t_hist = rows["hist_t_s"][ok[0]] if ok else []
    t_target = _t_target(
        t_hist, [rows["heading_hist_err_arcsec"][i] for i in ok], spec.criterion.target_arcsec
    )
    crit = rms if spec.criterion.kind == "rms_heading" else t_target
    return PointStats(
        key=point.key,
        ok=len(ok),
        failed=failed,
        heading_rms_arcsec=rms,
        heading_rms_lo_arcsec=rms / hi_r if ok else math.nan,
        heading_rms_hi_arcsec=rms / lo_r if ok and lo_r > 0 else math.nan,
        heading_mean_arcsec=float(np.mean(h)) if ok else math.nan,
        heading_sigma_arcsec=_rms(col("heading_sigma_arcsec")),
        pitch_rms_arcsec=_rms(col("pitch_err_arcsec")),
        roll_rms_arcsec=_rms(col("roll_err_arcsec")),
        noise_bound_arcsec=float(col("noise_bound_arcsec")[0]) if ok else math.nan,
        t_target_s=t_target,
        criterion=crit,
    )


def _finite(x: float) -> float | None:
    return x if math.isfinite(x) else None


def summarize(
    spec: SweepSpec, points: list[Point], rows_by_point: dict[str, dict[str, list[Any]]]
) -> dict[str, Any]:
    """Return the statistics of every point, the best one, its neighbours and the flat set.

    Parameters
    ----------
    spec : SweepSpec
        The sweep.
    points : list of Point
        Its design points.
    rows_by_point : dict
        Rows (columns as lists) of each point hash.

    Returns
    -------
    dict
        ``points`` (params, index and stats of each), ``best``, ``neighbours``, ``flat``,
        ``criterion``, ``seeds``, ``seed``.
    """
    empty: dict[str, list[Any]] = {k: [] for k in ("status", "hist_t_s")}
    stats = [point_stats(spec, p, rows_by_point.get(p.key, empty)) for p in points]
    entries = [
        {"params": p.params, "index": list(p.index), **asdict(s)}
        for p, s in zip(points, stats, strict=True)
    ]
    usable = [i for i, s in enumerate(stats) if math.isfinite(s.criterion)]
    out: dict[str, Any] = {
        "schema_version": SCHEMA_VERSION,
        "criterion": asdict(spec.criterion),
        "seeds": spec.seeds,
        "seed": spec.seed,
        "confidence": CONFIDENCE,
        "axes": {k: v for k, v in spec.axes.items()},
        "points": entries,
        "runs": {"ok": sum(s.ok for s in stats), "failed": sum(s.failed for s in stats)},
    }
    if not usable:
        out.update(best=None, neighbours=[], flat={"count": 0, "points": [], "axes": {}})
        return out
    b = min(usable, key=lambda i: stats[i].criterion)
    bi = entries[b]["index"]
    neighbours = [
        i
        for i, e in enumerate(entries)
        if sum(abs(x - y) for x, y in zip(e["index"], bi, strict=True)) == 1
    ]
    best = stats[b]
    if spec.criterion.kind == "rms_heading":
        flat = [
            i
            for i in usable
            if stats[i].heading_rms_lo_arcsec <= best.heading_rms_hi_arcsec
            and stats[i].heading_rms_hi_arcsec >= best.heading_rms_lo_arcsec
        ]
        rule = f"{CONFIDENCE:.0%} intervals of the RMS overlap the best one's"
    else:
        # Time to target is read off a history sampled every history_step_s: one step apart
        # is within the resolution.
        flat = [
            i for i in usable if stats[i].criterion <= best.criterion + spec.history_step_s + 1e-9
        ]
        rule = f"reach the target within one history step ({spec.history_step_s:g} s) of the best"
    flat_axes = {
        name: sorted({points[i].params[name] for i in flat}, key=_order) for name in spec.axes
    }
    out["best"] = {**entries[b], "relative_to_best": 1.0}
    out["neighbours"] = [
        {
            **entries[i],
            "relative_to_best": _finite(stats[i].criterion / best.criterion)
            if best.criterion
            else None,
        }
        for i in neighbours
    ]
    out["flat"] = {"rule": rule, "count": len(flat), "points": [stats[i].key for i in flat]}
    out["flat"]["axes"] = flat_axes
    return out


def _order(v: Any) -> tuple[int, float, str]:
    """Sort numbers by value, before anything else (by its text)."""
    if isinstance(v, float):
        return (0, v, "")
    return (1, 0.0, str(v))
