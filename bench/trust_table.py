"""Issue #14's table, re-measured row by row: what rotalign reports today on each input.

Every row runs the user's path in process (``rotalign.align`` plus the reader's segment check,
as ``rotalign align`` does) on the input the issue's row names, and prints the numbers the row
quotes: errors against sigma, the warning codes and their counts. Rows that need a Monte Carlo
of their own are in other scripts and are only named here: ``bench/grades_mc.py`` (RMS/sigma of
every grade), ``bench/stationarity_power.py`` (the warm-up), ``bench/wide_mc.py`` (MEMS at 70
deg), ``bench/disturbance_power.py`` (the zero-velocity monitor's power), ``bench/clean_grid.py``.

Seeds are fixed per row and printed. ``--runs-scale 0.5`` halves every count (a quick look).
Run: ``.venv/bin/python bench/trust_table.py [--rows name,...] [--runs-scale 1]``.
"""

from __future__ import annotations

import argparse
import collections
import functools
import math
import time
from collections.abc import Callable, Sequence
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np
from clean_grid import user_codes, z_scores  # this directory's: one reading of a result

from rotalign._errors import InputError, RotalignError
from rotalign.align import AlignOptions, AlignResult, align
from rotalign.config import SchemeSpec
from rotalign.io import ImuLog
from rotalign.readers import read_log
from rotalign.sim import simulate

LASERGYRO = Path(__file__).resolve().parents[1] / "tests" / "data" / "psins-lasergyro"
HEADER_HEADING_DEG = 90.6
FLIP_XY = np.diag([-1.0, -1.0, 1.0])


def aligned(
    log: ImuLog, lat_deg: float, tuning: str | None, **kw: Any
) -> tuple[AlignResult | None, list[str], str]:
    """Align as the command does; return the result, the codes and the refusal (if any)."""
    try:
        r = align(log, lat_deg=lat_deg, tuning=tuning, **kw)
    except (RotalignError, InputError) as e:
        return None, ["refused"], str(e)
    return r, sorted(set(user_codes(log, r))), ""


def one(
    name: str, log: ImuLog, lat_deg: float, tuning: str | None = "paper", **kw: Any
) -> AlignResult | None:
    """Print one log's answer: heading error and sigma, level z, codes, the first message."""
    r, codes, refusal = aligned(log, lat_deg, tuning, **kw)
    if r is None:
        print(f"  {name}: refused: {refusal}")
        return None
    z = z_scores(r, log.meta["truth"])
    err = z["heading"] * r.imu.heading_sigma_arcsec
    level = max(abs(z["pitch"]), abs(z["roll"]))
    print(
        f'  {name}: heading {err:+.0f}" (sigma {r.imu.heading_sigma_arcsec:.0f}", '
        f"z {z['heading']:+.2f}), level |z| <= {level:.2f}, warnings {codes or 'none'}"
    )
    for w in r.warnings:
        print(f"      {w.code}: {w.message[:150]}")
    return r


def study(
    name: str,
    make: Callable[[int], ImuLog],
    seeds: Sequence[int],
    lat_deg: float,
    tuning: str | None,
    watch: Sequence[str] = (),
) -> None:
    """Print counts of every code over ``seeds`` and the z statistics of the answers."""
    counts: collections.Counter[str] = collections.Counter()
    zs: dict[str, list[float]] = collections.defaultdict(list)
    beyond_unwarned = 0
    for s in seeds:
        log = make(s)
        r, codes, _ = aligned(log, lat_deg, tuning)
        counts.update(codes)
        counts["(any warning)"] += bool(codes)
        if r is None:
            continue
        z = z_scores(r, log.meta["truth"])
        for k, v in z.items():
            zs[k].append(v)
        beyond_unwarned += max(abs(v) for v in z.values()) > 3.0 and not codes
    n = len(seeds)
    rms = ", ".join(f"{k} {math.sqrt(np.mean(np.square(v))):.2f}" for k, v in zs.items())
    watched = ", ".join(f"{c} {counts[c]}/{n}" for c in watch)
    others = ", ".join(f"{c} {v}" for c, v in sorted(counts.items()) if c not in watch)
    print(
        f"  {name} (seeds {seeds[0]}..{seeds[-1]}): {watched}{'; ' if watched else ''}"
        f"codes: {others or 'none'}; RMS z: {rms}; beyond 3 sigma unwarned {beyond_unwarned}/{n}"
    )


def sim(scheme: str | SchemeSpec, sensor: str, lat: float, seed: int, **kw: Any) -> ImuLog:
    """Return a clean log; its heading spreads with the seed (the Earth rate's leaks vary)."""
    kw.setdefault("heading_deg", (37.0 * seed) % 360.0)
    return simulate(scheme, lat_deg=lat, sensor=sensor, seed=seed, **kw)


