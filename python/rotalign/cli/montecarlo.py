"""``rotalign montecarlo``: N seeded simulate + align runs; RMS against the filter's sigma."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import click
from rich.console import Console

from rotalign.cli.common import (
    FINITE,
    _align_options,
    _console,
    _examples,
    _positive,
    _save_plots,
    _tuning,
    _write_json,
    attitude_options,
    filter_options,
    json_option,
    log_options,
    plot_option,
    scheme_options,
    scheme_spec,
    sea_options,
    sensor_option,
    site_options,
)
from rotalign.output import table_to_stderr

__all__ = ["montecarlo"]


@click.command(
    epilog=_examples(
        "rotalign montecarlo --sensor paper --runs 4 --duration-s 120 --json mc.json",
    )
)
@scheme_options
@log_options
@site_options
@attitude_options
@sensor_option("paper")
@click.option(
    "--tune",
    default=None,
    help="Tune the filter from a preset (ideal, paper, mems, rlg) or a sensor file "
    "[default: the --sensor spec].",
)
@click.option("--runs", type=click.IntRange(1, 100_000), default=100, show_default=True)
@click.option(
    "--seed", type=click.IntRange(0, 2**64 - 1), default=1, show_default=True, help="Base seed."
)
@click.option(
    "--turn-on-gyro-dph",
    type=FINITE,
    default=0.0,
    show_default=True,
    help="1-sigma of a fresh gyro bias per run (turn-on repeatability), deg/h.",
)
@click.option(
    "--turn-on-accel-ug",
    type=FINITE,
    default=0.0,
    show_default=True,
    help="1-sigma of a fresh accelerometer bias per run, ug.",
)
@click.option(
    "--jobs",
    type=click.IntRange(1, 1024),
    default=None,
    help="Threads of the core [default: all cores]; the results do not depend on it.",
)
@sea_options
@click.option(
    "--sea-phases",
    type=click.Choice(["random", "fixed"]),
    default="random",
    show_default=True,
    help="With --sea: random draws every sway line's phase per run (the sea as a random "
    "process); fixed repeats the sea file's one realisation in every run.",
)
@filter_options
@json_option
@plot_option
def montecarlo(
    scheme: str,
    duration_s: float,
    imu_rate_hz: float,
    lat_deg: float,
    height_m: float,
    heading_deg: float,
    pitch_deg: float,
    roll_deg: float,
    sensor: str,
    tune: str | None,
    runs: int,
    seed: int,
    turn_on_gyro_dph: float,
    turn_on_accel_ug: float,
    jobs: int | None,
    sea: str | None,
    motion_lever: tuple[float, float, float],
    sea_phases: str,
    json_out: Path | None,
    plot_dir: Path | None,
    **opts: Any,
) -> None:
    """Run N seeded simulate + align runs in parallel and compare the RMS with the filter's sigma.

    Each run draws its own sensor noise (and turn-on biases) from the base seed; the RMS of the
    final errors is checked against the two-sided 99 % chi-square band of the filter's 1-sigma.
    """
    from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn

    from rotalign.montecarlo import monte_carlo, widened_by_turn_on
    from rotalign.render import print_montecarlo

    _positive("--duration-s", duration_s)
    _positive("--imu-rate-hz", imu_rate_hz)
    from rotalign.config import SCHEME_OPTIONS

    spec = scheme_spec(scheme, {k: opts.pop(k, None) for k in SCHEME_OPTIONS})
    stated = any(opts[k] is not None for k in ("gyro_bias_dph", "accel_bias_ug"))
    tuning = _tuning(tune if tune is not None else sensor, opts)
    if tune is None and not stated:
        # Tuned from the simulated sensor: its bias priors must cover the turn-on spread.
        tuning = widened_by_turn_on(tuning, turn_on_gyro_dph, turn_on_accel_ug)
    options = _align_options(opts)
    with Progress(
        TextColumn("[progress.description]{task.description}"),
        BarColumn(),
        TextColumn("{task.completed}/{task.total} runs"),
        TimeRemainingColumn(),
        console=Console(stderr=True),
        transient=True,
    ) as bar:
        task = bar.add_task(f"Monte Carlo {spec.name}", total=runs)
        result = monte_carlo(
            spec,
            runs=runs,
            seed=seed,
            lat_deg=lat_deg,
            height_m=height_m,
            heading_deg=heading_deg,
            pitch_deg=pitch_deg,
            roll_deg=roll_deg,
            rate_hz=imu_rate_hz,
            duration_s=duration_s,
            sensor=sensor,
            tuning=tuning,
            options=options,
            turn_on_gyro_dph=turn_on_gyro_dph,
            turn_on_accel_ug=turn_on_accel_ug,
            progress=lambda done, total: bar.update(task, completed=done),
            jobs=jobs,
            sea=sea,
            lever_arm_to_motion_centre_m=motion_lever,
            sea_phases=sea_phases,
        )
    print_montecarlo(result, _console(stderr=table_to_stderr(json_out)))
    if plot_dir is not None:
        from rotalign.plots import montecarlo_figures

        _save_plots(plot_dir, montecarlo_figures(result))
    _write_json(json_out, result.to_dict())
