"""Text report of a finished sweep: runs, the best design, its neighbours, the flat set.

API
---
print_sweep(result, out, console)
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from rich.console import Console
from rich.table import Table

from rotalign.sweep.runner import SweepResult

__all__ = ["print_sweep"]


def _params(e: dict[str, Any], axes: list[str]) -> str:
    return ", ".join(
        f"{k} = {e['params'][k]:g}"
        if isinstance(e["params"][k], float)
        else f"{k} = {e['params'][k]}"
        for k in axes
    )


def print_sweep(result: SweepResult, out: Path | None, console: Console) -> None:
    """Print the sweep's outcome (what ``summary.json`` holds, in short)."""
    s = result.summary
    axes = list(result.spec.axes)
    kind = s["criterion"]["kind"]
    console.print(
        f"{len(result.points)} design points x {result.spec.seeds} seeds (seed "
        f"{result.spec.seed}): {s['runs']['ok']} runs ok, {s['runs']['failed']} failed, "
        f"{result.added} new"
    )
    if s["best"] is None:
        console.print("no design point has a successful run")
        return
    crit = (
        "RMS final heading"
        if kind == "rms_heading"
        else f"time to {s['criterion']['target_arcsec']:g} arcsec RMS heading"
    )
    t = Table(title=f"best by {crit} and its neighbours")
    for col in (
        "design",
        "RMS heading (arcsec)",
        "95 % interval",
        "sigma (arcsec)",
        "t target (s)",
        "rel. to best",
    ):
        t.add_column(col)
    for e in [s["best"], *s["neighbours"]]:
        rel = e.get("relative_to_best")
        t.add_row(
            ("* " if e is s["best"] else "  ") + _params(e, axes),
            f"{e['heading_rms_arcsec']:.1f}",
            f"{e['heading_rms_lo_arcsec']:.1f} .. {e['heading_rms_hi_arcsec']:.1f}",
            f"{e['heading_sigma_arcsec']:.1f}",
            f"{e['t_target_s']:.0f}",
            "-" if rel is None else f"{rel:.3f}",
        )
    console.print(t)
    f = s["flat"]
    console.print(f"flat set: {f['count']} of {len(result.points)} points ({f['rule']})")
    if out is not None:
        console.print(f"results: {out / 'runs.parquet'}, {out / 'summary.json'}")