def row_paper_default(k: float) -> None:
    print("paper FOG, default tuning (two-position, 45 deg, 480 s; pitched 0.7, rolled -0.4):")
    seeds = range(1400, 1400 + max(1, round(27 * k)))
    study(
        "27 runs",
        lambda s: sim("two-position", "paper", 45.0, s, pitch_deg=0.7, roll_deg=-0.4),
        list(seeds),
        45.0,
        None,
        ("tuning_mismatch",),
    )


def row_rlg_two_position(k: float) -> None:
    print("RLG two-position, 70 deg, 1800 s, matched:")
    study(
        "50 runs",
        lambda s: sim("two-position", "rlg", 70.0, s, duration_s=1800.0),
        list(range(1500, 1500 + max(1, round(50 * k)))),
        70.0,
        "rlg",
        ("encoder_sense", "latitude_mismatch"),
    )


def row_mems_continuous(k: float) -> None:
    print("MEMS continuous, matched (45 deg, 480 s):")
    study(
        "60 runs",
        lambda s: sim("continuous", "mems", 45.0, s),
        list(range(1600, 1600 + max(1, round(60 * k)))),
        45.0,
        "mems",
        ("encoder_sense", "axis_tilt"),
    )


def _hour_static(lat: float, seed: int) -> ImuLog:
    return sim("static", "paper", lat, seed, duration_s=3600.0)


def row_long_static(k: float) -> None:
    print("static logs longer than 40 min (paper FOG, matched, 3600 s):")
    for lat in (0.0, 20.0, 45.0):
        study(
            f"{lat:g} deg",
            functools.partial(_hour_static, lat),
            list(range(1700, 1700 + max(1, round(3 * k)))),
            lat,
            "paper",
            ("axis_not_up", "latitude_mismatch"),
        )


def row_real_rlg(_: float) -> None:
    print(f"the real RLG log (tests/data/psins-lasergyro), header heading {HEADER_HEADING_DEG}:")
    log = read_log(LASERGYRO / "lasergyro.imu")
    lat = float(log.meta.get("lat_deg", 34.246048))
    for tuning, kw in ((None, {}), ("rlg", {}), (None, {"options": AlignOptions(tune="auto")})):
        r, codes, refusal = aligned(log, lat, tuning, **kw)
        label = f"{'default' if tuning is None else tuning}{' --tune auto' if kw else ''}"
        if r is None:
            print(f"  {label}: refused: {refusal}")
            continue
        err = (r.imu.heading_deg - HEADER_HEADING_DEG) * 3600.0
        d = r.diagnostics
        print(
            f'  {label}: heading {r.imu.heading_deg:.4f} deg ({err:+.0f}" from the header, '
            f'sigma {r.imu.heading_sigma_arcsec:.0f}", {abs(err) / r.imu.heading_sigma_arcsec:.2f}'
            f" sigma), latitude {math.degrees(d.get('lat_estimate_rad', math.nan)):.3f} "
            f"+- {math.degrees(d.get('lat_sigma_rad', math.nan)):.3f} deg, warnings {codes}"
        )
        budget = {k: v for k, v in d.items() if "budget" in k or "heading_share" in k}
        if budget:
            print("      sigma budget: " + ", ".join(f"{k} {v:.3g}" for k, v in budget.items()))


def _rlg_clean(scheme: str, seed: int) -> ImuLog:
    return sim(scheme, "rlg", 45.0, seed)


def row_rlg_default(k: float) -> None:
    print("clean RLG logs, default tuning (45 deg, 480 s, four schemes):")
    n = max(1, round(27 * k))
    for scheme in ("static", "two-position", "improved", "continuous"):
        study(
            scheme,
            functools.partial(_rlg_clean, scheme),
            list(range(1800, 1800 + n)),
            45.0,
            None,
            ("innovation_velocity", "disturbance", "tuning_mismatch"),
        )


def row_zero_velocity_nis(k: float) -> None:
    print("zero-velocity and encoder NIS on clean logs (matched, improved, 45 deg, 480 s):")
    for grade in ("mems", "paper", "rlg"):
        zv, enc = [], []
        for s in range(1900, 1900 + max(1, round(10 * k))):
            r, _, _ = aligned(sim("improved", grade, 45.0, s), 45.0, grade)
            if r is not None:
                zv.append(r.diagnostics.get("zero_velocity_mean_nis", math.nan))
                enc.append(r.diagnostics.get("encoder_mean_nis", math.nan))
        print(
            f"  {grade}: zero-velocity mean NIS {np.nanmean(zv):.3f}, "
            f"encoder {np.nanmean(enc):.3f} ({len(zv)} logs; 1 for a noise model that fits)"
        )


