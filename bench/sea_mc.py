"""Alignment on a moored ship (issue #15's must-show table), 60 runs per sea state and aid.

Paper FOG, improved scheme, 480 s, 39.9 deg N, the IMU's axis point 0.5/2/3 m from the ship's
centre of rotation; calm, moderate, rough and a 2 deg swing at anchor, the encoder aid asked
for (``heading``; at anchor the default turns it off, see ``rotalign.base.fit_to_base``) and
off. Every run draws the sea's phases from its seed (``sea_phases="random"``: the sea as the
random process the filter's sigma describes; one fixed realisation would repeat one sway error
in every run). The options are the defaults ``align`` takes for a log it detects as swaying.

A second table checks the coarse stage's sigma at sea: the paper sensor's gyro cross-couplings
are one fixed set (all +10 arcsec), a constant of the instrument that repeats in every run, so
RMS/sigma over those runs does not test the sigma the coarse stage gives for them. There every
run draws its six couplings from the tuning's prior (N(0, 10 arcsec), seeded), one run per
draw.

Judged: heading RMS against the still-base white-noise bound N/(Omega cos L sqrt T) (1.5x in
calm, 2.5x in moderate sea), RMS/sigma of heading, pitch and roll at the last sample against
the two-sided 99 % chi-square band of 60 runs, the time the run-mean heading sigma first
reaches 60 arcsec, and the coarse stage's RMS/sigma (its attitude at the log's start against
its own sigma, same band). Too slow for CI (8 x 60 runs with a fresh truth each); run by
``make bench``. Seed fixed and printed.
"""

from __future__ import annotations

import time

import numpy as np

from rotalign.align import AlignOptions
from rotalign.montecarlo import McResult, chi_ratio_band, monte_carlo, with_drawn_couplings

RUNS = 60
SEED = 15
ARM_M = (0.5, 2.0, 3.0)
#: Allowed heading RMS over the still-base bound per sea state (the issue's acceptance).
LIMITS = {"calm": 1.5, "moderate": 2.5}


def time_to(sigma: np.ndarray, t: np.ndarray, level: float) -> float:
    """Return the first time (s) the run-mean heading sigma is at or below ``level`` arcsec."""
    mean = np.sqrt(np.mean(sigma[:, :, 0] ** 2, axis=0))
    below = np.nonzero(mean <= level)[0]
    return float(t[below[0]]) if below.size else float("nan")


#: The gyro cross-couplings' prior 1-sigma the paper tuning gives, arcsec.
COUPLING_SIGMA_ARCSEC = 10.0


def coarse_table(runs: int) -> None:
    """Print the coarse stage's RMS/sigma per sea state with the couplings drawn per run."""
    lo, hi = chi_ratio_band(runs, 0.99)
    print(f"coarse at sea, couplings drawn: N={runs}, seed={SEED}, band [{lo:.2f}, {hi:.2f}]")
    for sea in ("calm", "moderate", "rough", "anchor"):
        rng = np.random.default_rng(SEED)
        err, sig = [], []
        for i in range(runs):
            r = monte_carlo(
                "improved",
                runs=1,
                first=i,
                seed=SEED,
                sensor=with_drawn_couplings("paper", COUPLING_SIGMA_ARCSEC, rng),
                tuning="paper",
                sea=sea,
                lever_arm_to_motion_centre_m=ARM_M,
                options=AlignOptions(encoder="off"),
                sea_phases="random",
            )
            err.append(r.coarse_error_arcsec[0])
            sig.append(r.coarse_sigma_arcsec[0])
        rms = np.sqrt(np.mean(np.square(err), axis=0))
        ratio = rms / np.sqrt(np.mean(np.square(sig), axis=0))
        band = "inside" if np.all((ratio >= lo) & (ratio <= hi)) else "OUTSIDE"
        print(
            f'{sea:9s} coarse RMS h/p/r {rms[0]:6.0f}" {rms[1]:4.1f}" {rms[2]:4.1f}"  '
            f"RMS/sigma {ratio[0]:.2f}/{ratio[1]:.2f}/{ratio[2]:.2f} {band}"
        )


def sea_runs(sea: str, aid: str, runs: int, duration_s: float = 480.0) -> McResult:
    """Return ``runs`` alignments at sea (the paper FOG, improved, the sea's phases per run)."""
    return monte_carlo(
        "improved",
        runs=runs,
        seed=SEED,
        duration_s=duration_s,
        sea=sea,
        lever_arm_to_motion_centre_m=ARM_M,
        options=AlignOptions(encoder=aid),
        sea_phases="random",
    )


