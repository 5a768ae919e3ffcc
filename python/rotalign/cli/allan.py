"""``rotalign allan``: noise identification of a still log by Allan deviation."""

from __future__ import annotations

import math
from pathlib import Path

import click

from rotalign._errors import ConfigError
from rotalign.cli.common import FINITE, _console, _examples, _positive

__all__ = ["allan"]


@click.command(
    epilog=_examples(
        "rotalign simulate --scheme static --duration-s 600 --sensor paper --out still.csv",
        "rotalign allan still.csv --out allan",
    )
)
@click.argument("log", type=click.Path(dir_okay=False, path_type=Path))
@click.option(
    "--out",
    "out_dir",
    required=True,
    type=click.Path(file_okay=False, path_type=Path),
    help="Output directory: allan.json, allan.png, allan.svg, sensor.toml.",
)
@click.option(
    "--still-only",
    is_flag=True,
    help="Use only the still segments of the log (pooled) instead of refusing a turning log.",
)
@click.option(
    "--min-still-s", type=FINITE, default=60.0, show_default=True, help="Shortest still segment, s."
)
@click.option("--fit-tau-min-s", type=FINITE, default=0.0, help="Fit only tau >= this, s [0].")
@click.option(
    "--fit-tau-max-s", type=FINITE, default=None, help="Fit only tau <= this, s [no limit]."
)
def allan(
    log: Path,
    out_dir: Path,
    still_only: bool,
    min_still_s: float,
    fit_tau_min_s: float,
    fit_tau_max_s: float | None,
) -> None:
    """Noise identification of a still LOG by overlapping Allan deviation.

    Per gyro and accelerometer axis: the Allan deviation with its 68 % chi-square band, and a
    weighted fit of quantisation, white noise (ARW, VRW), bias instability and rate random
    walk with 1-sigma and 95 % intervals. LOG is a rotalign .csv/.npz log or a PSINS .imu
    file. A log that turns is refused unless --still-only. Writes DIR/allan.json,
    DIR/allan.png, DIR/allan.svg and DIR/sensor.toml (for align/simulate --sensor).
    """
    from rotalign.allan_report import identify, print_allan, write_outputs
    from rotalign.io import validate_log

    _positive("--min-still-s", min_still_s)
    if fit_tau_max_s is None:
        fit_tau_max_s = math.inf
    if not 0.0 <= fit_tau_min_s < fit_tau_max_s:
        raise ConfigError(
            f"--fit-tau-min-s/--fit-tau-max-s: expected 0 <= min < max, got {fit_tau_min_s:g}, "
            f"{fit_tau_max_s:g}"
        )
    from rotalign.readers import read_log

    data = read_log(log)  # every format: CSV, NPZ, HDF5, KF-GINS, PSINS .imu/.mat
    # NaN, too short, non-increasing t and gaps (which would break the cluster times).
    data = validate_log(data, still=False)
    result = identify(
        data,
        still_only=still_only,
        min_still_s=min_still_s,
        tau_range_s=(fit_tau_min_s, fit_tau_max_s),
    )
    print_allan(result, _console())
    for path in write_outputs(result, out_dir):
        click.echo(f"wrote {path}")
