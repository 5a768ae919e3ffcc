"""What the readers tell the user: one warning type and the one function that reports them.

Codes: ``gap_filled`` (short gaps filled), ``header_defaults`` (site or attitude taken from
the file's header), ``ignored_columns`` (columns skipped), ``disturbance`` (bursts of motion
on a still carrier), ``segments`` (still and turning spans), ``dropped`` (what a target format
cannot store), ``theta_reversed`` (an axis map with a sensor axis down reverses the encoder angle).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

__all__ = ["IoWarning", "io_warnings"]


@dataclass(frozen=True)
class IoWarning:
    """A warning about the input.

    Attributes
    ----------
    code : str
        Machine-readable kind (see the module docstring).
    message : str
        One line for the user.
    values : dict
        The numbers behind the message (JSON-serialisable).
    """

    code: str
    message: str
    values: dict[str, Any] = field(default_factory=dict)


def io_warnings(warnings: list[IoWarning]) -> list[str]:
    """Return the warnings as the one-line strings the CLI prints and the result JSON keeps."""
    return [w.message for w in warnings]
