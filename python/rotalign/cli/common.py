"""The options and helpers several commands share.

Site, attitude, scheme, log, filter and sea options; output checks; the examples epilog.
"""

from __future__ import annotations

import json
import math
import sys
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any, TypeVar

import click
from rich.console import Console

from rotalign._errors import ConfigError
from rotalign.align import OPTIONAL_STATES, AlignOptions, Tuning
from rotalign.output import check_directory, check_target, write_output

if TYPE_CHECKING:
    from rotalign.config import SchemeSpec

__all__ = [
    "FINITE",
    "FiniteFloat",
    "attitude_options",
    "filter_options",
    "json_option",
    "log_options",
    "plot_option",
    "scheme_options",
    "scheme_spec",
    "sea_options",
    "sensor_option",
    "site_options",
]

F = TypeVar("F", bound=Callable[..., Any])


class FiniteFloat(click.ParamType):
    """A float option that refuses NaN and infinities."""

    name = "number"

    def convert(
        self, value: Any, param: click.Parameter | None, ctx: click.Context | None
    ) -> float:
        """Parse ``value`` as a finite float."""
        if isinstance(value, float) and math.isfinite(value):
            return value
        try:
            x = float(value)
        except (TypeError, ValueError):
            self.fail(f"expected a number, got '{value}'", param, ctx)
        if not math.isfinite(x):
            self.fail(f"expected a finite number, got '{value}'", param, ctx)
        return x


FINITE = FiniteFloat()


def _stack(*decorators: Callable[[F], F]) -> Callable[[F], F]:
    def apply(f: F) -> F:
        for d in reversed(decorators):
            f = d(f)
        return f

    return apply


scheme_options = _stack(
    click.option(
        "--scheme",
        "scheme",
        default="improved",
        show_default=True,
        help="Built-in scheme name or alias (see `rotalign schemes`), or a TOML/JSON "
        "schedule file.",
    ),
    click.option("--rate-dps", type=FINITE, help="Cruise rate of the moves, deg/s [18]."),
    click.option(
        "--dwell-s",
        type=FINITE,
        help="Dwell after each move, s [1]; two-position: time at the first azimuth.",
    ),
    click.option(
        "--accel-dps2",
        type=FINITE,
        help="Acceleration limit, deg/s^2 (or give --inertia-kgm2 and --torque-nm).",
    ),
    click.option(
        "--inertia-kgm2", type=FINITE, help="IMU inertia about the axis, kg m^2 [1.4043]."
    ),
    click.option("--torque-nm", type=FINITE, help="Motor torque, N m [1.4]."),
    click.option("--theta0-deg", type=FINITE, help="Encoder angle at t = 0, deg [0]."),
    click.option(
        "--sense",
        type=click.Choice(["ccw", "cw"]),
        help="Direction of the first move seen from above [ccw].",
    ),
    click.option(
        "--second-azimuth-deg",
        type=FINITE,
        help="Two-position: second azimuth relative to the first, deg [180].",
    ),
    click.option("--positions", type=int, help="n-position: number of azimuths [4]."),
    click.option(
        "--index-time-s",
        type=FINITE,
        help="Two-position: time at the first azimuth, s [centres the move].",
    ),
)


site_options = _stack(
    click.option(
        "--lat-deg",
        type=FINITE,
        default=39.9,
        show_default=True,
        help="Geodetic latitude, deg (north positive).",
    ),
    click.option(
        "--height-m",
        type=FINITE,
        default=50.0,
        show_default=True,
        help="Height above the WGS-84 ellipsoid, m.",
    ),
)


attitude_options = _stack(
    click.option(
        "--heading-deg",
        type=FINITE,
        default=0.0,
        show_default=True,
        help="Carrier heading, deg clockwise from true north.",
    ),
    click.option(
        "--pitch-deg",
        type=FINITE,
        default=0.0,
        show_default=True,
        help="Carrier pitch, deg (front up positive).",
    ),
    click.option(
        "--roll-deg",
        type=FINITE,
        default=0.0,
        show_default=True,
        help="Carrier roll, deg (PSINS convention).",
    ),
)


