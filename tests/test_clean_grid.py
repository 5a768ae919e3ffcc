"""Issue #14 must-show, reduced: the clean-log grid of ``bench/clean_grid.py`` on a few cells.

One sensor per grade (the presets), four cells each that span the grid's corners (every scheme,
latitudes 0/45/70 deg, rates 50/200/1000 Hz, windows 120/480/1800 s), fixed seeds. Every check
is a 5-sigma band, so a clean log that raises a check's code is a bug, not luck:

* matched tuning: no warning from the checks or the reader; the coarse stage's honest
  ``coarse_sigma_large`` (or its refusal) is allowed. The fine filter's innovation monitors
  (``innovation_velocity`` and the ``disturbance`` bursts they report) are the filter's own
  subject and are counted by the bench, not asserted here;
* default tuning: every warning a check raises names the tuning (``--sensor``), since on a
  clean log the only thing wrong is the tuning.
"""

from __future__ import annotations

import pytest

from conftest import load_script
from rotalign.align import align
from rotalign.readers.segments import find_segments

grid = load_script("bench/clean_grid.py")

#: The filter's innovation monitors: their codes are not the checks' (see the module notes).
MONITORS = frozenset({"innovation_velocity", "innovation_encoder", "disturbance"})
CORNERS = (
    ("static", 45.0, 200.0, 480.0),
    ("two-position", 70.0, 50.0, 1800.0),
    ("continuous", 0.0, 1000.0, 120.0),
    ("improved", 45.0, 50.0, 120.0),
)
CELLS = [grid.Cell(g, lat, rate, w, s) for g in grid.GRADES for s, lat, rate, w in CORNERS]


@pytest.mark.parametrize("index", range(len(CELLS)), ids=[c.label() for c in CELLS])
def test_clean_cell(index: int) -> None:
    cell = CELLS[index]
    seed = grid.SEED + 1000 + index
    log = grid.clean_log(cell, seed)
    reader = [w.code for w in find_segments(log) if w.code != "segments"]
    assert reader == [], (cell.label(), reader)
    matched = grid.run(cell, seed, matched=True)
    quiet = set(matched.codes) - grid.HONEST - MONITORS
    assert not quiet, (cell.label(), matched)
    try:
        result = align(log, lat_deg=cell.lat_deg, height_m=50.0)
    except ValueError:
        return  # refused with its one-line reason: never a wrong answer
    for w in result.warnings:
        if w.code not in MONITORS | grid.HONEST | {"short_window"}:
            assert "--sensor" in w.message, (cell.label(), w.code, w.message)
