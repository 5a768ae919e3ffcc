"""The ``rotalign`` command: one function per command, shared option helpers, one error handler.

Commands
--------
schemes
    The built-in rotation schemes, one line each.
analyze
    A scheme over an alignment window: kinematics and the modulation of each sensor error.
simulate
    Write a simulated IMU log (CSV with the encoder column, or NPZ).
align
    Align a log: coarse, then the fine Kalman filter; IMU (and carrier) attitude with 1-sigma.
convert
    Convert a log between any two formats (CSV, NPZ, HDF5, KF-GINS, PSINS .imu/.mat).
montecarlo
    N seeded simulate + align runs with a progress bar; RMS against the filter's sigma.
paper
    The source paper reproduced end to end: an offline HTML report with figures and JSON.
allan
    Noise identification of a still log by Allan deviation; writes the curves, plots and a
    sensor file.

Adding a command: write ``@cli.command()`` function using the option helpers below
(``scheme_options``, ``site_options``, ``attitude_options``, ``sensor_option``, ``json_option``)
and raise ``ConfigError``/``LogError`` (or let the core raise ``InputError``) for bad input;
``main`` turns them into ``rotalign: error: <one line>`` with exit status 2.
"""

from __future__ import annotations

import json
import math
import sys
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any, TypeVar

import click
from rich.console import Console

from rotalign import __version__
from rotalign._errors import ConfigError, InputError, RotalignError
from rotalign.align import OPTIONAL_STATES, AlignOptions, Tuning
from rotalign.cli_input import input_options
from rotalign.io import write_log
from rotalign.messages import as_typed
from rotalign.output import check_directory, check_target, table_to_stderr, write_output

if TYPE_CHECKING:
    from rotalign.config import SchemeSpec

# Commands import what only they need inside their function: the command line then starts
# without pydantic (config), matplotlib or the analysis machinery unless the command uses it.

__all__ = ["cli", "main"]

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

sensor_option = click.option(
    "--sensor",
    default="ideal",
    show_default=True,
    help="Sensor errors: 'ideal', 'paper' (the paper's set), 'mems' (tactical MEMS), "
    "'rlg' (navigation RLG) or a TOML/JSON sensor file.",
)


def _checked_output(ctx: click.Context, param: click.Parameter, value: Path | None) -> Any:
    # Checked while parsing, so a bad path fails before any work and leaves nothing behind.
    check_target(value, (param.opts or [f"--{param.name}"])[0])
    return value


def _checked_log_out(ctx: click.Context, param: click.Parameter, value: Path | None) -> Any:
    # A log is a file (CSV or NPZ with metadata), never stdout.
    if value is not None and str(value) == "-":
        raise ConfigError("--out: expected a file name (a log is not written to stdout)")
    return _checked_output(ctx, param, value)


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


@click.group(context_settings={"help_option_names": ["-h", "--help"], "max_content_width": 100})
@click.version_option(__version__, prog_name="rotalign")
def cli() -> None:
    """Align rotation-modulated strapdown INS: design schemes, simulate, analyse.

    Frames: navigation East-North-Up; carrier and IMU right-front-up; the IMU turns about up by
    the encoder angle theta, counter-clockwise positive. Headings are clockwise from north.
    Every numeric option carries its unit in its name.
    """


@cli.command(
    epilog=_examples(
        "rotalign schemes",
    )
)
def schemes() -> None:
    """List the built-in rotation schemes: name, aliases, description."""
    from rotalign.schemes import builtin_schemes

    rows = builtin_schemes()
    width = max(len(s.name) for s in rows)
    awidth = max(len(", ".join(s.aliases)) for s in rows)
    for s in rows:
        click.echo(f"{s.name:<{width}}  {', '.join(s.aliases):<{awidth}}  {s.description}")


