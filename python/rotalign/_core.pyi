"""Type stubs of the Rust extension (SI units throughout; see the Rust docs for details)."""

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

__version__: str

class InputError(ValueError): ...

DEG: float
ARCMIN: float
ARCSEC: float
SECONDS_PER_HOUR: float
DEG_PER_S: float
DEG_PER_S2: float
DEG_PER_HOUR: float
DEG_PER_SQRT_HOUR: float
DEG_PER_HOUR_PER_SQRT_HOUR: float
STANDARD_GRAVITY: float
MICRO_G: float
MICRO_G_PER_SQRT_HZ: float
MICRO_G_PER_SQRT_HOUR: float
PPM: float
PAPER_INERTIA_KGM2: float
PAPER_TORQUE_NM: float
OMEGA_IE: float

def normal_gravity(lat: float, height: float) -> float: ...

class Scheme:
    @staticmethod
    def builtin(
        name: str,
        rate: float | None = None,
        dwell: float | None = None,
        accel: float | None = None,
        theta_start: float | None = None,
        sense: float | None = None,
        second_azimuth: float | None = None,
        positions: int | None = None,
    ) -> Scheme: ...
    @staticmethod
    def custom(
        name: str,
        theta_start: float,
        steps: list[tuple[str, float] | tuple[str, float, float | None]],
        repeat: bool,
        rate: float,
        accel: float,
    ) -> Scheme: ...
    @property
    def name(self) -> str: ...
    @property
    def kind(self) -> str: ...
    @property
    def period(self) -> float | None: ...
    @property
    def lead_duration(self) -> float: ...
    @property
    def advance_per_period(self) -> float: ...
    @property
    def rate_limit(self) -> float | None: ...
    @property
    def accel_limit(self) -> float | None: ...
    def theta(self, t: ArrayLike) -> NDArray[np.float64]: ...
    def rate(self, t: ArrayLike) -> NDArray[np.float64]: ...
    def accel(self, t: ArrayLike) -> NDArray[np.float64]: ...
    def move_duration(self, angle: float) -> float | None: ...
    def pieces(self, ta: float, tb: float) -> NDArray[np.float64]: ...

def list_schemes() -> list[tuple[str, list[str], str]]: ...
def simulate(
    scheme: Scheme,
    lat: float,
    height: float,
    heading: float,
    pitch: float,
    roll: float,
    rate_hz: float,
    duration: float,
    lever_arm: list[float] | tuple[float, float, float],
    sensor: dict[str, Any],
    seed: int,
    encoder: dict[str, float] | None = None,
    axis_tilt: list[float] | tuple[float, float] = (0.0, 0.0),
    sea: dict[str, Any] | None = None,
) -> dict[str, Any]: ...
def detect_base(
    t: NDArray[np.float64],
    dtheta: NDArray[np.float64],
    dv: NDArray[np.float64],
    theta: NDArray[np.float64] | None,
    t_start: float,
) -> dict[str, Any]: ...
def parse_csv(data: bytes, source: str) -> dict[str, Any]: ...
def write_csv(
    t: NDArray[np.float64],
    dtheta: NDArray[np.float64],
    dv: NDArray[np.float64],
    theta: NDArray[np.float64] | None,
    comments: list[str],
    delimiter: str = ",",
    header: bool = True,
) -> bytes: ...

class TextParser:
    def __init__(
        self,
        source: str,
        names: list[tuple[str, int]] | None = None,
        positions: list[int | None] | None = None,
        delimiter: str | None = None,
        comment_chars: str = "#",
        preamble_rows: int = 0,
        need_t: bool = True,
    ) -> None: ...
    def feed(self, data: bytes) -> None: ...
    def finish(self) -> dict[str, Any]: ...

def analyze(
    scheme: Scheme,
    lat: float,
    height: float,
    heading: float,
    pitch: float,
    roll: float,
    sensor: dict[str, Any],
    t0: float,
    t1: float,
) -> dict[str, Any]: ...
def window_stats(scheme: Scheme, t0: float, t1: float) -> dict[str, Any]: ...
def align_arrays(
    t: NDArray[np.float64],
    dtheta: NDArray[np.float64],
    dv: NDArray[np.float64],
    theta: NDArray[np.float64] | None,
    t_start: float,
    config: dict[str, Any],
) -> dict[str, Any]: ...
def estimate_noise(
    t: NDArray[np.float64],
    dtheta: NDArray[np.float64],
    dv: NDArray[np.float64],
    t_start: float,
) -> dict[str, list[float]] | None: ...
def encoder_fit(
    t: NDArray[np.float64],
    dtheta: NDArray[np.float64],
    theta: NDArray[np.float64],
    t_start: float,
    config: dict[str, Any],
) -> dict[str, float] | None: ...
def integrity_checks(
    t: NDArray[np.float64],
    dtheta: NDArray[np.float64],
    dv: NDArray[np.float64],
    theta: NDArray[np.float64] | None,
    t_start: float,
    config: dict[str, Any],
) -> dict[str, Any]: ...
def montecarlo(
    scheme: Scheme,
    lat: float,
    height: float,
    heading: float,
    pitch: float,
    roll: float,
    rate_hz: float,
    duration: float,
    lever_arm: list[float] | tuple[float, float, float],
    sensor: dict[str, Any],
    turn_on: dict[str, Any],
    config: dict[str, Any],
    seed: int,
    first: int,
    count: int,
    threads: int | None = None,
    sea: dict[str, Any] | None = None,
    random_sea_phases: bool = False,
) -> dict[str, Any]: ...
def run_seed(base: int, index: int) -> int: ...
def allan_deviation(
    increments: NDArray[np.float64], dt: float, m_list: list[int]
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.uint64]]: ...
def log_spaced_clusters(n: int, per_decade: int) -> list[int]: ...
def noise_bound_arcsec(arw_x: float, arw_y: float, lat: float, duration: float) -> float: ...