def row_segments(_: float) -> None:
    print("two-position move on a carrier pitched 1 deg; a table that stalls or starts late:")
    schedules = {
        "stall": "steps = [{dwell_s = 200.0}, {move_deg = 90.0}, {dwell_s = 3.0}, "
        "{move_deg = 90.0}, {dwell_s = 400.0}]",
        "late start": "steps = [{dwell_s = 300.0}, {move_deg = 180.0}, {dwell_s = 60.0}, "
        "{move_deg = -180.0}, {dwell_s = 400.0}]",
    }
    import tempfile

    with tempfile.TemporaryDirectory() as tmp:
        cases: list[tuple[str, str]] = [("two-position", "two-position")]
        for name, steps in schedules.items():
            path = Path(tmp) / f"{name.replace(' ', '_')}.toml"
            path.write_text(f'name = "{name}"\nrepeat = false\n{steps}\n')
            cases.append((name, str(path)))
        for name, scheme in cases:
            for grade in ("mems", "paper", "rlg"):
                log = simulate(
                    scheme,
                    lat_deg=45.0,
                    sensor=grade,
                    seed=3,
                    pitch_deg=1.0,
                    roll_deg=0.5,
                    heading_deg=20.0,
                )
                one(f"{name}, {grade}", log, 45.0, grade)


def row_mistakes(_: float) -> None:
    print("a user's mistakes (paper FOG, 45 deg, 480 s, --sensor paper):")
    for scheme in ("improved", "two-position"):
        log = sim(scheme, "paper", 45.0, 21, pitch_deg=0.8, heading_deg=0.0)
        one(f"gyro x,y flipped, {scheme}", replace(log, dtheta=log.dtheta @ FLIP_XY), 45.0)
        one(f"accel x,y flipped, {scheme}", replace(log, dv=log.dv @ FLIP_XY), 45.0)
    # A user prior far tighter than the coarse stage's own sigma (the fine filter's heading
    # prior; the coarse answer it is centred on is some hundred arcsec off).
    log = sim("improved", "paper", 45.0, 30)
    one("--heading-prior-deg 0.001", log, 45.0, options=AlignOptions(heading_prior_deg=0.001))
    spec = SchemeSpec(name="improved", rate_dps=9.0)
    log = sim(spec, "paper", 45.0, 22)
    one(
        "gyro deg/s declared rad/s (9 deg/s table)",
        replace(log, dtheta=np.degrees(log.dtheta)),
        45.0,
    )
    log = sim("improved", "paper", 45.0, 31)
    assert log.theta is not None
    counts = replace(log, theta=log.theta * (2**20 / (2.0 * math.pi)))
    one("encoder logged in counts (2^20 a turn)", counts, 45.0)
    held = replace(log, theta=log.theta[(np.arange(len(log)) // 10) * 10])
    one("10 Hz encoder held between samples", held, 45.0)
    keep = np.ones(len(log), dtype=bool)
    rng = np.random.default_rng(25)
    keep[rng.choice(np.arange(15_000, len(log) - 1000), 5, replace=False)] = False
    idx = np.flatnonzero(keep)
    lost = replace(
        log, t=log.t[: len(idx)], dtheta=log.dtheta[idx], dv=log.dv[idx], theta=log.theta[idx]
    )
    one("5 lost gyro records, counter time stamps", lost, 45.0)


ROWS: dict[str, Callable[[float], None]] = {
    "paper_default": row_paper_default,
    "rlg_two_position": row_rlg_two_position,
    "mems_continuous": row_mems_continuous,
    "long_static": row_long_static,
    "real_rlg": row_real_rlg,
    "rlg_default": row_rlg_default,
    "segments": row_segments,
    "nis": row_zero_velocity_nis,
    "mistakes": row_mistakes,
}


def main() -> None:
    """Run the selected rows."""
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--rows", default=",".join(ROWS))
    p.add_argument("--runs-scale", type=float, default=1.0)
    a = p.parse_args()
    print("rows measured elsewhere: MEMS static RMS/sigma (grades_mc.py), warm-up")
    print("(stationarity_power.py), MEMS at 70 deg (wide_mc.py)")
    for name in a.rows.split(","):
        t0 = time.perf_counter()
        ROWS[name](a.runs_scale)
        print(f"  [{name}: {time.perf_counter() - t0:.0f} s]", flush=True)


if __name__ == "__main__":
    main()
