"""Issue #14: ``--tune auto`` is offered only where the log's noise is what it models.

``--tune auto`` takes the log's white-noise estimate (the slope of the cluster line V(m) =
6N^2 h m + 20 sigma_a^2) for the ARW and VRW. A pulse counter whose angle moves less than a pulse
per sample, or a vibration, bends V(m) away from any line (the misfit chi2/dof, about 1 for
white noise, is hundreds): the slope is then no ARW, and booking it as one only widens sigma.
There the warning names the sensor file (or the base's vibration) instead; each advice is
followed here.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path
from typing import Any

from conftest import DATA, Run
from rotalign.io import write_log
from rotalign.sim import simulate

LASERGYRO = DATA / "psins-lasergyro" / "lasergyro.imu"
#: The PSINS header's heading of the real log, deg.
HEADER_HEADING = 90.6


def _align(cli: Callable[..., Run], log: Path, out: Path, *extra: str) -> dict[str, Any]:
    r = cli("align", log, *extra, "--json", out)
    assert r.rc == 0, r.err
    return dict(json.loads(out.read_text()))


def _mismatch(d: dict[str, Any]) -> dict[str, Any] | None:
    return next((w for w in d["warnings"] if w["code"] == "tuning_mismatch"), None)


def test_white_noise_too_quiet_in_the_tuning_offers_tune_auto_and_it_works(
    cli: Callable[..., Run], tmp_path: Path
) -> None:
    # The paper FOG (white ARW 0.001 deg/sqrt(h)) tuned with a fifth of its ARW: its noise is
    # white, so the log's estimate is the ARW and --tune auto is the fix.
    log = simulate("improved", lat_deg=39.9, duration_s=480.0, sensor="paper", seed=81)
    path = tmp_path / "fog.csv"
    write_log(path, log)
    site = ("--lat-deg", "39.9", "--sensor", "paper")
    d = _align(cli, path, tmp_path / "a.json", *site, "--arw-dpsh", "0.0002")
    w = _mismatch(d)
    assert w is not None and w["log_gyro_white_fits"] == 1.0, d["warnings"]
    assert "use --tune auto" in w["message"], w["message"]
    d2 = _align(cli, path, tmp_path / "b.json", *site, "--tune", "auto")
    assert _mismatch(d2) is None, d2["warnings"]
    truth = log.meta["truth"]["carrier"]["heading_deg"]
    err = ((d2["carrier"]["heading_deg"] - truth + 180.0) % 360.0 - 180.0) * 3600.0
    assert abs(err) < 3.0 * d2["carrier"]["heading_sigma_arcsec"], err


def test_the_real_rlg_log_is_not_offered_tune_auto_and_its_advice_works(
    cli: Callable[..., Run], tmp_path: Path
) -> None:
    # The real PSINS RLG log on a rocking vehicle, default (FOG) tuning: the gyros' pulses and
    # the vehicle's rocking are not white noise. --tune auto would book them as ARW/VRW (it
    # widens sigma to about 2,250"); the sensor file books the pulse as quantisation.
    default = _align(cli, LASERGYRO, tmp_path / "a.json")
    w = _mismatch(default)
    assert w is not None and w["log_gyro_white_fits"] == 0.0, default["warnings"]
    assert "use --tune auto" not in w["message"] and "--arw-dpsh" not in w["message"]
    assert "--sensor" in w["message"], w["message"]
    auto = _align(cli, LASERGYRO, tmp_path / "b.json", "--tune", "auto")
    sensor = _align(cli, LASERGYRO, tmp_path / "c.json", "--sensor", "rlg")
    # Followed: the gyro part of the mismatch is gone (the accelerometers still see the
    # vehicle rock, and say so), and the heading is within 3 sigma of the header's with a
    # sigma below the default tuning's; --tune auto's would be wider than both.
    left = _mismatch(sensor)
    assert left is None or left["gyro_mismatch"] == 0.0, left
    s = sensor["imu"]
    err = (s["heading_deg"] - HEADER_HEADING) * 3600.0
    assert abs(err) < 3.0 * s["heading_sigma_arcsec"], (err, s)
    assert s["heading_sigma_arcsec"] < default["imu"]["heading_sigma_arcsec"]
    assert auto["imu"]["heading_sigma_arcsec"] > 2.0 * default["imu"]["heading_sigma_arcsec"]