log_options = _stack(
    click.option(
        "--duration-s", type=FINITE, default=480.0, show_default=True, help="Log length, s."
    ),
    click.option(
        "--imu-rate-hz", type=FINITE, default=100.0, show_default=True, help="IMU output rate, Hz."
    ),
)


def sensor_option(default: str) -> Callable[[F], F]:
    """Return ``--sensor`` (a preset or a sensor file) with ``default``."""
    return click.option(
        "--sensor",
        default=default,
        show_default=True,
        help="Sensor errors: 'ideal', 'paper' (the paper's set), 'mems' (tactical MEMS), "
        "'rlg' (navigation RLG) or a TOML/JSON sensor file.",
    )


def _checked_output(ctx: click.Context, param: click.Parameter, value: Path | None) -> Any:
    # Checked while parsing, so a bad path fails before any work and leaves nothing behind.
    check_target(value, (param.opts or [f"--{param.name}"])[0])
    return value


def _checked_plot_dir(ctx: click.Context, param: click.Parameter, value: Path | None) -> Any:
    # The figure directory itself may be created (like `paper --out`), its parent may not.
    if value is not None:
        check_directory(value, "--plot")
    return value


json_option = click.option(
    "--json",
    "json_out",
    type=click.Path(dir_okay=False, path_type=Path),
    callback=_checked_output,
    help="Also write the result as JSON to this file ('-': stdout, the table then to stderr).",
)


plot_option = click.option(
    "--plot",
    "plot_dir",
    type=click.Path(file_okay=False, path_type=Path),
    callback=_checked_plot_dir,
    help="Write figures (PNG and SVG) into this directory (created if only it is missing).",
)


def scheme_spec(scheme: str, opts: dict[str, Any]) -> SchemeSpec:
    """Build a ``SchemeSpec`` from the scheme options, naming options in errors.

    Parameters
    ----------
    scheme : str
        The ``--scheme`` value.
    opts : dict
        The command's keyword arguments (scheme keys not given are None).

    Returns
    -------
    SchemeSpec
        The validated spec.
    """
    from rotalign.config import SCHEME_OPTIONS, SchemeSpec, validate

    data: dict[str, Any] = {"name": scheme}
    data.update({k: opts[k] for k in SCHEME_OPTIONS if opts.get(k) is not None})
    return validate(SchemeSpec, data, "", options=True)


def _positive(name: str, value: float) -> float:
    if not value > 0.0:
        raise ConfigError(f"{name}: expected a number > 0, got {value:g}")
    return value


def _write_json(path: Path | None, data: dict[str, Any]) -> None:
    if path is None:
        return
    text = (json.dumps(data, indent=2, sort_keys=True) + "\n").encode()
    write_output(path, text, "--json")


def _console(stderr: bool = False) -> Console:
    # stderr when the data go to stdout (`--json -`), so a pipe gets nothing but the data.
    stream = sys.stderr if stderr else sys.stdout
    return Console(width=None if stream.isatty() else 130, highlight=False, stderr=stderr)


def _examples(*commands: str) -> str:
    """Return a command's epilog: its examples, kept as lines (docs/cli.md runs them)."""
    return "\b\nExamples:\n" + "\n".join(f"  {c}" for c in commands)


# A moored ship's sway (simulate, montecarlo).
sea_options = _stack(
    click.option(
        "--sea",
        default=None,
        metavar="calm|moderate|rough|anchor|FILE",
        help="Carrier sway: a sea-state preset or TOML/JSON file (default: a still carrier).",
    ),
    click.option(
        "--lever-arm-to-motion-centre-m",
        "motion_lever",
        type=(FINITE, FINITE, FINITE),
        default=(0.0, 0.0, 0.0),
        show_default=True,
        metavar="X Y Z",
        help="The IMU's position from the ship's centre of rotation, m (x right, y bow, z up).",
    ),
)


