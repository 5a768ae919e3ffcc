"""The fault corpus of issue #7: logs that must never give a confident wrong answer.

Every log is made by the project's own simulator (``rotalign simulate``, run in-process, so
the log carries its command, seed and truth in the metadata). Faults the simulator models
(encoder sense, scale, units, latency, the IMU's axis tilt, the carrier's attitude, the site)
are simulator options; the mistakes a user makes after logging (a z gyro wired reversed, a
log written in forward-right-down axes, time written in ms) and a vibration burst are applied
to the written log by a small, seeded transform recorded in ``meta["corpus"]``.

Kinds of case
-------------
mistake
    Something is wrong with the log or the command. Acceptable outcomes: refused (one-line
    error, non-zero exit), or warned with one of ``codes`` (contract of issue #7), or still
    right within 5 sigma.
hard
    A legitimate but hard log. Every attitude printed must be right within 5 sigma, unless a
    warning with one of ``codes`` names why it is not (a warning may accompany any hard case).
clean
    A control. No warning at all, and right within 5 sigma.

All logs run at 100 Hz, seeds fixed per case. The sensor is a navigation-grade FOG IMU the
filter models completely (``SENSOR``: the paper's gyro bias and ARW, 50 ug and 10 ug/sqrt(Hz)
accelerometers, the same file tunes the filter), so that each case differs from the clean
controls by its one fault; one hard case adds the paper's full error set (scale factors,
asymmetries, misalignments, bias ramp), tuned with ``--sensor paper`` as a user would.

API
---
CASES : tuple of Case
    The corpus, in a fixed order.
generate(case, directory) -> pathlib.Path
    Write the log of ``case`` into ``directory`` and return its path.
"""

from __future__ import annotations

import contextlib
import io
import math
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Literal

import numpy as np

from rotalign.cli import main
from rotalign.io import ImuLog, write_log
from rotalign.readers import read_log

Kind = Literal["mistake", "hard", "clean"]
Transform = Callable[[ImuLog, np.random.Generator], ImuLog]

RATE_HZ = 100.0
SENSOR = """# corpus IMU: navigation-grade FOG; constant biases (the 1-sigma priors) and noise
[gyro]
bias_dph = 0.02
arw_dpsh = 0.001
[accel]
bias_ug = 50.0
vrw_ug_per_sqrt_hz = 10.0
"""
LAT_DEG = 39.9
# The improved scheme's period is 45.26 s; 4 periods + the first move and dwell (11.3 s) end
# the log at theta = 180 deg, where an encoder scale error shows most in the carrier heading.
DURATION_S = 192.4
# Encoder scale and latency errors are small: 10 periods + 11.3 s (again theta = 180 deg at
# the end) give a heading sigma of ~55", so the carrier's 0.001 x 180 deg = 648" is not lost in it.
LONG_S = 463.9


def _flip_gyro_z(log: ImuLog, rng: np.random.Generator) -> ImuLog:
    """The z gyro's sign reversed (wired or configured the other way)."""
    dth = log.dtheta.copy()
    dth[:, 2] *= -1.0
    return replace(log, dtheta=dth)


def _as_frd(log: ImuLog, rng: np.random.Generator) -> ImuLog:
    """The same motion written in forward-right-down axes (x front, y right, z down)."""

    def frd(a: np.ndarray) -> np.ndarray:
        return np.column_stack([a[:, 1], a[:, 0], -a[:, 2]])

    return replace(log, dtheta=frd(log.dtheta), dv=frd(log.dv))


def _flip_accel_xy(log: ImuLog, rng: np.random.Generator) -> ImuLog:
    """The accelerometers' x and y negated against the gyros' (a triad turned 180 deg in z)."""
    dv = log.dv.copy()
    dv[:, :2] *= -1.0
    return replace(log, dv=dv)


def _time_in_ms(log: ImuLog, rng: np.random.Generator) -> ImuLog:
    """The time column written in milliseconds."""
    return replace(log, t=log.t * 1000.0)


# Vibration burst: 2 s of white noise on the increments in the middle of the log,
# 0.5 m/s^2 and 1 mrad/s rms (a truck passing a parked vehicle, a door slammed on a table).
BURST_S = 2.0
BURST_ACCEL_MPS2 = 0.5
BURST_GYRO_RADPS = 1e-3


