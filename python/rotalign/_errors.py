"""Exceptions users see: each carries a one-line message naming the source and field.

``InputError`` comes from the core (a bad parameter or malformed data found in Rust);
``ConfigError`` is a bad configuration file or option; ``LogError`` is an IMU log that fails
validation. All three are ``ValueError``s, and the CLI prints any of them as
``rotalign: error: <message>`` with exit status 2.
"""

from __future__ import annotations

from rotalign._core import InputError

__all__ = ["ConfigError", "InputError", "LogError", "RotalignError"]


class RotalignError(ValueError):
    """Base of the Python-side user errors (message: one line)."""


class ConfigError(RotalignError):
    """A configuration file or command-line option is invalid."""


class LogError(RotalignError):
    """An IMU log is malformed or physically implausible."""
