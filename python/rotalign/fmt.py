"""Numbers for people: each quantity rounded to what it means, never ``-0.00``.

A heading known to 10 arcsec is not worth 12 digits, and a time of 29.990000000000002 s is the
binary float of 29.99 s. These helpers round to a fixed number of decimals (or significant
digits) and drop the sign of a value that rounds to zero.

API
---
fixed(x, decimals, signed=False)
    ``x`` with ``decimals`` decimals; ``+`` shown when ``signed``; never ``-0``.
sig(x, digits=3, signed=False)
    ``x`` with ``digits`` significant digits (``g`` style), never ``-0``.
seconds(t_s)
    A time, s, to the millisecond with trailing zeros dropped (``29.99``).
angle_deg(x_deg)
    An angle in deg to 1e-6 deg (0.0036 arcsec, below any alignment's sigma).
arcsec(x_arcsec)
    An angle in arcsec to 0.1 arcsec below 1000 arcsec, whole arcsec above.
no_negative_zero(text)
    Drop the sign of an already formatted zero.
"""

from __future__ import annotations

import math

__all__ = ["angle_deg", "arcsec", "fixed", "no_negative_zero", "seconds", "sig"]


def no_negative_zero(text: str) -> str:
    """Return a formatted number without the sign of a zero (``-0.00`` -> ``0.00``)."""
    # "-0.00", "-0", "-0e+00" all mean zero: the sign only tells how the float was rounded.
    if text.startswith("-") and not any(c in "123456789" for c in text.split("e")[0]):
        return text[1:]
    return text


def fixed(x: float, decimals: int, signed: bool = False) -> str:
    """Format ``x`` with ``decimals`` decimals, without a negative zero.

    Parameters
    ----------
    x : float
        The value (any unit).
    decimals : int
        Decimals after the point.
    signed : bool
        Show ``+`` on positive values (and none on zero).

    Returns
    -------
    str
        E.g. ``fixed(-0.0004, 2) == "0.00"``, ``fixed(1.5, 1, signed=True) == "+1.5"``.
    """
    if not math.isfinite(x):
        return str(x)
    text = no_negative_zero(f"{x:.{decimals}f}")
    if signed and not text.startswith("-") and any(c in "123456789" for c in text):
        text = "+" + text
    return text


def sig(x: float, digits: int = 3, signed: bool = False) -> str:
    """Format ``x`` with ``digits`` significant digits (``g`` style), without a negative zero.

    Parameters
    ----------
    x : float
        The value (any unit).
    digits : int
        Significant digits.
    signed : bool
        Show ``+`` on positive values.

    Returns
    -------
    str
        E.g. ``sig(0.0123456) == "0.0123"``.
    """
    if not math.isfinite(x):
        return str(x)
    text = no_negative_zero(f"{x:.{digits}g}")
    if signed and not text.startswith("-") and text != "0":
        text = "+" + text
    return text


def seconds(t_s: float) -> str:
    """Format a time in s to the millisecond, trailing zeros dropped (``29.99``, ``480``).

    Parameters
    ----------
    t_s : float
        Time, s.

    Returns
    -------
    str
        The time without unit.
    """
    text = fixed(t_s, 3)
    if "." in text:
        text = text.rstrip("0").rstrip(".")
    return text


def angle_deg(x_deg: float) -> str:
    """Format an angle in deg to 1e-6 deg (0.0036 arcsec: below any alignment's 1-sigma).

    Parameters
    ----------
    x_deg : float
        Angle, deg.

    Returns
    -------
    str
        E.g. ``"30.000012"``.
    """
    return fixed(x_deg, 6)


def arcsec(x_arcsec: float, signed: bool = False) -> str:
    """Format an angle in arcsec: 0.1 arcsec below 1000 arcsec, whole arcsec above.

    Parameters
    ----------
    x_arcsec : float
        Angle, arcsec.
    signed : bool
        Show ``+`` on positive values (errors).

    Returns
    -------
    str
        E.g. ``"12.3"``, ``"1800"``.
    """
    return fixed(x_arcsec, 1 if abs(x_arcsec) < 1000.0 else 0, signed=signed)
