"""The clean-log grid of issue #14: no false alarm matched, no silent error by default.

Grid: 3 sensor grades (the presets ``mems``, ``paper``, ``rlg``) x latitudes 0, 45, 70 deg x IMU
rates 50, 200, 1000 Hz x windows 120, 480, 1800 s x schemes static, two-position, improved,
continuous; every log clean (the grade's own error set, a still level-ish carrier), aligned as a
user would (``rotalign.align`` plus the reader's segment check) twice:

* matched: tuned by the same preset. At most 1 % of the runs may warn, an honest
  ``coarse_sigma_large`` (the coarse heading too wide for the linear filter) aside.
* default: no ``--sensor`` (the navigation-grade FOG default). Every run must be right within
  3 sigma on every printed attitude axis (IMU and carrier), or warn with a code that names the
  tuning (its message names ``--sensor``, ``--tune`` or ``--arw-dpsh``, or the code is
  ``tuning_mismatch``).

One log per cell, seeded ``SEED + index`` (the seed base is printed); the carrier's heading
spreads with the index, its pitch and roll are 0.7 and -0.4 deg (a base that is never quite
level). Prints the counts per code and per grade for each tuning, the cells that break the rule,
and the wall time. ``--rates``/``--windows``/``--grades`` select a subset (the full grid is 324
logs, two alignments each: about 5 min on an idle core).

Run: ``.venv/bin/python bench/clean_grid.py [--rates 50,200] [--windows 120,480]``.
"""

from __future__ import annotations

import argparse
import collections
import itertools
import math
import time
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

from rotalign._errors import InputError, RotalignError
from rotalign.align import AlignResult, align
from rotalign.io import ImuLog
from rotalign.readers.segments import find_segments
from rotalign.sim import simulate

GRADES = ("mems", "paper", "rlg")
LATITUDES = (0.0, 45.0, 70.0)
RATES = (50.0, 200.0, 1000.0)
WINDOWS = (120.0, 480.0, 1800.0)
SCHEMES = ("static", "two-position", "improved", "continuous")
SEED = 14_000
PITCH_DEG, ROLL_DEG = 0.7, -0.4
#: Outcomes a matched run may have and still count as quiet: the coarse heading's honest width
#: (warned, or refused as ``refused`` where the linear filter cannot start from it).
HONEST = frozenset({"coarse_sigma_large", "refused"})
#: Options whose naming makes a warning one that "names the tuning".
TUNING_OPTIONS = ("--sensor", "--tune", "--arw-dpsh")
N_SIGMA = 3.0


@dataclass(frozen=True)
class Cell:
    """One clean log of the grid."""

    grade: str
    lat_deg: float
    rate_hz: float
    window_s: float
    scheme: str

    def label(self) -> str:
        """Short text naming the cell."""
        return (
            f"{self.grade} {self.scheme} {self.lat_deg:g} deg {self.rate_hz:g} Hz "
            f"{self.window_s:g} s"
        )


@dataclass(frozen=True)
class Outcome:
    """What one alignment of a cell gave."""

    codes: tuple[str, ...]
    names_tuning: bool
    worst_z: float
    """Largest |error| / sigma over the printed attitude axes (IMU and carrier)."""


def cells(
    grades: Sequence[str] = GRADES,
    latitudes: Sequence[float] = LATITUDES,
    rates: Sequence[float] = RATES,
    windows: Sequence[float] = WINDOWS,
    schemes: Sequence[str] = SCHEMES,
) -> list[Cell]:
    """Return the grid's cells in a fixed order (the order sets each cell's seed)."""
    return [Cell(*c) for c in itertools.product(grades, latitudes, rates, windows, schemes)]


def clean_log(cell: Cell, seed: int) -> ImuLog:
    """Simulate the cell's clean log (the grade's own error set)."""
    return simulate(
        cell.scheme,
        lat_deg=cell.lat_deg,
        rate_hz=cell.rate_hz,
        duration_s=cell.window_s,
        sensor=cell.grade,
        seed=seed,
        heading_deg=(97.0 * seed) % 360.0,
        pitch_deg=PITCH_DEG,
        roll_deg=ROLL_DEG,
    )


def _wrap_deg(x: float) -> float:
    return (x + 180.0) % 360.0 - 180.0


def z_scores(result: AlignResult, truth: dict[str, dict[str, float]]) -> dict[str, float]:
    """Signed error over 1-sigma of every printed attitude axis (IMU, and carrier if any)."""
    pairs = [("", result.imu, truth["imu_end"])]
    if result.carrier is not None:
        pairs.append(("carrier ", result.carrier, truth["carrier"]))
    out = {}
    for prefix, est, true in pairs:
        for axis in ("heading", "pitch", "roll"):
            err = getattr(est, f"{axis}_deg") - true[f"{axis}_deg"]
            err = _wrap_deg(err) if axis == "heading" else err
            sigma = getattr(est, f"{axis}_sigma_arcsec") / 3600.0
            out[prefix + axis] = err / sigma if sigma > 0 else math.copysign(math.inf, err)
    return out


