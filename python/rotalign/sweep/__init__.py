"""Scheme design at scale: a grid of designs x seeds of simulate + align, on Dask or locally.

A sweep file names fixed values, axes and a criterion (``rotalign.sweep.spec``); the engine
runs each design point's seeds in batched tasks through the core (``engine``, ``task``), on an
in-process Dask ``LocalCluster``, an existing cluster (``scheduler``) or threads; rows stream
into ``OUT/runs.parquet`` keyed by (point hash, seed), so a restart resumes (``store``); the
statistics, the best design and how flat the optimum is (``summary``) and figures (``plots``)
go to ``OUT``.

API
---
load_spec(path) -> SweepSpec
run_sweep(spec, out=None, executor="dask", scheduler=None, workers=None, ...) -> SweepResult
"""

from rotalign.sweep.runner import SweepResult, run_sweep
from rotalign.sweep.spec import Criterion, Point, SweepSpec, load_spec

__all__ = ["Criterion", "Point", "SweepResult", "SweepSpec", "load_spec", "run_sweep"]