@cli.command(
    epilog=_examples(
        "rotalign analyze --scheme improved --rate-dps 18 --dwell-s 1 --duration-s 480",
    )
)
@scheme_options
@click.option(
    "--duration-s", type=FINITE, default=480.0, show_default=True, help="Alignment window, s."
)
@site_options
@attitude_options
@click.option(
    "--sensor",
    default="paper",
    show_default=True,
    help="Sensor errors: 'paper' (the paper's set), 'ideal' or a TOML/JSON sensor file.",
)
@json_option
def analyze(
    scheme: str,
    duration_s: float,
    lat_deg: float,
    height_m: float,
    heading_deg: float,
    pitch_deg: float,
    roll_deg: float,
    sensor: str,
    json_out: Path | None,
    **opts: Any,
) -> None:
    """Analyse a rotation scheme over an alignment window.

    Prints the schedule's kinematics (period in s, move and acceleration times, mean |rate|,
    travel, moves, how the window sits against period boundaries), then what the scheme does
    to each sensor error: its mean over a period and over the window, the predicted heading
    and level errors after alignment (arcsec; heading + = clockwise = +phi_U), and the
    white-noise heading bound.
    """
    from rotalign.analysis import analyze as run_analysis
    from rotalign.analysis import print_analysis

    _positive("--duration-s", duration_s)
    spec = scheme_spec(scheme, opts)
    result = run_analysis(
        spec,
        window_s=duration_s,
        lat_deg=lat_deg,
        height_m=height_m,
        heading_deg=heading_deg,
        pitch_deg=pitch_deg,
        roll_deg=roll_deg,
        sensor=sensor,
    )
    print_analysis(result, _console(stderr=table_to_stderr(json_out)))
    _write_json(json_out, result.to_dict())


# simulate's fault options and their defaults (an exact encoder, an IMU square on its axis).
_FAULT_DEFAULTS: dict[str, float] = {
    "encoder_sign": 1,
    "encoder_scale": 1.0,
    "encoder_latency_s": 0.0,
    "encoder_lsb_arcsec": 0.0,
    "encoder_offset_arcsec": 0.0,
    "axis_tilt_x_arcsec": 0.0,
    "axis_tilt_y_arcsec": 0.0,
}

fault_options = _stack(
    click.option(
        "--encoder-sign",
        type=click.Choice(["1", "-1"]),
        default="1",
        show_default=True,
        callback=lambda _c, _p, v: int(v),
        help="Encoder sense: -1 logs the angle counting the other way.",
    ),
    click.option(
        "--encoder-scale",
        type=FINITE,
        default=1.0,
        show_default=True,
        help="Encoder scale factor (1 = exact; 57.29578 logs degrees).",
    ),
    click.option(
        "--encoder-latency-s",
        type=FINITE,
        default=0.0,
        show_default=True,
        help="Encoder latency, s: the logged angle is the true angle this long before.",
    ),
    click.option(
        "--encoder-lsb-arcsec",
        type=FINITE,
        default=0.0,
        show_default=True,
        help="Encoder quantisation step, arcsec (0 = off).",
    ),
    click.option(
        "--encoder-offset-arcsec",
        type=FINITE,
        default=0.0,
        show_default=True,
        help="Encoder zero offset, arcsec.",
    ),
    click.option(
        "--axis-tilt-x-arcsec",
        type=FINITE,
        default=0.0,
        show_default=True,
        help="IMU tilt on the table about x, arcsec: C_p^b = Rz(theta) Rx(tx) Ry(ty).",
    ),
    click.option(
        "--axis-tilt-y-arcsec",
        type=FINITE,
        default=0.0,
        show_default=True,
        help="IMU tilt on the table about y, arcsec.",
    ),
)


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


def _faults(values: dict[str, Any]) -> tuple[Any, tuple[float, float]]:
    """Return simulate's ``EncoderErrors`` and axis tilt (arcsec) from the fault options."""
    from rotalign.sim import EncoderErrors

    encoder = EncoderErrors(
        sign=values["encoder_sign"],
        scale=values["encoder_scale"],
        latency_s=values["encoder_latency_s"],
        lsb_arcsec=values["encoder_lsb_arcsec"],
        offset_arcsec=values["encoder_offset_arcsec"],
    )
    return encoder, (values["axis_tilt_x_arcsec"], values["axis_tilt_y_arcsec"])


