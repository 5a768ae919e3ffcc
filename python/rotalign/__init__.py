"""rotalign: initial alignment of rotation-modulated strapdown INS.

A Rust core (``rotalign._core``) with a Python face. Modules, one job each:

* ``rotalign.units`` - datasheet units and SI (the core's constants)
* ``rotalign.config`` - sensor, scheme and schedule specs (pydantic, datasheet units)
* ``rotalign.schemes`` - rotation schemes and their kinematics
* ``rotalign.sim`` - simulate a still carrier with a turning IMU
* ``rotalign.io`` - the ImuLog layout, CSV/NPZ reading and writing, validation
* ``rotalign.cli`` - the ``rotalign`` command

Conventions: n = East-North-Up; carrier and IMU frames right-front-up; the IMU turns about up
by theta, counter-clockwise positive; heading is clockwise from north; the heading error
(estimate minus truth, clockwise positive) is +phi_U.
"""

from __future__ import annotations

from rotalign import _core

__version__: str = _core.__version__

from rotalign._errors import ConfigError, InputError, LogError, RotalignError  # noqa: E402
from rotalign.config import SchemeSpec, SensorSpec, load_sensor  # noqa: E402
from rotalign.io import ImuLog, read_log, validate_log, write_log  # noqa: E402
from rotalign.schemes import Scheme, build_scheme, builtin_schemes  # noqa: E402
from rotalign.sim import simulate  # noqa: E402

__all__ = [
    "ConfigError",
    "ImuLog",
    "InputError",
    "LogError",
    "RotalignError",
    "Scheme",
    "SchemeSpec",
    "SensorSpec",
    "__version__",
    "build_scheme",
    "builtin_schemes",
    "load_sensor",
    "read_log",
    "simulate",
    "validate_log",
    "write_log",
]
