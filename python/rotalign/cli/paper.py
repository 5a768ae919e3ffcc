"""``rotalign paper``: the source paper reproduced end to end as an offline HTML report."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import click
from rich.console import Console

__all__ = ["paper"]


@click.command()
@click.option(
    "--out",
    "out",
    type=click.Path(file_okay=False, path_type=Path),
    default=Path("out/paper"),
    show_default=True,
    help="Report directory (created, or replaced if it holds an earlier report).",
)
@click.option(
    "--runs",
    type=click.IntRange(2, 100_000),
    default=100,
    show_default=True,
    help="Monte Carlo runs per scheme (the paper simulated 10).",
)
@click.option(
    "--seed",
    type=click.IntRange(0, 2**63 - 1),
    default=1,
    show_default=True,
    help="Base seed of every random draw in the report.",
)
@click.option(
    "--quick",
    is_flag=True,
    help="A 3 x 2 rate/dwell grid instead of 9 x 5 (same physics elsewhere; for tests).",
)
def paper(out: Path, runs: int, seed: int, quick: bool) -> None:
    """Reproduce the source paper end to end as a report (He Changjiu et al. 2016).

    Uses the paper's parameters: 8 min, 18 deg/s, Ts = 1 s, its section 3.1.5 error set with
    docs/theory.md accelerometers, latitude 39.9 deg. Sections: a modulation of every error term,
    b single-factor studies (figs. 2-5), c Monte Carlo of five schemes (fig. 6), d the
    turntable test (table 1), e the rate/dwell trade-off, f the paper's numbers beside ours.
    Writes DIR/index.html (self-contained), DIR/summary.json and DIR/figures/*.png|svg.
    """
    from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

    from rotalign.paper.common import PaperConfig
    from rotalign.paper.report import build_report

    config = (
        PaperConfig.quick_config(runs=runs, seed=seed)
        if quick
        else PaperConfig(runs=runs, seed=seed)
    )
    with Progress(
        TextColumn("[progress.description]{task.description}"),
        BarColumn(),
        TextColumn("{task.completed}/{task.total}"),
        TimeElapsedColumn(),
        console=Console(stderr=True),
    ) as bar:
        tasks: dict[str, Any] = {}

        def progress(step: str, done: int, total: int) -> None:
            if step not in tasks:
                tasks[step] = bar.add_task(step, total=total)
            bar.update(tasks[step], completed=done, total=total)

        index = build_report(config, out, progress)
    click.echo(f"report: {index}")
