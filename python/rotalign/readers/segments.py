"""Still and turning spans, and disturbance bursts, found in one-second blocks.

Turning: the mean rate about the IMU's up axis (the turntable axis) in a block exceeds
``TURN_DPS``. A disturbance burst: a block whose scatter of specific force or of horizontal
angular rate is ``BURST_FACTOR`` times the log's median block scatter and above an absolute
floor (so a noise-free simulated log has none). Spin-ups inside a move change the up-axis
rate, not the horizontal ones, so moves of the turntable are not counted as bursts.
"""

from __future__ import annotations

import numpy as np

from rotalign.io import ImuLog
from rotalign.readers.warnings import IoWarning

__all__ = ["BURST_FACTOR", "TURN_DPS", "find_segments"]

TURN_DPS = 0.5
BURST_FACTOR = 5.0
#: Floors of the block scatter: 100 micro-g-ish (1e-3 m/s^2) and 2e-4 rad/s (about 40 deg/h).
_F_FLOOR = 1e-3
_W_FLOOR = 2e-4


def _spans(flags: np.ndarray, starts: np.ndarray, ends: np.ndarray) -> list[tuple[float, float]]:
    out: list[tuple[float, float]] = []
    edges = np.flatnonzero(np.diff(np.concatenate([[0], flags.astype(np.int8), [0]])))
    for a, b in zip(edges[::2], edges[1::2], strict=True):
        out.append((float(starts[a]), float(ends[b - 1])))
    return out


def _fmt(spans: list[tuple[float, float]], most: int = 6) -> str:
    shown = ", ".join(f"{a:.0f}-{b:.0f} s" for a, b in spans[:most])
    return shown + (f", ... ({len(spans) - most} more)" if len(spans) > most else "")


def find_segments(log: ImuLog, block_s: float = 1.0) -> list[IoWarning]:
    """Report the still/turning spans and the disturbance bursts of a log.

    Parameters
    ----------
    log : ImuLog
        The samples, IMU frame (z = turntable axis).
    block_s : float
        Block length, s.

    Returns
    -------
    list of IoWarning
        ``segments`` (always, when the log spans two blocks) and ``disturbance`` (when bursts
        were found); times in s from the log's start.
    """
    n = len(log)
    arrays = (log.t, log.dtheta, log.dv)
    if n < 4 or not all(bool(np.isfinite(a).all()) for a in arrays):
        return []  # validate_log refuses such a log, naming the sample
    if not bool((np.diff(log.t) > 0.0).all()):
        return []  # and one whose t does not increase
    dt = np.diff(log.t, prepend=log.t[0] - (log.t[1] - log.t[0]))
    t0 = float(log.t[0] - dt[0])
    med = float(np.median(dt))
    per = max(int(round(block_s / med)), 2)
    nb = n // per
    if nb < 2:
        return []
    m = nb * per
    h = dt[:m].reshape(nb, per)

    # Block means and scatters in one pass over views (no per-sample temporaries): the rates
    # are the increments over the median interval (the log is regular once validated).
    def block_stats(x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        b = x[:m].reshape(nb, per, 3)
        mean = b.sum(axis=1) / (per * med)
        mean_sq = np.einsum("bpi,bpi->bi", b, b) / (per * med * med)
        return mean, np.sqrt(np.maximum(mean_sq - mean * mean, 0.0))

    w_mean, w_std = block_stats(log.dtheta)
    _, f_std = block_stats(log.dv)
    starts = log.t[:m:per] - dt[:m:per] - t0
    ends = starts + h.sum(axis=1)
    turning = np.abs(w_mean[:, 2]) > np.radians(TURN_DPS)
    src = log.source or "log"
    turns = _spans(turning, starts, ends)
    stills = _spans(~turning, starts, ends)
    t_turn = sum(b - a for a, b in turns)
    out = [
        IoWarning(
            "segments",
            f"{src}: {len(stills)} still span(s) and {len(turns)} turning span(s) "
            f"({t_turn:.0f} s of {float(ends[-1]):.0f} s turning)",
            {"still_s": stills, "turning_s": turns},
        )
    ]
    f_sc = np.linalg.norm(f_std, axis=1)
    w_sc = np.linalg.norm(w_std[:, :2], axis=1)
    burst = (f_sc > max(BURST_FACTOR * float(np.median(f_sc)), _F_FLOOR)) | (
        w_sc > max(BURST_FACTOR * float(np.median(w_sc)), _W_FLOOR)
    )
    if burst.any():
        bursts = _spans(burst, starts, ends)
        total = sum(b - a for a, b in bursts)
        out.append(
            IoWarning(
                "disturbance",
                f"{src}: {len(bursts)} disturbance burst(s) on the carrier, {total:.0f} s in "
                f"all: {_fmt(bursts)}",
                {"bursts_s": bursts},
            )
        )
    return out
