"""Power of the bias-stationarity check (issue #14, Build 4): the smallest warm-up it catches.

Static RLG (the ``rlg`` preset, matched tuning, not told of the warm-up), 45 deg, 100 Hz,
carrier heading 0 (the IMU's x axis east), an unmodelled gyro warm-up delta * exp(-t/tau) on
every axis, tau 300 s. For each warm-up size and window: the share of runs that raise
``bias_not_stationary``, the heading's RMS error over its sigma (what the user would be told
without the check) and the share of runs that are beyond 3 sigma and not warned.

Run: ``.venv/bin/python bench/stationarity_power.py [--runs 20] [--seed 900]``.
"""

from __future__ import annotations

import argparse
import math
import time

from rotalign.align import align
from rotalign.config import GyroWarmup, SensorSpec, load_sensor
from rotalign.sim import simulate

LAT = 45.0
TAU_S = 300.0
DELTAS_DPH = (0.0, 0.02, 0.05, 0.1, 0.2)
WINDOWS_S = (480.0, 1800.0)


def sensor(delta_dph: float) -> SensorSpec:
    """Return the rlg preset with a gyro warm-up of ``delta_dph`` deg/h (none when 0)."""
    rlg = load_sensor("rlg")
    if delta_dph == 0.0:
        return rlg
    warm = GyroWarmup(delta_dph=(delta_dph,) * 3, tau_s=TAU_S)
    return rlg.model_copy(update={"gyro": rlg.gyro.model_copy(update={"warmup": warm})})


def main() -> None:
    """Print the power table."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=20)
    ap.add_argument("--seed", type=int, default=900)
    args = ap.parse_args()
    t0 = time.perf_counter()
    print(f"seed base {args.seed}, {args.runs} runs per row, tau {TAU_S:g} s, lat {LAT:g} deg")
    print("window_s  warmup_dph  caught  heading_rms/sigma  beyond_3sigma_unwarned")
    for window in WINDOWS_S:
        for delta in DELTAS_DPH:
            caught = silent = 0
            z2 = 0.0
            for k in range(args.runs):
                log = simulate(
                    "static",
                    lat_deg=LAT,
                    duration_s=window,
                    sensor=sensor(delta),
                    seed=args.seed + k,
                )
                r = align(log, lat_deg=LAT, height_m=50.0, tuning="rlg")
                err = r.imu.heading_deg - log.meta["truth"]["imu_end"]["heading_deg"]
                z = ((err + 180.0) % 360.0 - 180.0) * 3600.0 / r.imu.heading_sigma_arcsec
                z2 += z * z
                codes = [w.code for w in r.warnings]
                caught += "bias_not_stationary" in codes
                silent += abs(z) > 3.0 and not codes
            rms = math.sqrt(z2 / args.runs)
            print(
                f"{window:8.0f}  {delta:10.3g}  {caught:3d}/{args.runs:<3d} {rms:17.2f}"
                f"  {silent:3d}/{args.runs}"
            )
    print(f"wall {time.perf_counter() - t0:.0f} s")


if __name__ == "__main__":
    main()
