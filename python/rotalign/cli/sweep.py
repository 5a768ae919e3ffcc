"""``rotalign sweep``: a design sweep over Dask workers."""

from __future__ import annotations

from pathlib import Path

import click
from rich.console import Console

from rotalign.cli.common import _console

__all__ = ["sweep"]


@click.command()
@click.argument("spec_path", metavar="SPEC", type=click.Path(dir_okay=False, path_type=Path))
@click.option(
    "--scheduler",
    default=None,
    help="Address of an existing Dask scheduler, tcp://HOST:PORT [default: a LocalCluster].",
)
@click.option(
    "--workers",
    type=click.IntRange(1, 1024),
    default=None,
    help="Workers of the LocalCluster [default: one per core].",
)
@click.option(
    "--out",
    "out",
    type=click.Path(file_okay=False, path_type=Path),
    default=Path("out/sweep"),
    show_default=True,
    help="Output directory; runs already in its runs.parquet are skipped.",
)
@click.option("--retry-failed", is_flag=True, help="Run again the runs recorded as failed.")
def sweep(
    spec_path: Path, scheduler: str | None, workers: int | None, out: Path, retry_failed: bool
) -> None:
    """Run a sweep file: design points x seeds of simulate + align, on Dask.

    Rows go to OUT/runs.parquet (one per run, keyed by design-point hash and seed; a rerun
    resumes and never duplicates a row); OUT/points.csv, OUT/summary.json (best design by the
    criterion, its neighbours, the flat set), OUT/axes.png and OUT/heatmap.png.
    """
    from rotalign.sweep import load_spec, run_sweep
    from rotalign.sweep.cli_progress import sweep_progress

    if scheduler is not None and workers is not None:
        raise click.UsageError("--workers sizes the LocalCluster; it cannot go with --scheduler")
    spec = load_spec(spec_path)
    with sweep_progress(Console(stderr=True), f"sweep {spec_path.name}") as progress:
        result = run_sweep(
            spec,
            out,
            scheduler=scheduler,
            workers=workers,
            progress=progress,
            retry_failed=retry_failed,
        )
    from rotalign.sweep.report import print_sweep

    print_sweep(result, out, _console())
