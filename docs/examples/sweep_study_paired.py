"""Paired tests and intervals for docs/sweep-study.md, from a finished sweep's rows.

Usage (after ``rotalign sweep examples/sweep-paper-imu.toml --out out/sweep-paper-imu``)::

    python docs/examples/sweep_study_paired.py out/sweep-paper-imu

Every point of the sweep ran the same seeds, so two points are compared run by run: the paired
t-test of their squared final heading errors (``rotalign.paper.stats.paired_rms``), with the
95 % interval of their RMS ratio. Printed per encoder mode: the best point, whether it sits on
the grid's edge, how many points the paired test cannot tell from it (P >= 0.05), and the
paper's 18 deg/s, 1 s against the best of the mode.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

from rotalign.paper.stats import paired_rms
from rotalign.sweep.store import Store


def main(out: Path) -> int:
    """Print the paired comparisons of the sweep in ``out``; return the exit code."""
    summary = json.loads((out / "summary.json").read_text(encoding="utf-8"))
    table = Store(out).table()
    if table is None:
        print(f"{out}: expected a finished sweep (runs.parquet), found none", file=sys.stderr)
        return 1
    d = table.select(["point_hash", "seed", "heading_err_arcsec", "status"]).to_pydict()
    errs: dict[str, dict[int, float]] = {}
    cols = (d["point_hash"], d["seed"], d["heading_err_arcsec"], d["status"])
    for h, s, e, st in zip(*cols, strict=True):
        if st == "ok":
            errs.setdefault(h, {})[int(s)] = float(e)
    axes = summary["axes"]
    for mode in axes["align.encoder"]:
        pts = [p for p in summary["points"] if p["params"]["align.encoder"] == mode]
        best = min(pts, key=lambda p: p["heading_rms_arcsec"])
        seeds = sorted(errs[best["key"]])

        def vec(p: dict, seeds: list[int] = seeds) -> list[float]:
            return [errs[p["key"]][s] for s in seeds]

        edge = [
            f"{k} {best['params'][k]:g}"
            for k in ("rate_dps", "dwell_s")
            if best["params"][k] in (min(axes[k]), max(axes[k]))
        ]
        tied = [
            p for p in pts if p is not best and paired_rms(vec(p), vec(best))["p_two_sided"] >= 0.05
        ]
        print(
            f"aid {mode}: best {best['params']['scheme']} {best['params']['rate_dps']:g} deg/s "
            f'{best["params"]["dwell_s"]:g} s, RMS {best["heading_rms_arcsec"]:.1f}"; on the '
            f"grid's edge: {', '.join(edge) or 'no'}; {len(tied) + 1} of {len(pts)} points tied "
            "(paired P >= 0.05)"
        )
        for scheme in axes["scheme"]:
            paper = next(
                p
                for p in pts
                if p["params"]["scheme"] == scheme
                and p["params"]["rate_dps"] == 18
                and p["params"]["dwell_s"] == 1
            )
            t = paired_rms(vec(paper), vec(best))
            print(
                f"  18 deg/s, 1 s ({scheme}) over the best: ratio {t['ratio']:.2f} "
                f"[{t['ratio_ci'][0]:.2f}, {t['ratio_ci'][1]:.2f}] (95 %), paired P = "
                f"{t['p_two_sided']:.2g}"
            )
        for p in sorted(pts, key=lambda p: p["heading_rms_arcsec"])[:6]:
            if p is best:
                continue
            t = paired_rms(vec(p), vec(best))
            print(
                f"  {p['params']['scheme']} {p['params']['rate_dps']:g} deg/s "
                f'{p["params"]["dwell_s"]:g} s: RMS {p["heading_rms_arcsec"]:.1f}", ratio '
                f"{t['ratio']:.2f} [{t['ratio_ci'][0]:.2f}, {t['ratio_ci'][1]:.2f}], P = "
                f"{t['p_two_sided']:.2g}"
            )
    return 0


if __name__ == "__main__":
    sys.exit(main(Path(sys.argv[1] if len(sys.argv) > 1 else "out/sweep-paper-imu")))