def time_to_table(runs: int, duration_s: float, level: float = 60.0) -> None:
    """Print how long each sea state needs for a heading sigma of ``level`` arcsec.

    Issue #15's last column: runs of ``duration_s``, the time the run-mean sigma first reaches
    ``level`` and the heading RMS over the runs then (a forward filter's state at t is what a
    log ending at t gives, so one long run answers every shorter window).
    """
    print(f'time to {level:g}": N={runs} per row, {duration_s:g} s logs, seed={SEED}')
    for sea in ("calm", "moderate", "rough", "anchor"):
        for aid in ("heading", "off"):
            t0 = time.time()
            r = sea_runs(sea, aid, runs, duration_s)
            t = r.history_t_s
            t_level = time_to(r.history_sigma_arcsec, t, level)
            rms = np.sqrt(np.mean(r.history_error_arcsec[:, :, 0] ** 2, axis=0))
            at = "" if np.isnan(t_level) else f'RMS then {rms[np.searchsorted(t, t_level)]:5.1f}" '
            sig_end = np.sqrt(np.mean(r.sigma_arcsec[:, 0] ** 2))
            print(
                f'{sea:9s} aid {aid:7s} sigma <= {level:g}" at {t_level:5.0f} s {at}'
                f'(at {t[-1]:.0f} s: RMS {rms[-1]:5.1f}", sigma {sig_end:5.1f}")  '
                f"{time.time() - t0:.0f} s",
                flush=True,
            )


def main(runs: int = RUNS) -> None:
    """Print the table: sea x aid -> heading RMS, sigma, RMS/bound, time to 60", RMS/sigma."""
    lo, hi = chi_ratio_band(runs, 0.99)
    print(f"sea_mc: N={runs} per row, seed={SEED}, 99 % band [{lo:.2f}, {hi:.2f}]")
    for sea in ("calm", "moderate", "rough", "anchor"):
        for aid in ("heading", "off"):
            t0 = time.time()
            r = sea_runs(sea, aid, runs)
            err, sig = r.error_arcsec, r.sigma_arcsec
            rms = np.sqrt(np.mean(err**2, axis=0))
            sigma = np.sqrt(np.mean(sig**2, axis=0))
            ratio = rms / sigma
            bound = r.noise_bound_arcsec
            limit = LIMITS.get(sea)
            rms_ok = "" if limit is None else (" ok" if rms[0] <= limit * bound else " OVER")
            band = "inside" if np.all((ratio >= lo) & (ratio <= hi)) else "OUTSIDE"
            used = r.config["options"]["encoder_used"]
            t60 = time_to(r.history_sigma_arcsec, r.history_t_s, 60.0)
            c_rms = np.sqrt(np.mean(r.coarse_error_arcsec**2, axis=0))
            c_ratio = c_rms / np.sqrt(np.mean(r.coarse_sigma_arcsec**2, axis=0))
            c_band = "inside" if np.all((c_ratio >= lo) & (c_ratio <= hi)) else "OUTSIDE"
            print(
                f'{sea:9s} aid {aid:7s}(used {used:7s}) heading RMS {rms[0]:6.1f}" '
                f'sigma {sigma[0]:6.1f}" RMS/bound {rms[0] / bound:4.2f}{rms_ok:5s} '
                f'to 60" {t60:5.0f} s  RMS/sigma h/p/r {ratio[0]:.2f}/{ratio[1]:.2f}/'
                f'{ratio[2]:.2f} {band}  coarse RMS {c_rms[0]:5.0f}" RMS/sigma h/p/r '
                f"{c_ratio[0]:.2f}/{c_ratio[1]:.2f}/{c_ratio[2]:.2f} {c_band}  "
                f'bound {bound:.1f}"  {time.time() - t0:.0f} s'
            )


if __name__ == "__main__":
    import argparse

    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--runs", type=int, default=RUNS)
    p.add_argument(
        "--part", choices=("all", "table", "coarse", "time-to"), default="all", help="what to run"
    )
    p.add_argument("--time-to-s", type=float, default=1800.0, help="log length of time-to, s")
    a = p.parse_args()
    if a.part in ("all", "table"):
        main(a.runs)
    if a.part in ("all", "coarse"):
        coarse_table(a.runs)
    if a.part in ("all", "time-to"):
        time_to_table(min(a.runs, 20), a.time_to_s)