def _burst(log: ImuLog, rng: np.random.Generator) -> ImuLog:
    """Add a 2 s burst of large white noise to the increments, centred on the log."""
    t0 = 0.5 * (log.t[0] + log.t[-1]) - 0.5 * BURST_S
    sel = (log.t > t0) & (log.t <= t0 + BURST_S)
    n = int(np.count_nonzero(sel))
    h = 1.0 / RATE_HZ
    dv, dth = log.dv.copy(), log.dtheta.copy()
    dv[sel] += rng.standard_normal((n, 3)) * BURST_ACCEL_MPS2 * h
    dth[sel] += rng.standard_normal((n, 3)) * BURST_GYRO_RADPS * h
    meta = {**log.meta, "burst_s": [float(t0), float(t0 + BURST_S)]}
    return replace(log, dv=dv, dtheta=dth, meta=meta)


@dataclass(frozen=True)
class Case:
    """One corpus log and what the aligner must do with it.

    Attributes
    ----------
    name : str
        File stem and test id.
    kind : {"mistake", "hard", "clean"}
        See the module notes.
    what : str
        One line: the fault or the situation.
    simulate : tuple of str
        Options of ``rotalign simulate`` beyond the corpus defaults.
    align : tuple of str
        Options of ``rotalign align`` (the user's command; ``--lat-deg`` defaults to the site).
    codes : frozenset of str
        Warning codes (issue #7 contract) that name this case's cause.
    transform : callable, optional
        Applied to the written log (seeded by ``seed``), for faults made after logging.
    seed : int
        Seed of the simulation and of the transform.
    lat_deg : float
        The site's true latitude, deg.
    duration_s : float
        Log length, s.
    sensor : str
        ``"corpus"`` (the ``SENSOR`` file) or a built-in sensor name; simulates and tunes.
    """

    name: str
    kind: Kind
    what: str
    simulate: tuple[str, ...] = ()
    align: tuple[str, ...] = ()
    codes: frozenset[str] = field(default_factory=frozenset)
    transform: Transform | None = None
    seed: int = 0
    lat_deg: float = LAT_DEG
    duration_s: float = DURATION_S
    sensor: str = "corpus"

    def sensor_arg(self, directory: Path) -> str:
        """Return the ``--sensor`` value, writing the corpus sensor file when it is used."""
        if self.sensor != "corpus":
            return self.sensor
        path = directory / "corpus_sensor.toml"
        if not path.exists():
            path.write_text(SENSOR)
        return str(path)

    def align_args(self, log: Path, json_out: Path) -> list[str]:
        """Return the ``rotalign align`` command line for this case's log."""
        lat = ("--lat-deg", f"{self.lat_deg:g}") if "--lat-deg" not in self.align else ()
        sensor = self.sensor_arg(log.parent)
        return ["align", str(log), *lat, "--sensor", sensor, *self.align, "--json", str(json_out)]


def _codes(*names: str) -> frozenset[str]:
    return frozenset(names)