filter_options = _stack(
    click.option(
        "--arw-dpsh", type=FINITE, help="Override the tuning's gyro ARW, deg/sqrt(h) (all axes)."
    ),
    click.option(
        "--vrw-ugrthz",
        type=FINITE,
        help="Override the tuning's accelerometer VRW, ug/sqrt(Hz) (all axes).",
    ),
    click.option(
        "--gyro-bias-dph", type=FINITE, help="Override the gyro bias 1-sigma prior, deg/h."
    ),
    click.option(
        "--accel-bias-ug", type=FINITE, help="Override the accelerometer bias 1-sigma prior, ug."
    ),
    click.option(
        "--kf-dt-s", type=FINITE, default=0.1, show_default=True, help="Kalman filter step, s."
    ),
    click.option(
        "--coarse",
        "coarse_method",
        type=click.Choice(["inertial", "analytic"]),
        default="inertial",
        show_default=True,
        help="Coarse method: inertial-frame (works while turning) or analytic (still IMU).",
    ),
    click.option(
        "--coarse-s", type=FINITE, default=60.0, show_default=True, help="Coarse window, s."
    ),
    click.option(
        "--encoder",
        type=click.Choice(["auto", "off", "heading", "attitude"]),
        default="auto",
        show_default=True,
        help="Encoder heading-constancy measurement: auto = on when the log has theta.",
    ),
    click.option(
        "--encoder-sigma-arcsec",
        type=FINITE,
        default=2.0,
        show_default=True,
        help="Encoder measurement 1-sigma, arcsec.",
    ),
    click.option(
        "--states",
        default="",
        help="Comma-separated optional filter states: " + ", ".join(OPTIONAL_STATES) + ".",
    ),
    click.option(
        "--passes",
        type=int,
        default=1,
        show_default=True,
        help="1, 3, 5 ...: forward-backward passes.",
    ),
    click.option(
        "--heading-prior-deg",
        type=FINITE,
        default=None,
        help="Initial heading 1-sigma of the fine filter, deg [default: 3x the coarse "
        "stage's own 1-sigma].",
    ),
    click.option(
        "--level-prior-arcsec",
        type=FINITE,
        default=60.0,
        show_default=True,
        help="Initial level 1-sigma, arcsec.",
    ),
    click.option(
        "--sigma-v-mps",
        type=FINITE,
        default=None,
        help="Zero-velocity measurement 1-sigma per update, m/s [default: the base's own "
        "micro-motion, read from the log].",
    ),
)


def _tuning(sensor: str | None, opts: dict[str, Any]) -> Tuning:
    base = Tuning.default() if sensor is None else Tuning.from_sensor(sensor)
    return base.with_overrides(
        arw_dpsh=opts.pop("arw_dpsh"),
        vrw_ug_per_sqrt_hz=opts.pop("vrw_ugrthz"),
        gyro_bias_dph=opts.pop("gyro_bias_dph"),
        accel_bias_ug=opts.pop("accel_bias_ug"),
    )


def _align_options(opts: dict[str, Any]) -> AlignOptions:
    states = tuple(s.strip() for s in opts.pop("states").split(",") if s.strip())
    return AlignOptions(
        kf_dt_s=opts.pop("kf_dt_s"),
        coarse_method=opts.pop("coarse_method"),
        coarse_s=opts.pop("coarse_s"),
        encoder=opts.pop("encoder"),
        encoder_sigma_arcsec=opts.pop("encoder_sigma_arcsec"),
        states=states,
        passes=opts.pop("passes"),
        heading_prior_deg=opts.pop("heading_prior_deg"),
        level_prior_arcsec=opts.pop("level_prior_arcsec"),
        velocity_noise_mps=opts.pop("sigma_v_mps"),
        tune=opts.pop("tune", "spec"),
    )


def _save_plots(directory: Path, figures: dict[str, Any]) -> None:
    from rotalign.plots import save_figures

    directory.mkdir(exist_ok=True)  # its parent was checked while parsing
    save_figures(figures, directory)


def _one_line(text: str) -> str:
    return " ".join(text.split())
