"""Honest sigma: Monte Carlo of the paper's sensor, simulated and used as the tuning.

The paper's error set has terms the filter does not estimate (x/y scale factors and
asymmetries, all six gyro misalignments, a bias ramp); they enter the reported 1-sigma as
considered states. Without them the level sigma was 0.38" against a 10" error (RMS/sigma 26).
Each study: 100 runs, fixed seed; RMS/sigma of heading, pitch and roll must lie inside the
two-sided 99 % chi-square band of 100 independent normal errors, [0.82, 1.20] (the band's
false-fail chance for an honest sigma is 1 % per component; 12 components, so a chance of ~11 %
that some component of some study lands outside by luck — the seeds are fixed, so a pass is
stable, and a wrong sigma, like the old 26x, falls far outside).

The runs' constant biases are the paper's fixed values (every run the same), so RMS includes a
deterministic part; with the specification read as 1-sigma that part is exactly what the
considered terms put into sigma, which is what makes RMS/sigma ~ 1 the honest target.
"""

from __future__ import annotations

import numpy as np
import pytest

from rotalign.montecarlo import chi_ratio_band, monte_carlo

RUNS = 100
STUDIES = {
    "improved": dict(scheme="improved"),
    "two-position": dict(scheme="two-position"),
    "continuous": dict(scheme="continuous"),
    # Turn-on spread on a tilted carrier: the widened priors (RSS of the paper's bias and the
    # spread) and the tilt's leak of the rotation-axis errors must both be in sigma.
    "improved-tilted-turn-on": dict(
        scheme="improved",
        heading_deg=30.0,
        pitch_deg=0.5,
        roll_deg=-0.3,
        turn_on_gyro_dph=0.02,
        turn_on_accel_ug=50.0,
    ),
}


@pytest.mark.parametrize("name", list(STUDIES))
def test_rms_over_sigma_inside_the_chi_square_band(name: str) -> None:
    kw = dict(STUDIES[name])
    scheme = kw.pop("scheme")
    r = monte_carlo(scheme, runs=RUNS, seed=7, sensor="paper", **kw)  # type: ignore[arg-type]
    rms = np.sqrt(np.mean(r.error_arcsec**2, axis=0))
    sigma = np.sqrt(np.mean(r.sigma_arcsec**2, axis=0))
    lo, hi = chi_ratio_band(RUNS, 0.99)
    ratio = rms / sigma
    for axis, q in zip(("heading", "pitch", "roll"), ratio, strict=True):
        assert lo <= q <= hi, f"{name} {axis}: RMS/sigma {q:.2f} outside [{lo:.2f}, {hi:.2f}]"
    # The level sigma covers the 10" misalignment (the old 0.38" did not).
    assert sigma[1] > 5.0 and sigma[2] > 5.0, sigma
