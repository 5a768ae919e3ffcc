"""Monte Carlo of the wide-heading formulation (issue #14, Build 5): tactical MEMS at 60 and 70 deg.

A coarse heading 1-sigma beyond the linear filter's range (20 deg) is answered by a Gaussian sum
of the fine filter over the whole circle (docs/alignment.md, "A heading beyond the linear
filter's range"); before, 70 deg was refused. 60 runs per case, the ``mems`` preset with its
biases drawn per run (``biases_as_turn_on``, as ``bench/grades_mc.py``), matched tuning, 480 s.
RMS/sigma of heading, pitch and roll against the two-sided 99 % chi-square band of the runs;
a refused run (the still IMU's data leave the heading flat) is counted, not averaged. Also the
heading sigma range. Too slow for CI; run by ``make bench``. Seed fixed and printed.
"""

from __future__ import annotations

import time

import numpy as np

from rotalign import RotalignError
from rotalign.montecarlo import biases_as_turn_on, chi_ratio_band, monte_carlo

RUNS = 60
SEED = 1405

CASES = [
    ("MEMS static 60 deg", "static", 60.0),
    ("MEMS static 70 deg", "static", 70.0),
    ("MEMS two-position 60 deg", "two-position", 60.0),
    ("MEMS two-position 70 deg", "two-position", 70.0),
]


def main() -> None:
    """Print one row per case."""
    spec, gyro_dph, accel_ug = biases_as_turn_on("mems")
    for name, scheme, lat in CASES:
        t0 = time.perf_counter()
        errs, sigs, refused = [], [], 0
        for i in range(RUNS):
            try:
                r = monte_carlo(
                    scheme,
                    runs=1,
                    seed=SEED,
                    first=i,
                    sensor=spec,
                    lat_deg=lat,
                    duration_s=480.0,
                    turn_on_gyro_dph=gyro_dph,
                    turn_on_accel_ug=accel_ug,
                )
            except RotalignError:
                refused += 1
                continue
            errs.append(r.error_arcsec[0])
            sigs.append(r.sigma_arcsec[0])
        err, sig = np.array(errs), np.array(sigs)
        ratio = np.sqrt(np.mean(err**2, axis=0)) / np.sqrt(np.mean(sig**2, axis=0))
        lo, hi = chi_ratio_band(len(err), 0.99)
        inside = "inside" if np.all((ratio >= lo) & (ratio <= hi)) else "OUTSIDE"
        s_deg = sig[:, 0] / 3600.0
        print(
            f"{name:26s} N={len(err)} seed={SEED} refused={refused}: RMS/sigma h/p/r "
            f"{ratio[0]:.2f}/{ratio[1]:.2f}/{ratio[2]:.2f} [{lo:.2f}, {hi:.2f}] {inside}; "
            f"heading RMS {np.sqrt(np.mean(err[:, 0] ** 2)) / 3600:.1f} deg, sigma "
            f"{s_deg.min():.1f}-{s_deg.max():.1f} deg  {time.perf_counter() - t0:.0f} s",
            flush=True,
        )


if __name__ == "__main__":
    main()
