"""Gaps and windows: fill short gaps by splitting the increment that spans them; cut a window.

An integrating IMU's increment after a dropped output still covers the whole interval since
the previous sample, so a gap of m missing samples is filled by splitting the next increment
into m + 1 equal parts at equal times (the encoder angle linearly interpolated). Longer gaps
are left for ``validate_log`` to refuse.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from rotalign._errors import ConfigError
from rotalign.fmt import sig
from rotalign.io import ImuLog
from rotalign.readers.warnings import IoWarning

__all__ = ["GAP_FACTOR", "fill_gaps", "select_window"]

#: An interval above this multiple of the median is a gap (as in ``validate_log``).
GAP_FACTOR = 1.5


def fill_gaps(log: ImuLog, max_gap_samples: int) -> tuple[ImuLog, list[IoWarning]]:
    """Fill gaps of at most ``max_gap_samples`` missing samples.

    Parameters
    ----------
    log : ImuLog
        The samples (t strictly increasing where it matters; ``validate_log`` checks).
    max_gap_samples : int
        Largest number of missing samples to fill (0: none).

    Returns
    -------
    ImuLog, list of IoWarning
        The filled log and a ``gap_filled`` warning counting gaps and samples.
    """
    if max_gap_samples < 0:
        raise ConfigError(f"--max-gap-samples: expected an integer >= 0, got {max_gap_samples}")
    n = len(log)
    if max_gap_samples == 0 or n < 3 or not bool(np.isfinite(log.t).all()):
        return log, []
    dt = np.diff(log.t)
    med = float(np.median(dt))
    if not med > 0.0:
        return log, []
    missing = np.rint(dt / med).astype(np.int64) - 1
    fill = (dt > GAP_FACTOR * med) & (missing >= 1) & (missing <= max_gap_samples)
    if not fill.any():
        return log, []
    reps = np.ones(n, dtype=np.int64)
    reps[1:][fill] = missing[fill] + 1
    idx = np.repeat(np.arange(n), reps)
    # j: position inside each group; the last of a group keeps the original sample's time.
    j = np.arange(idx.size) - np.repeat(np.cumsum(reps) - reps, reps)
    back = (reps[idx] - 1 - j).astype(float)
    frac = back / reps[idx]
    t_prev = np.concatenate([[log.t[0]], log.t[:-1]])
    t = log.t[idx] - frac * (log.t[idx] - t_prev[idx])
    scale = (1.0 / reps[idx])[:, None]
    theta = None
    if log.theta is not None:
        th_prev = np.concatenate([[log.theta[0]], log.theta[:-1]])
        theta = log.theta[idx] - frac * (log.theta[idx] - th_prev[idx])
    gaps = int(fill.sum())
    samples = int(missing[fill].sum())
    first = int(np.flatnonzero(fill)[0]) + 1
    warn = IoWarning(
        "gap_filled",
        f"{log.source or 'log'}: filled {gaps} gap(s) of up to {max_gap_samples} sample(s), "
        f"{samples} sample(s) in all, by splitting the next increment (first at "
        f"{log.where(first)}, t = {sig(float(log.t[first]), 15)} s)",
        {"gaps": gaps, "samples": samples, "first_t_s": float(log.t[first])},
    )
    out = replace(
        log,
        t=t,
        dtheta=log.dtheta[idx] * scale,
        dv=log.dv[idx] * scale,
        theta=theta,
        first_line=None,
    )
    return out, [warn]


def select_window(log: ImuLog, start_s: float | None, end_s: float | None) -> ImuLog:
    """Keep the samples whose t lies in (start, end], in seconds from the log's start.

    The log's start is the beginning of its first interval, t[0] - (t[1] - t[0]).

    Parameters
    ----------
    log : ImuLog
        The samples.
    start_s, end_s : float or None
        Window bounds, s from the start (None: open).

    Returns
    -------
    ImuLog
        The window (``meta["window_s"]`` records it).
    """
    if start_s is None and end_s is None:
        return log
    if len(log) < 2:
        return log
    t0 = float(log.t[0] - (log.t[1] - log.t[0]))
    lo = -np.inf if start_s is None else start_s
    hi = np.inf if end_s is None else end_s
    if not hi > lo:
        raise ConfigError(f"--end-s: expected a time after --start-s ({lo:g} s), got {hi:g} s")
    rel = log.t - t0
    sel = np.flatnonzero((rel > lo) & (rel <= hi))
    if sel.size < 2:
        raise ConfigError(
            f"--start-s/--end-s: the window ({lo:g}, {hi:g}] s holds {sel.size} sample(s) of "
            f"a {float(rel[-1]):.6g} s log"
        )
    a, b = int(sel[0]), int(sel[-1]) + 1
    first = None if log.first_line is None else log.first_line + a
    return replace(
        log,
        t=log.t[a:b],
        dtheta=log.dtheta[a:b],
        dv=log.dv[a:b],
        theta=None if log.theta is None else log.theta[a:b],
        meta={**log.meta, "window_s": [start_s, end_s]},
        first_line=first,
    )