CASES: tuple[Case, ...] = (
    # --- the mistakes -------------------------------------------------------------------
    Case(
        "encoder_reversed",
        "mistake",
        "encoder counts clockwise (sense reversed)",
        simulate=("--encoder-sign", "-1"),
        codes=_codes("encoder_sense"),
        seed=101,
    ),
    Case(
        "encoder_degrees",
        "mistake",
        "encoder column logged in degrees",
        simulate=("--encoder-scale", repr(180.0 / math.pi)),
        codes=_codes("encoder_units"),
        seed=102,
    ),
    Case(
        "encoder_scale_1001",
        "mistake",
        "encoder scale factor 1.001",
        simulate=("--encoder-scale", "1.001"),
        codes=_codes("encoder_scale"),
        seed=103,
        duration_s=LONG_S,
    ),
    Case(
        "encoder_one_sample_late",
        "mistake",
        "encoder angle one sample (10 ms) late",
        simulate=("--encoder-latency-s", "0.01"),
        codes=_codes("encoder_latency"),
        seed=104,
        duration_s=LONG_S,
    ),
    Case(
        "gyro_z_flipped",
        "mistake",
        "z gyro sign reversed",
        # The gyro-integrated z angle runs against the encoder, and the Earth-rate latitude
        # changes sign: both codes name the flipped gyro (contract).
        codes=_codes("encoder_sense", "latitude_mismatch"),
        transform=_flip_gyro_z,
        seed=105,
    ),
    Case(
        "frd_read_as_rfu",
        "mistake",
        "a forward-right-down log aligned as right-front-up",
        codes=_codes("axis_not_up"),
        transform=_as_frd,
        seed=106,
    ),
    Case(
        "latitude_sign_wrong",
        "mistake",
        "site at 39.9 N aligned with --lat-deg -39.9",
        align=("--lat-deg", "-39.9"),
        codes=_codes("latitude_mismatch"),
        seed=107,
    ),
    Case(
        "latitude_10deg_off",
        "mistake",
        "site at 39.9 N aligned with --lat-deg 29.9",
        align=("--lat-deg", "29.9"),
        codes=_codes("latitude_mismatch"),
        seed=108,
    ),
    Case(
        "accel_xy_flipped",
        "mistake",
        "accelerometer x, y negated against the gyros, carrier pitched 0.8 deg",
        # Theory: on a carrier tilted along the Earth rate's horizontal part the flip moves
        # omega.u by 2 Omega cos L sin(tilt); the heading would be 180 deg off.
        simulate=("--pitch-deg", "0.8", "--heading-deg", "0"),
        codes=_codes("imu_axes_mismatch"),
        transform=_flip_accel_xy,
        seed=110,
        duration_s=LONG_S,
    ),
    Case(
        "time_in_ms",
        "mistake",
        "time column in milliseconds",
        codes=_codes("time_base"),
        transform=_time_in_ms,
        seed=109,
    ),
    # --- the legitimate hard cases --------------------------------------------------------
    Case(
        "lat_88n",
        "hard",
        "88 deg N: the Earth rate's horizontal part is 3.5 % of mid-latitude",
        lat_deg=88.0,
        duration_s=480.0,
        seed=201,
    ),
    Case("log_20s", "hard", "a 20 s log", duration_s=20.0, seed=202),
    Case("odd_samples", "hard", "an odd sample count (12037)", duration_s=120.37, seed=203),
    Case(
        "vibration_burst",
        "hard",
        "a 2 s vibration burst in the middle (0.5 m/s^2, 1 mrad/s rms white)",
        transform=_burst,
        seed=204,
    ),
    Case(
        "tilted_carrier_steep",
        "hard",
        "carrier heading 123 deg, pitch 15 deg, roll -10 deg",
        simulate=("--heading-deg", "123", "--pitch-deg", "15", "--roll-deg", "-10"),
        seed=205,
    ),
    Case(
        "tilted_imu_axis",
        "hard",
        'IMU tilted 60" / -40" on its rotation axis',
        simulate=("--axis-tilt-x-arcsec", "60", "--axis-tilt-y-arcsec", "-40"),
        # Theory: the IMU solution stays right; the carrier attitude through Rz(theta) is
        # biased by the tilt (72"), which the heading-constancy measurement cannot see (second
        # order in the tilt): the x/y gyros' share of the turning rate names it.
        codes=_codes("axis_tilt", "innovation_encoder"),
        seed=206,
    ),
    Case(
        "paper_error_set",
        "hard",
        "the paper's full sensor error set (scale factors, asymmetries, 10\" misalignments, ramp)",
        sensor="paper",
        seed=207,
    ),
    # --- the clean controls ---------------------------------------------------------------
    Case("clean_improved", "clean", "improved scheme (c)", seed=301),
    Case(
        "clean_two_position",
        "clean",
        "two-position, move in the middle",
        simulate=("--scheme", "two-position"),
        seed=302,
    ),
    Case(
        "clean_continuous",
        "clean",
        "continuous rotation",
        simulate=("--scheme", "continuous"),
        seed=303,
    ),
    Case("clean_static", "clean", "static IMU", simulate=("--scheme", "static"), seed=304),
    Case(
        "clean_tilted_carrier",
        "clean",
        "carrier heading 250 deg, pitch 2 deg, roll -1.5 deg",
        simulate=("--heading-deg", "250", "--pitch-deg", "2", "--roll-deg", "-1.5"),
        seed=305,
    ),
    Case(
        "clean_35s",
        "clean",
        "35 deg S",
        lat_deg=-35.0,
        seed=306,
    ),
)


def generate(case: Case, directory: Path) -> Path:
    """Simulate ``case`` into ``directory`` (CSV) and return the log's path.

    Parameters
    ----------
    case : Case
        The corpus case.
    directory : pathlib.Path
        Where to write ``<name>.csv``.

    Returns
    -------
    pathlib.Path
        The log.
    """
    path = directory / f"{case.name}.csv"
    args = [
        "simulate",
        "--lat-deg",
        f"{case.lat_deg:g}",
        "--duration-s",
        f"{case.duration_s:g}",
        "--imu-rate-hz",
        f"{RATE_HZ:g}",
        "--sensor",
        case.sensor_arg(directory),
        "--seed",
        str(case.seed),
        *case.simulate,
        "--out",
        str(path),
    ]
    with contextlib.redirect_stdout(io.StringIO()):
        rc = main(args)
    if rc != 0:
        raise RuntimeError(f"corpus {case.name}: rotalign simulate failed ({rc}): {args}")
    if case.transform is not None:
        log = read_log(path)
        out = case.transform(log, np.random.default_rng(case.seed))
        corpus = {"case": case.name, "transform": case.what, "transform_seed": case.seed}
        write_log(path, replace(out, meta={**out.meta, "corpus": corpus}))
    return path
