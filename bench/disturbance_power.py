"""Power of the zero-velocity monitor (issue #14, Build 4): the smallest disturbance it catches.

A clean log of each grade (the presets ``mems``, ``paper``, ``rlg``, matched tuning, 480 s,
45 deg, 100 Hz, carrier pitched 0.7 deg and rolled -0.4 deg) gets one disturbance of the base at
t = 200 s: a translation of the rotation-axis point with velocity u(t) (zero before and after,
so the base ends where the shape says), added to the accelerometer increments as
u(t_k) - u(t_(k-1)) along the IMU's z axis (the rotation axis: a fixed direction of the carrier
on every scheme, so the injection is exact while the table turns) or x (on the static scheme
only, where the IMU frame is fixed). Shapes (``SHAPES``):

* ``bump``: a sin^2 velocity pulse of 0.5 s (someone steps on the deck), peak v;
* ``slam``: a 13 Hz ringing decaying in 0.2 s, v exp(-t/0.2 s) sin(2 pi 13 Hz t), cut at 1 s
  (a door slams; 13 Hz, as 15 Hz would be sampled at its zeros by the 0.1 s step; a pulse
  shorter than the 0.1 s filter step between two updates leaves no velocity and no tilt, so
  it is harmless and no velocity monitor can see it);
* ``walk``: v sin(2 pi 2 Hz t) for 10 s (a person walking).

For each shape and peak velocity: the share of runs whose fine filter reports
``disturbance`` or ``innovation_velocity`` within 10 s of it, and the heading's RMS error over
its sigma. The detection threshold is the smallest v caught in at least 9 of 10 runs.

Run: ``.venv/bin/python bench/disturbance_power.py [--runs 10] [--seed 1400] [--grades paper]``.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import time
from collections.abc import Callable

import numpy as np

from rotalign.align import align
from rotalign.io import ImuLog
from rotalign.sim import simulate

LAT = 45.0
T0_S = 200.0
MONITOR_CODES = frozenset({"disturbance", "innovation_velocity"})
#: Peak velocities tried, m/s (from 10 um/s to 50 mm/s).
AMPLITUDES_MPS = (1e-5, 2e-5, 5e-5, 1e-4, 2e-4, 5e-4, 1e-3, 2e-3, 5e-3, 1e-2, 2e-2, 5e-2)


def _pulse(duration_s: float) -> Callable[[np.ndarray], np.ndarray]:
    def u(tau: np.ndarray) -> np.ndarray:
        inside = (tau > 0.0) & (tau < duration_s)
        return np.where(inside, np.sin(np.pi * tau / duration_s) ** 2, 0.0)

    return u


def _ring(tau: np.ndarray) -> np.ndarray:
    inside = (tau > 0.0) & (tau < 1.0)
    return np.where(
        inside, np.exp(-np.clip(tau, 0.0, 1.0) / 0.2) * np.sin(2.0 * np.pi * 13.0 * tau), 0.0
    )


def _walk(tau: np.ndarray) -> np.ndarray:
    inside = (tau > 0.0) & (tau < 10.0)
    return np.where(inside, np.sin(2.0 * np.pi * 2.0 * tau), 0.0)


#: Unit velocity shapes u(tau) (peak 1), tau = t - T0_S in s, and their length, s.
SHAPES: dict[str, tuple[Callable[[np.ndarray], np.ndarray], float]] = {
    "bump": (_pulse(0.5), 0.5),
    "slam": (_ring, 1.0),
    "walk": (_walk, 10.0),
}


def disturbed(log: ImuLog, shape: str, peak_mps: float, axis: int = 2) -> ImuLog:
    """Return ``log`` with the base moved by ``peak_mps`` times the shape from ``T0_S``.

    Parameters
    ----------
    log : ImuLog
        A still-carrier log.
    shape : str
        A key of ``SHAPES``.
    peak_mps : float
        Peak velocity of the disturbance, m/s.
    axis : int
        IMU axis of the translation (2: the rotation axis, exact on every scheme; 0 or 1 only
        on a log whose IMU does not turn).

    Returns
    -------
    ImuLog
        A copy whose accelerometer increments carry the disturbance's velocity change.
    """
    u, _ = SHAPES[shape]
    t = np.asarray(log.t, dtype=float)
    t_prev = np.concatenate(([t[0] - (t[1] - t[0])], t[:-1]))
    dv = np.array(log.dv, dtype=float, copy=True)
    dv[:, axis] += peak_mps * (u(t - T0_S) - u(t_prev - T0_S))
    return dataclasses.replace(log, dv=dv)


def caught(codes_intervals: list[tuple[str, list[tuple[float, float]]]], length_s: float) -> bool:
    """Whether a monitor finding's interval lies within 10 s of the disturbance."""
    lo, hi = T0_S - 10.0, T0_S + length_s + 10.0
    for code, intervals in codes_intervals:
        if code in MONITOR_CODES and any(a <= hi and b >= lo for a, b in intervals):
            return True
    return False