def _command_line(scheme: str, opts: dict[str, Any], fixed: dict[str, Any]) -> str:
    """Return the simulate command that reproduces a log (without --out: logs compare equal)."""
    from rotalign.config import SCHEME_OPTIONS

    parts = ["rotalign", "simulate", "--scheme", scheme]
    for k in SCHEME_OPTIONS:
        if opts.get(k) is not None:
            parts += ["--" + k.replace("_", "-"), str(opts[k])]
    for k, v in fixed.items():
        parts += ["--" + k.replace("_", "-"), str(v)]
    return " ".join(parts)


@cli.command(
    epilog=_examples(
        "rotalign simulate --scheme improved --sensor paper --duration-s 120 --out sim.csv",
        "rotalign simulate --sensor paper --duration-s 120 --sea calm --seed 2 --out calm.csv",
    )
)
@scheme_options
@log_options
@site_options
@attitude_options
@sensor_option
@click.option(
    "--seed",
    type=click.IntRange(0, 2**64 - 1),
    default=0,
    show_default=True,
    help="Seed of every random error term (recorded in the log).",
)
@click.option(
    "--out",
    "out",
    required=True,
    type=click.Path(dir_okay=False, path_type=Path),
    callback=_checked_log_out,
    help="Output log: .csv (t,dthx,dthy,dthz,dvx,dvy,dvz,theta) or .npz.",
)
@fault_options
@sea_options
def simulate(
    scheme: str,
    duration_s: float,
    imu_rate_hz: float,
    lat_deg: float,
    height_m: float,
    heading_deg: float,
    pitch_deg: float,
    roll_deg: float,
    sensor: str,
    seed: int,
    out: Path,
    sea: str | None,
    motion_lever: tuple[float, float, float],
    **opts: Any,
) -> None:
    """Simulate a still or swaying carrier whose IMU turns by a scheme, and write the log.

    The log holds increments over each interval in the IMU frame (right-front-up, rad and m/s)
    and the encoder angle theta (rad); the seed, command, versions, scheme, sensor, encoder
    errors, axis tilt and the truth at the last sample are recorded as metadata.
    """
    from rotalign.sim import simulate as simulate_log

    faults = {k: opts.pop(k) for k in _FAULT_DEFAULTS}
    encoder, tilt = _faults(faults)

    _positive("--duration-s", duration_s)
    _positive("--imu-rate-hz", imu_rate_hz)
    spec = scheme_spec(scheme, opts)
    fixed = {
        "duration_s": duration_s,
        "imu_rate_hz": imu_rate_hz,
        "lat_deg": lat_deg,
        "height_m": height_m,
        "heading_deg": heading_deg,
        "pitch_deg": pitch_deg,
        "roll_deg": roll_deg,
        "sensor": sensor,
        "seed": seed,
        **{k: v for k, v in faults.items() if v != _FAULT_DEFAULTS[k]},
    }
    if sea is not None:
        fixed["sea"] = sea
    if sea is not None or motion_lever != (0.0, 0.0, 0.0):
        fixed["lever_arm_to_motion_centre_m"] = " ".join(f"{x:g}" for x in motion_lever)
    log = simulate_log(
        spec,
        lat_deg=lat_deg,
        height_m=height_m,
        heading_deg=heading_deg,
        pitch_deg=pitch_deg,
        roll_deg=roll_deg,
        rate_hz=imu_rate_hz,
        duration_s=duration_s,
        sensor=sensor,
        seed=seed,
        encoder=encoder,
        axis_tilt_arcsec=tilt,
        sea=sea,
        lever_arm_to_motion_centre_m=motion_lever,
    )
    write_log(out, log, {"command": _command_line(scheme, opts, fixed)})
    click.echo(
        f"wrote {out}: {len(log)} samples, {duration_s:g} s at {imu_rate_hz:g} Hz, "
        f"scheme {log.meta['scheme']['name']}, sensor {sensor}, seed {seed}"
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
        default=0.001,
        show_default=True,
        help="Zero-velocity measurement 1-sigma per update, m/s (1 mm/s: turntable).",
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


@cli.command(
    epilog=_examples(
        "rotalign simulate --scheme two-position --sensor paper --duration-s 300 --out two.csv",
        "rotalign align two.csv --lat-deg 39.9 --sensor paper --json two.json",
        "rotalign align docs/examples/frd_rates.csv --imu-frame frd --gyro-units deg/s "
        "--accel-units g --lat-deg 39.9 --sensor paper",
    )
)
@click.argument("log", type=click.Path(dir_okay=False, path_type=Path))
@click.option(
    "--lat-deg", type=FINITE, help="Geodetic latitude, deg (north +) [the log's header, if any]."
)
@click.option("--height-m", type=FINITE, help="Height above WGS-84, m [the log's header, or 0].")
@click.option(
    "--sensor",
    default=None,
    help="Tune the filter from a preset (ideal, paper, mems, rlg) or a sensor file "
    "[default: navigation-grade "
    "FOG: ARW 0.001 deg/sqrt(h), VRW 10 ug/sqrt(Hz), 0.02 deg/h, 50 ug].",
)
@input_options
@filter_options
@json_option
@click.option(
    "--history",
    "history_out",
    type=click.Path(dir_okay=False, path_type=Path),
    callback=_checked_output,
    help="Write the filter history (time, attitude, 1-sigma, innovations) as CSV or NPZ "
    "('-': CSV to stdout).",
)
@click.option(
    "--theta-sign",
    type=click.Choice(["1", "-1"]),
    default="1",
    show_default=True,
    help="Sense of the encoder column: 1 counter-clockwise about up, -1 reversed.",
)
@click.option(
    "--theta-units",
    type=click.Choice(["rad", "deg"]),
    default="rad",
    show_default=True,
    help="Unit of the encoder column.",
)
@click.option(
    "--theta-scale",
    type=FINITE,
    default=1.0,
    show_default=True,
    help="Factor on the encoder angle (after its unit).",
)
@click.option(
    "--encoder-latency-s",
    default="0",
    show_default=True,
    help="Encoder latency against the gyros, s (theta is read at t + latency), or 'auto' "
    "to estimate it from the log (estimate and 1-sigma reported).",
)
@click.option(
    "--tune",
    type=click.Choice(["spec", "auto"]),
    default="spec",
    show_default=True,
    help="spec: the tuning as given (--sensor or the default); auto: its gyro and "
    "accelerometer white noise replaced by the log's own (estimated with a 1-sigma, named in "
    "the JSON's tuning).",
)
@click.option(
    "--strict",
    is_flag=True,
    help="Exit with status 3 when there is any integrity warning (the JSON is still written).",
)
@click.option(
    "--base",
    type=click.Choice(["auto", "still", "swaying"]),
    default="auto",
    show_default=True,
    help="The carrier's base: auto detects a swaying one (a moored ship) from the log.",
)
@plot_option
def align(
    log: Path,
    lat_deg: float | None,
    height_m: float | None,
    sensor: str | None,
    json_out: Path | None,
    history_out: Path | None,
    theta_sign: str,
    theta_units: str,
    theta_scale: float,
    encoder_latency_s: str,
    strict: bool,
    base: str,
    plot_dir: Path | None,
    **opts: Any,
) -> int:
    """Align LOG (any format, see --format; theta optional): IMU and carrier attitude.

    Logs in other axes, units or columns are converted first (--imu-axes, --gyro-units,
    --accel-units, --columns, --time-units); the answer is in rotalign's frames and, for other
    axes, also in the sensor's own. A PSINS header's latitude and height are the defaults.

    Coarse alignment on the first seconds (inertial frame, works while the IMU turns), then the
    fine Kalman filter over the whole log: zero velocity at the rotation axis and, when the log
    has theta, the encoder heading-constancy measurement. Headings clockwise from north; 1-sigma
    in arcsec; a heading error is +phi_U. The JSON is written only when everything succeeded.

    Integrity checks (time base, gravity, up axis, encoder sense/units/scale/latency, latitude,
    biases) print one line per warning on stderr, naming the likely cause and the option that
    fixes it; --strict then exits with status 3.
    """
    from rotalign.align import align as run_align
    from rotalign.axes import from_axis_map, result_extras
    from rotalign.cli_input import print_sensor_axes, read_from_options, sensor_axes_dict
    from rotalign.encoder import EncoderCorrection
    from rotalign.integrity import from_reader
    from rotalign.readers.defaults import site_defaults
    from rotalign.render import print_alignment

    if table_to_stderr(json_out) and table_to_stderr(history_out):
        raise ConfigError("--history: only one of --json and --history can be '-' (stdout)")
    tuning = _tuning(sensor, opts)
    options = _align_options(opts)
    correction = EncoderCorrection(
        sign=float(theta_sign),
        units=theta_units,
        scale=theta_scale,
        latency_s=_latency(encoder_latency_s),
    )
    given = (opts.get("gyro_units"), opts.get("accel_units"))
    read = read_from_options(log, opts)
    # Unset units are rotalign's increments for its own layouts, else the format's own.
    native = read.fmt in ("csv", "npz", "hdf5")
    units = {
        "gyro_units": given[0] or ("rad" if native else f"{read.fmt} native"),
        "accel_units": given[1] or ("m/s" if native else f"{read.fmt} native"),
    }
    data = read.log
    lat_deg, height_m, site_warn = site_defaults(data, lat_deg, height_m)
    result = run_align(
        data,
        lat_deg=lat_deg,
        height_m=height_m,
        tuning=tuning,
        options=options,
        encoder_correction=correction,
        base=base,
    )
    # The reader's notes join the integrity warnings, except the still/turning spans: a
    # description of every log, not a warning (they go into the JSON as "segments").
    segments = [w.values for w in read.warnings if w.code == "segments"]
    # An axis map with a sensor axis down reverses θ; say so only when the encoder's sense
    # disagrees with the z gyro, where it is the likely cause (otherwise the reversal was right).
    sense_wrong = any(w.code == "encoder_sense" for w in result.warnings)
    result.warnings.extend(
        from_reader(w.code, w.message, w.values)
        for w in read.warnings + site_warn
        if w.code != "segments" and (w.code != "theta_reversed" or sense_wrong)
    )
    axes = from_axis_map(read.axes)
    extras = result_extras(result, data, log, axes, fmt=read.fmt, **units)
    console = _console(stderr=table_to_stderr(json_out, history_out))
    print_alignment(result, console, extras.get("truth"))
    print_sensor_axes(result, read.axes, console)
    if result.base is not None:
        console.print(result.base.summary(), highlight=False)
    for w in result.warnings:
        click.echo(f"rotalign: warning: {w.code}: {_one_line(w.message)}", err=True)
    if plot_dir is not None:
        from rotalign.plots import alignment_figures
        from rotalign.truth import simulation_truth

        truth = simulation_truth(data.meta)
        _save_plots(plot_dir, alignment_figures(result, data.theta, data.t, truth))
    if history_out is not None:
        _write_history(history_out, result)
    out = {**result.to_dict(), **extras}
    sensor_axes = sensor_axes_dict(result, read.axes)
    if sensor_axes is not None:
        out["sensor_axes"] = sensor_axes
    if segments:
        out["segments"] = segments[0]
    _write_json(json_out, out)
    return 3 if strict and result.warnings else 0


def _latency(text: str) -> float | str:
    if text.strip() == "auto":
        return "auto"
    try:
        value = float(text)
    except ValueError:
        raise ConfigError(f"--encoder-latency-s: expected seconds or auto, got {text!r}") from None
    if not math.isfinite(value):
        raise ConfigError(f"--encoder-latency-s: expected a finite number, got {text!r}")
    return value


def _save_plots(directory: Path, figures: dict[str, Any]) -> None:
    from rotalign.plots import save_figures

    directory.mkdir(exist_ok=True)  # its parent was checked while parsing
    save_figures(figures, directory)


@cli.command(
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
    from rotalign.cli_input import read_from_options, report_warnings
    from rotalign.readers import write_output

    read = read_from_options(src, opts, segments=False)
    check_target(dst, "OUT")
    dropped = write_output(dst, read.log, out_format)
    report_warnings(read.warnings + dropped)
    click.echo(f"wrote {dst}: {len(read.log)} samples ({read.fmt} to {out_format or 'by name'})")


def _write_history(path: Path, result: Any) -> None:
    import io

    import numpy as np

    table = result.history.table()
    cols = result.history.COLUMNS
    if path.suffix == ".npz" and str(path) != "-":
        buf = io.BytesIO()
        np.savez(buf, **{c: table[:, i] for i, c in enumerate(cols)})
        data = buf.getvalue()
    else:
        lines = [",".join(cols)] + [",".join(repr(float(x)) for x in row) for row in table]
        data = ("\n".join(lines) + "\n").encode()
    write_output(path, data, "--history")


@cli.command(
    epilog=_examples(
        "rotalign montecarlo --sensor paper --runs 4 --duration-s 120 --json mc.json",
    )
)
@scheme_options
@log_options
@site_options
@attitude_options
@click.option(
    "--sensor",
    default="paper",
    show_default=True,
    help="Simulated sensor errors: 'paper', 'ideal' or a sensor file.",
)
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
        )
    print_montecarlo(result, _console(stderr=table_to_stderr(json_out)))
    if plot_dir is not None:
        from rotalign.plots import montecarlo_figures

        _save_plots(plot_dir, montecarlo_figures(result))
    _write_json(json_out, result.to_dict())


@cli.command()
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


@cli.command(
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


@cli.command()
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


@cli.command(
    name="schema",
    epilog=_examples(
        "rotalign schema align",
    ),
)
@click.argument("kind", type=click.Choice(["align", "montecarlo", "sweep"]))
def schema_command(kind: str) -> None:
    """Print the JSON Schema of a result: align, montecarlo or sweep (summary.json).

    Every result carries schema_version = MAJOR.MINOR and follows this schema. A minor version
    only adds fields (ignore fields you do not know); a major version may remove or change one.
    """
    from rotalign.schema import schema_text

    click.echo(schema_text(kind), nl=False)


def _one_line(text: str) -> str:
    return " ".join(text.split())


def _click_message(e: click.ClickException) -> str:
    if isinstance(e, click.MissingParameter):
        return e.format_message()
    if isinstance(e, click.BadParameter) and e.param is not None:
        raw = e.param_hint or getattr(e.param, "opts", None) or [e.param.name or ""]
        hint = raw if isinstance(raw, str) else "/".join(raw)
        return f"{hint.strip(chr(39))}: {e.message}"
    return e.format_message()


def main(argv: Sequence[str] | None = None) -> int:
    """Run the CLI; return the exit status (0 ok, 2 bad input, 1 internal error).

    Parameters
    ----------
    argv : sequence of str, optional
        Arguments (default ``sys.argv[1:]``).

    Returns
    -------
    int
        Exit status.
    """

    def error(msg: str) -> None:
        click.echo(f"rotalign: error: {_one_line(msg)}", err=True)

    args = list(sys.argv[1:] if argv is None else argv)
    if not args:
        # No command: the overview, as `--help` prints it, and a failing status.
        with click.Context(cli, info_name="rotalign") as ctx:
            click.echo(cli.get_help(ctx))
        return 2
    try:
        rv = cli.main(
            args=args,
            prog_name="rotalign",
            standalone_mode=False,
        )
        return rv if isinstance(rv, int) else 0
    except click.exceptions.Exit as e:
        return int(e.exit_code)
    except click.exceptions.Abort:
        error("aborted")
        return 2
    except click.ClickException as e:
        error(_click_message(e))
        return 2
    except (InputError, RotalignError) as e:
        error(as_typed(str(e)))
        return 2
    except OSError as e:
        error(f"{e.filename + ': ' if e.filename else ''}{e.strerror or e}")
        return 2
    except Exception as e:  # noqa: BLE001 - the last resort prints one line, not a traceback
        click.echo(
            f"rotalign: internal error: {type(e).__name__}: {_one_line(str(e))} (please "
            f"report this with the command line that caused it)",
            err=True,
        )
        return 1


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
