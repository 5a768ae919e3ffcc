"""Monte Carlo honesty on every sensor grade (issue #14's must-show list), 60 runs each.

RMS/sigma of heading, pitch and roll against the two-sided 99 % chi-square band of 60
independent normal errors, [0.77, 1.24]. Each preset's constant biases are drawn per run (the
turn-on spread = the datasheet bias read as 1-sigma; the tuning widened to match), as in
``tests/test_align_grades.py``; the last case re-draws the paper FOG's whole specification
(scale factors, asymmetries, misalignments, biases: each N(0, spec^2)) per run, with the
filter tuned from the nominal file. Too slow for CI (the RLG two-position case is 1800 s per
run); run by ``make bench``. Seeds fixed and printed.
"""

from __future__ import annotations

import time

import numpy as np

from rotalign.align import Tuning
from rotalign.config import load_sensor
from rotalign.montecarlo import biases_as_turn_on, chi_ratio_band, monte_carlo

RUNS = 60
SEED = 14

CASES = [
    ("MEMS static 0 deg", "static", "mems", 0.0, 480.0),
    ("MEMS static 45 deg", "static", "mems", 45.0, 480.0),
    ("MEMS improved 45 deg", "improved", "mems", 45.0, 480.0),
    ("MEMS continuous 70 deg", "continuous", "mems", 70.0, 480.0),
    ("RLG static 45 deg", "static", "rlg", 45.0, 480.0),
    ("RLG two-position 70 deg 1800 s", "two-position", "rlg", 70.0, 1800.0),
]


def line(
    name: str, err: np.ndarray, sig: np.ndarray, seconds: float, upper_only: bool = False
) -> str:
    """Return one result row: RMS, RMS of sigma, their ratio per axis, inside the band or not.

    ``upper_only``: a tuning meant to cover the sensor with room (the default's 20" against the
    paper's 10" misalignment) is judged by the upper edge alone.
    """
    rms = np.sqrt(np.mean(err**2, axis=0))
    sigma = np.sqrt(np.mean(sig**2, axis=0))
    lo, hi = chi_ratio_band(len(err), 0.99)
    ratio = rms / sigma
    inside = np.all(ratio <= hi) if upper_only else np.all((ratio >= lo) & (ratio <= hi))
    ok = ("covers (upper edge)" if upper_only else "inside") if inside else "OUTSIDE"
    cells = ", ".join(
        f'{a} {r:.0f}/{s:.0f}" = {q:.2f}'
        for a, r, s, q in zip(("heading", "pitch", "roll"), rms, sigma, ratio, strict=True)
    )
    return (
        f"{name:34s} N={len(err)} seed={SEED}: {cells}  [{lo:.2f}, {hi:.2f}] {ok}  {seconds:.0f} s"
    )


def fog_redrawn_per_run() -> tuple[np.ndarray, np.ndarray]:
    """Run the paper FOG with its specification drawn per run (each term N(0, value^2))."""
    nominal = load_sensor("paper")
    rng = np.random.default_rng(SEED)
    errs, sigs = [], []
    g, a = nominal.gyro, nominal.accel
    tuning = Tuning.from_sensor(nominal, name="paper (nominal)")
    for i in range(RUNS):

        def draw(v: tuple[float, float, float]) -> tuple[float, float, float]:
            x = rng.normal(0.0, 1.0, 3) * np.abs(v)
            return (float(x[0]), float(x[1]), float(x[2]))

        mis = {
            k: float(rng.normal(0.0, abs(getattr(g.misalignment_arcsec, k))))
            for k in "xy xz yx yz zx zy".split()
        }
        spec = nominal.model_copy(
            update={
                "gyro": g.model_copy(
                    update={
                        "bias_dph": draw(g.bias_dph),
                        "scale_factor_ppm": draw(g.scale_factor_ppm),
                        "asymmetry_ppm": draw(g.k_a_ppm),
                        "misalignment_arcsec": g.misalignment_arcsec.model_copy(update=mis),
                    }
                ),
                "accel": a.model_copy(update={"bias_ug": draw(a.bias_ug)}),
            }
        )
        r = monte_carlo("improved", runs=1, seed=SEED, first=i, sensor=spec, tuning=tuning)
        errs.append(r.error_arcsec[0])
        sigs.append(r.sigma_arcsec[0])
    return np.array(errs), np.array(sigs)


def main() -> None:
    for name, scheme, preset, lat, duration in CASES:
        spec, gyro_dph, accel_ug = biases_as_turn_on(preset)
        t0 = time.perf_counter()
        r = monte_carlo(
            scheme,
            runs=RUNS,
            seed=SEED,
            sensor=spec,
            lat_deg=lat,
            duration_s=duration,
            turn_on_gyro_dph=gyro_dph,
            turn_on_accel_ug=accel_ug,
        )
        print(line(name, r.error_arcsec, r.sigma_arcsec, time.perf_counter() - t0), flush=True)
    t0 = time.perf_counter()
    err, sig = fog_redrawn_per_run()
    print(line("paper FOG, spec re-drawn per run", err, sig, time.perf_counter() - t0), flush=True)
    t0 = time.perf_counter()
    spec, gyro_dph, accel_ug = biases_as_turn_on("paper")
    r = monte_carlo(
        "improved",
        runs=RUNS,
        seed=SEED,
        sensor=spec,
        tuning=Tuning.default(),
        turn_on_gyro_dph=gyro_dph,
        turn_on_accel_ug=accel_ug,
    )
    print(
        line(
            "paper FOG, default tuning",
            r.error_arcsec,
            r.sigma_arcsec,
            time.perf_counter() - t0,
            upper_only=True,
        )
    )


if __name__ == "__main__":
    main()