def trial(
    grade: str, scheme: str, shape: str, peak: float, seed: int, axis: int
) -> tuple[bool, float]:
    """One disturbed log aligned: (caught, heading error over sigma)."""
    log = simulate(
        scheme,
        lat_deg=LAT,
        duration_s=480.0,
        sensor=grade,
        seed=seed,
        heading_deg=(97.0 * seed) % 360.0,
        pitch_deg=0.7,
        roll_deg=-0.4,
    )
    if peak > 0.0:
        log = disturbed(log, shape, peak, axis)
    r = align(log, lat_deg=LAT, height_m=50.0, tuning=grade)
    err = r.imu.heading_deg - log.meta["truth"]["imu_end"]["heading_deg"]
    z = ((err + 180.0) % 360.0 - 180.0) * 3600.0 / r.imu.heading_sigma_arcsec
    found = [(w.code, list(w.intervals)) for w in r.warnings]
    return caught(found, SHAPES[shape][1]), z


def main() -> None:
    """Print, per grade and shape, the share caught at each peak and the threshold."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=10)
    ap.add_argument("--seed", type=int, default=1400)
    ap.add_argument("--grades", default="mems,paper,rlg")
    ap.add_argument("--shapes", default=",".join(SHAPES))
    ap.add_argument("--scheme", default="improved")
    ap.add_argument("--axis", type=int, default=2, help="IMU axis (0/1 only with static)")
    args = ap.parse_args()
    t_start = time.perf_counter()
    print(
        f"seed base {args.seed}, {args.runs} runs per row, {args.scheme}, axis {args.axis}, "
        f"480 s, {LAT:g} deg, 100 Hz"
    )
    for grade in args.grades.split(","):
        for shape in args.shapes.split(","):
            threshold = math.nan
            clean = [
                trial(grade, args.scheme, shape, 0.0, args.seed + k, args.axis)
                for k in range(args.runs)
            ]
            false = sum(c for c, _ in clean)
            print(f"{grade} {shape}: clean runs flagged {false}/{args.runs}")
            streak = 0
            for peak in AMPLITUDES_MPS:
                rows = [
                    trial(grade, args.scheme, shape, peak, args.seed + k, args.axis)
                    for k in range(args.runs)
                ]
                n = sum(c for c, _ in rows)
                rms = math.sqrt(sum(z * z for _, z in rows) / len(rows))
                print(
                    f"  peak {peak * 1e3:7.3f} mm/s: caught {n:2d}/{args.runs}"
                    f"  heading rms/sigma {rms:.2f}"
                )
                if n >= 0.9 * args.runs:
                    threshold = peak if math.isnan(threshold) else threshold
                    streak += 1
                    if streak >= 2:
                        break
                else:
                    threshold, streak = math.nan, 0
            print(f"  threshold {grade} {shape}: {threshold * 1e3:.3g} mm/s")
    print(f"wall {time.perf_counter() - t_start:.0f} s")


if __name__ == "__main__":
    main()
