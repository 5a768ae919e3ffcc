"""The encoder fit's vertical Earth-rate share by generalised least squares (issue #14 Build 6).

Each encoder reading (and the z gyro's angle quantisation) enters two neighbouring increments
with opposite signs, so the increments' angle noise is MA(1). Fitted as independent, the share
c of Delta psi - theta = c Delta t has sigma sqrt(2) sigma_enc / (Delta t sqrt(N)) over N epochs
Delta t apart (0.57 deg of latitude on a 480 s two-position log); whitened, it is the slope of a
line through the angle: white readings give sigma_enc sqrt(12/N)/T, the gyro's ARW N_z/sqrt(T)
for any estimator (the angle random walk's own increments are the information), and the fit
lies between that floor and their sum (plus what the scale and asymmetry columns take).

A two-position log (one move, still otherwise) is where the share is the angle's slope. A
back-and-forth scheme rectifies the z gyro's asymmetry into a constant rate, the same column as
c (its sigma is then the asymmetry prior times the mean |rate|), and a constant rate cannot tell
c from the scale (no share is reported).
"""

from __future__ import annotations

import math

from rotalign import units as u
from rotalign.align import align
from rotalign.sim import simulate

LAT = 45.0


def test_vertical_share_sigma_is_the_line_fit_of_the_angle() -> None:
    t = 480.0
    log = simulate("two-position", lat_deg=LAT, duration_s=t, sensor="paper", seed=71)
    r = align(log, lat_deg=LAT, height_m=50.0, tuning="paper")
    sigma = r.diagnostics["encoder_earth_z_sigma_radps"]
    arw = r.config["tuning"]["arw_dpsh"][2] * u.DEG_PER_SQRT_HOUR
    enc = r.config["options"]["encoder_sigma_arcsec"] * u.ARCSEC
    epochs = t / 0.5
    floor = arw / math.sqrt(t)
    # The line fit of white readings and a random walk fitted by ordinary least squares on the
    # angle (slope variance 6/5 q/T): an upper bound for the optimal (GLS) slope, 30 % for the
    # nuisance columns.
    line = math.sqrt(1.2 * arw**2 / t + 12.0 * enc**2 / (epochs * t**2))
    assert 0.95 * floor <= sigma <= 1.3 * line, (sigma, floor, line)
    # Independent increments would have claimed (the value before): far wider.
    assert sigma < 0.1 * math.sqrt(2.0) * enc / (0.5 * math.sqrt(epochs))
    # Its share of the latitude: sigma cos L / Omega, well below the check's 0.1 deg floor.
    assert math.degrees(sigma * math.cos(math.radians(LAT)) / u.OMEGA_IE) < 0.05
