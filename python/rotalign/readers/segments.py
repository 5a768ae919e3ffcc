"""Still and turning spans, and disturbance bursts, found in one-second blocks.

Turning: the mean rate about the IMU's up axis (the turntable axis) in a block exceeds
``TURN_DPS``. A disturbance burst: a block whose scatter of specific force or of horizontal
angular rate is ``BURST_FACTOR`` times the log's median block scatter and above an absolute
floor (so a noise-free simulated log has none).

A move of the turntable (or a stall, a late start) turns the horizontal axes under whatever is
fixed on the carrier: on a carrier pitched 1 deg the x/y specific force swings by g sin 1 deg
(0.17 m/s^2) over a 180 deg move. The scatters are therefore taken after turning the x/y
increments back into the carrier by the z-gyro angle; what is left moving is the carrier. With
an encoder column that follows the z gyro (same sense and scale within 10 %), a block where the
encoder stands still and the z gyro turns beyond the rate floor is the carrier turning in yaw.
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


def _unwrap(theta: np.ndarray) -> np.ndarray:
    """``np.unwrap(theta)`` bit for bit, at the cost of the few samples where it jumps."""
    d = np.diff(theta)
    j = np.flatnonzero(np.abs(d) > np.pi)
    if j.size == 0:
        return theta
    dd = d[j]
    dd_mod = np.mod(dd + np.pi, 2.0 * np.pi) - np.pi
    dd_mod[(dd_mod == -np.pi) & (dd > 0)] = np.pi
    correction = np.zeros_like(theta)
    correction[j + 1] = dd_mod - dd
    return theta + np.cumsum(correction)


def _carrier_yaw(
    log: ImuLog, w_z: np.ndarray, w_z_std: np.ndarray, nb: int, per: int, med: float
) -> np.ndarray | None:
    """Per block, whether the carrier turned in yaw while the table stood still.

    Blocks where the encoder moves are 0: during a move the gyro and the encoder differ by the
    encoder's timing (a 10 ms latency, a 10 Hz hold: up to 0.03 rad/s over a block), which is
    no motion of the carrier. None without an encoder column, or with one that does not follow
    the z gyro over the log (another sense, unit or scale: the integrity checks name that; the
    reader must not call every turn a disturbance for it).
    """
    if log.theta is None or len(log.theta) != len(log):
        return None
    theta = _unwrap(np.asarray(log.theta, dtype=float))
    psi = np.cumsum(log.dtheta[:, 2])
    turned = float(np.ptp(psi))
    span_gyro, span_enc = float(psi[-1] - psi[0]), float(theta[-1] - theta[0])
    # 10 %: well beyond the Earth's share of the z gyro (1.4 deg in 480 s at 45 deg against a
    # 180 deg move), well below a reversed (200 %), degree (5600 %) or counts encoder.
    if turned >= np.radians(10.0) and abs(span_enc - span_gyro) > 0.1 * turned:
        return None
    # The block's encoder increment over the same instants as the gyro's (sample ends).
    idx = np.arange(nb + 1) * per - 1
    idx[0] = 0
    enc_rate = np.diff(theta[idx]) / (per * med)
    # Still: the encoder moved less than a tenth of the rate floor over the block (4" in 1 s);
    # a block holding the tail of a move is left out, its hold or latency error is no yaw.
    still = np.abs(enc_rate) < 0.1 * _W_FLOOR
    if not still.any():
        return None
    yaw = w_z - enc_rate
    # Less the Earth's share and the z-gyro bias (the still blocks' median); beyond the floor
    # and the z gyro's own noise over a block (a MEMS's 0.15 deg/sqrt(h) is 4e-5 rad/s in 1 s:
    # the still blocks' within-block scatter over sqrt(samples)).
    noise = float(np.median(w_z_std[still])) / np.sqrt(per)
    off = np.abs(yaw - float(np.median(yaw[still])))
    return still & (off > _W_FLOOR + BURST_FACTOR * noise)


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

    def blocks(x: np.ndarray) -> np.ndarray:
        return x[:m].reshape(nb, per, *x.shape[1:])

    def block_dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
        # Sum over each block of a * b, on views (no per-sample temporaries).
        return np.einsum("bp,bp->b", blocks(a), blocks(b))

    # The z-gyro angle at each interval's middle turns x/y back into the carrier. A turn keeps
    # x^2 + y^2, so the summed x/y scatter after it needs only the turned block sums.
    psi = np.cumsum(log.dtheta[:, 2]) - 0.5 * log.dtheta[:, 2]
    c, sn = np.cos(psi), np.sin(psi)

    def scatter(x: np.ndarray, with_z: bool) -> np.ndarray:
        """Root of the summed variances of the block rates, x/y turned back (and z)."""
        bx, by = x[:, 0], x[:, 1]
        sx = block_dot(c, bx) - block_dot(sn, by)
        sy = block_dot(sn, bx) + block_dot(c, by)
        sq = block_dot(bx, bx) + block_dot(by, by)
        var = sq / (per * med * med) - (sx * sx + sy * sy) / (per * med) ** 2
        if with_z:
            var += z_var(x)
        return np.sqrt(np.maximum(var, 0.0))

    def z_var(x: np.ndarray) -> np.ndarray:
        mean = blocks(x[:, 2]).sum(axis=1) / (per * med)
        return block_dot(x[:, 2], x[:, 2]) / (per * med * med) - mean * mean

    w_z = blocks(log.dtheta[:, 2]).sum(axis=1) / (per * med)
    w_z_std = np.sqrt(np.maximum(z_var(log.dtheta), 0.0))
    w_sc = scatter(log.dtheta, with_z=False)
    f_sc = scatter(log.dv, with_z=True)
    starts = log.t[:m:per] - dt[:m:per] - t0
    ends = starts + h.sum(axis=1)
    turning = np.abs(w_z) > np.radians(TURN_DPS)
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
    burst = (f_sc > max(BURST_FACTOR * float(np.median(f_sc)), _F_FLOOR)) | (
        w_sc > max(BURST_FACTOR * float(np.median(w_sc)), _W_FLOOR)
    )
    yaw = _carrier_yaw(log, w_z, w_z_std, nb, per, med)
    if yaw is not None:
        burst |= yaw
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
