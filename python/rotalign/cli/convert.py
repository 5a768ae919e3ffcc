"""``rotalign convert``: convert a log between any two formats."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import click

from rotalign.cli.common import _examples
from rotalign.cli.inputs import input_options
from rotalign.output import check_target

__all__ = ["convert"]


@click.command(
    epilog=_examples(
        "rotalign simulate --scheme improved --duration-s 60 --seed 4 --out c.csv",
        "rotalign convert c.csv c.npz",
    )
)
@click.argument("src", metavar="IN", type=click.Path(dir_okay=False, path_type=Path))
@click.argument("dst", metavar="OUT", type=click.Path(dir_okay=False, path_type=Path))
@click.option(
    "--to",
    "out_format",
    type=click.Choice(["csv", "npz", "hdf5", "kf-gins", "psins-imu", "psins-mat"]),
    help="Output format [from OUT's name: .csv .csv.gz .npz .h5 .imu .mat; .txt = kf-gins].",
)
@input_options
def convert(src: Path, dst: Path, out_format: str | None, **opts: Any) -> None:
    """Convert IN to OUT between any two log formats (via rotalign's layout).

    The input options read IN as `align` does (columns, units, axes, gaps, window); OUT is
    written atomically in rotalign's frame (or the format's own: front-right-down for
    KF-GINS, counts for PSINS .imu).
    """
    from rotalign.cli.inputs import read_from_options, report_warnings
    from rotalign.readers import write_output

    read = read_from_options(src, opts, segments=False)
    check_target(dst, "OUT")
    dropped = write_output(dst, read.log, out_format)
    report_warnings(read.warnings + dropped)
    click.echo(f"wrote {dst}: {len(read.log)} samples ({read.fmt} to {out_format or 'by name'})")
