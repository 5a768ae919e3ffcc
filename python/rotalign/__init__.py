"""rotalign: initial alignment of rotation-modulated strapdown INS.

A Rust core (``rotalign._core``) with a Python face. Modules, one job each:

* ``rotalign.units`` - datasheet units and SI (the core's constants)
* ``rotalign.config`` - sensor, scheme and schedule specs (pydantic, datasheet units)
* ``rotalign.sensor_values`` - a sensor file's values read without pydantic (the align path;
  config validates what is not plainly valid), TOML/JSON tables, the triads in SI
* ``rotalign.schemes`` - rotation schemes and their kinematics
* ``rotalign.sim`` - simulate a still carrier with a turning IMU
* ``rotalign.io`` - the ImuLog layout, CSV/NPZ reading and writing, validation
* ``rotalign.readers`` - every log format in and out (KF-GINS, PSINS, HDF5, user CSVs), axes,
  gaps, windows, segments
* ``rotalign.analysis`` - modulation analysis of a scheme (tables, JSON)
* ``rotalign.align`` - coarse and fine alignment of a log (Tuning, AlignOptions, AlignResult);
  the module is callable: ``rotalign.align(log, lat_deg=...)``
* ``rotalign.integrity`` - integrity warnings: each finding's cause and fix, in words
* ``rotalign.encoder`` - encoder corrections at the edge (sense, units, scale, latency)
* ``rotalign.montecarlo`` - seeded simulate + align studies with chi-square statistics
* ``rotalign.render`` - terminal tables of results (numbers through ``rotalign.fmt``)
* ``rotalign.plots`` - figures of an alignment and of a Monte Carlo study (PNG and SVG)
* ``rotalign.axes``, ``rotalign.truth`` - the user's axes and input record; errors against a
  simulated log's truth
* ``rotalign.output``, ``rotalign.messages`` - output paths (``-`` is stdout), option names
  in errors
* ``rotalign.views`` - short reprs and DataFrames of results
* ``rotalign.cli`` - the ``rotalign`` command

Conventions: n = East-North-Up; carrier and IMU frames right-front-up; the IMU turns about up
by theta, counter-clockwise positive; heading is clockwise from north; the heading error
(estimate minus truth, clockwise positive) is +phi_U.
"""

from __future__ import annotations

from rotalign import _core

__version__: str = _core.__version__

from rotalign._errors import ConfigError, InputError, LogError, RotalignError  # noqa: E402

# The rest loads on first use (PEP 562): the command line starts in a fraction of the time when
# a command needs neither pydantic (config) nor the scheme machinery.
_LAZY = {
    "SchemeSpec": "rotalign.config",
    "SensorSpec": "rotalign.config",
    "load_sensor": "rotalign.config",
    "ImuLog": "rotalign.io",
    "read_log": "rotalign.readers",
    "validate_log": "rotalign.io",
    "write_log": "rotalign.io",
    "read_input": "rotalign.readers",
    "write_output": "rotalign.readers",
    "Scheme": "rotalign.schemes",
    "build_scheme": "rotalign.schemes",
    "builtin_schemes": "rotalign.schemes",
    "simulate": "rotalign.sim",
    "EncoderErrors": "rotalign.sim",
    "monte_carlo": "rotalign.montecarlo",
}


def __getattr__(name: str) -> object:
    """Import the public names of the submodules on first access."""
    if name == "align":
        # The submodule is callable (``rotalign.align(log, ...)``); importing it binds it here.
        import importlib

        return importlib.import_module("rotalign.align")
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module 'rotalign' has no attribute {name!r}")
    import importlib

    return getattr(importlib.import_module(module), name)


__all__ = [
    "ConfigError",
    "EncoderErrors",
    "ImuLog",
    "InputError",
    "LogError",
    "RotalignError",
    "Scheme",
    "SchemeSpec",
    "SensorSpec",
    "__version__",
    "align",
    "build_scheme",
    "builtin_schemes",
    "load_sensor",
    "monte_carlo",
    "read_input",
    "read_log",
    "simulate",
    "validate_log",
    "write_log",
    "write_output",
]