def worst_z(result: AlignResult, truth: dict[str, dict[str, float]]) -> float:
    """Largest |error| over 1-sigma of every printed attitude axis."""
    return max(abs(z) for z in z_scores(result, truth).values())


def user_codes(log: ImuLog, result: AlignResult) -> list[str]:
    """Return the codes a user sees: the result's warnings and the reader's burst check.

    As ``rotalign align`` runs it ("segments" is a description, not a warning).
    """
    return [w.code for w in result.warnings] + [
        w.code for w in find_segments(log) if w.code == "disturbance"
    ]


def run(cell: Cell, seed: int, matched: bool) -> Outcome:
    """Align the cell's log with the matched tuning (its preset) or the default one."""
    log = clean_log(cell, seed)
    try:
        result = align(
            log, lat_deg=cell.lat_deg, height_m=50.0, tuning=cell.grade if matched else None
        )
    except (RotalignError, InputError):
        # Refused with a one-line reason: no answer, so never a wrong one.
        return Outcome(("refused",), False, 0.0)
    codes = user_codes(log, result)
    names = any(
        w.code == "tuning_mismatch" or any(o in w.message for o in TUNING_OPTIONS)
        for w in result.warnings
    )
    return Outcome(tuple(sorted(set(codes))), names, worst_z(result, log.meta["truth"]))


def breaks_rule(outcome: Outcome, matched: bool) -> bool:
    """Whether a run breaks its tuning's rule.

    Matched: it warns beyond the honest codes. Default: it is off beyond 3 sigma without a
    warning that names the tuning.
    """
    if matched:
        return bool(set(outcome.codes) - HONEST)
    return outcome.worst_z > N_SIGMA and not outcome.names_tuning


def study(grid: Iterable[Cell], seed: int = SEED) -> dict[bool, list[tuple[Cell, Outcome]]]:
    """Run every cell with both tunings; keyed by ``matched``."""
    out: dict[bool, list[tuple[Cell, Outcome]]] = {True: [], False: []}
    for i, cell in enumerate(grid):
        for matched in (True, False):
            out[matched].append((cell, run(cell, seed + i, matched)))
    return out


def report(results: dict[bool, list[tuple[Cell, Outcome]]]) -> bool:
    """Print counts per code and per grade and the rule breakers; True when both rules hold."""
    ok = True
    for matched in (True, False):
        rows = results[matched]
        name = "matched" if matched else "default"
        by_grade: dict[str, collections.Counter[str]] = collections.defaultdict(collections.Counter)
        for cell, o in rows:
            by_grade[cell.grade].update(o.codes)
            by_grade[cell.grade]["(runs)"] += 1
            by_grade[cell.grade]["(beyond 3 sigma)"] += o.worst_z > N_SIGMA
        bad = [(c, o) for c, o in rows if breaks_rule(o, matched)]
        print(f"== {name} tuning: {len(rows)} runs, {len(bad)} break the rule")
        for grade, counts in sorted(by_grade.items()):
            print(f"  {grade}: " + ", ".join(f"{k} {v}" for k, v in sorted(counts.items())))
        for c, o in bad[:40]:
            print(f"  BREAKS: {c.label()}: {list(o.codes)} worst {o.worst_z:.2f} sigma")
        limit = 0.01 * len(rows) if matched else 0.0
        ok &= len(bad) <= limit
    return ok


def main() -> None:
    """Run the grid (or the selected subset) and print the counts."""
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])

    def floats(s: str) -> tuple[float, ...]:
        return tuple(float(x) for x in s.split(","))

    p.add_argument("--grades", default=",".join(GRADES))
    p.add_argument("--latitudes", type=floats, default=LATITUDES)
    p.add_argument("--rates", type=floats, default=RATES)
    p.add_argument("--windows", type=floats, default=WINDOWS)
    p.add_argument("--schemes", default=",".join(SCHEMES))
    p.add_argument("--seed", type=int, default=SEED)
    a = p.parse_args()
    grid = cells(a.grades.split(","), a.latitudes, a.rates, a.windows, a.schemes.split(","))
    t0 = time.perf_counter()
    print(f"clean grid: {len(grid)} logs, seeds {a.seed} + index")
    ok = report(study(grid, a.seed))
    print(f"{'PASS' if ok else 'FAIL'} in {time.perf_counter() - t0:.0f} s")


if __name__ == "__main__":
    main()
