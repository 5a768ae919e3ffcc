"""Messages: options as typed, the latitude range as it is, numbers rounded to their meaning."""

from __future__ import annotations

import json
import math
import re
from pathlib import Path

import pytest

import rotalign
from conftest import assert_user_error
from rotalign import fmt
from rotalign.messages import as_typed


@pytest.mark.parametrize(
    ("message", "expected"),
    [
        ("passes: expected an odd integer >= 1, got 2", "--passes: expected an odd integer"),
        ("kf_dt_s: expected a finite number > 0", "--kf-dt-s: expected a finite number > 0"),
        ("lat: expected a latitude", "--lat-deg: expected a latitude"),
        ("fine.kf_dt: expected a number", "--kf-dt-s: expected a number"),
        ("velocity_noise_mps: expected > 0", "--sigma-v-mps: expected > 0"),
        # A path is not a field: sensor-file messages keep their file and field.
        ("s.toml: gyro.arw: unknown field", "s.toml: gyro.arw: unknown field"),
        ("unknown_thing: x", "unknown_thing: x"),
        ("log.seed: no such file", "log.seed: no such file"),  # a file name, not a field
    ],
)
def test_as_typed(message: str, expected: str) -> None:
    assert as_typed(message).startswith(expected)


@pytest.mark.parametrize(
    ("args", "option"),
    [
        (("--passes", "4"), "--passes"),
        (("--kf-dt-s", "-1"), "--kf-dt-s"),
        (("--coarse-s", "0"), "--coarse-s"),
        (("--sigma-v-mps", "0"), "--sigma-v-mps"),
        (("--lat-deg", "90"), "--lat-deg"),
        (("--lat-deg", "-90.5"), "--lat-deg"),
        (("--encoder-sigma-arcsec", "0"), "--encoder-sigma-arcsec"),
    ],
)
def test_align_errors_name_the_option(cli, tmp_path: Path, args: tuple[str, ...], option: str):
    log = rotalign.simulate("improved", rate_hz=20.0, duration_s=30.0, seed=1)
    path = tmp_path / "l.csv"
    rotalign.write_log(path, log)
    base = ["align", path] + (["--lat-deg", "39.9"] if "--lat-deg" not in args else [])
    line = assert_user_error(cli(*base, *args), f"error: {option}: ")
    for internal in ("kf_dt", "passes:", "lat:", "velocity_noise", "coarse_s", "encoder_sigma"):
        assert internal not in line.split(": ", 2)[1]


def test_latitude_89_9_is_accepted_and_its_heading_is_weakly_observable(cli, tmp_path: Path):
    # Any latitude short of a pole is physical: 89.9 deg must run. The heading information
    # comes from the horizontal Earth rate Omega cos L, 440 times weaker at 89.9 than at 39.9
    # deg (the Fisher information 440^2 times smaller): at 89.9 deg the heading sigma must stay
    # at a given 0.5 deg (1800") prior, while at 39.9 deg 60 s already halve it. Left to the
    # coarse stage, whose own heading sigma at 89.9 deg is far beyond what a linearised fine
    # filter can start from, the Gaussian sum over the whole circle answers, with a sigma no
    # smaller than the white-noise bound N/(Omega cos L sqrt(T)) (17 deg for the default
    # 0.001 deg/sqrt(h) over 60 s at 89.9 deg), and the error inside 3 of those sigma.
    from rotalign.align import AlignOptions
    from rotalign.units import DEG_PER_SQRT_HOUR, OMEGA_IE

    sig = {}
    for lat in (39.9, 89.9):
        out = tmp_path / f"l{lat}.csv"
        r = cli("simulate", "--lat-deg", lat, "--duration-s", "60", "--imu-rate-hz", "20",
                "--out", out)  # fmt: skip
        assert r.rc == 0, r.err
        opts = AlignOptions(heading_prior_deg=0.5)
        sig[lat] = rotalign.align(out, lat_deg=lat, options=opts).imu.heading_sigma_arcsec
    assert sig[89.9] > 0.95 * 1800.0
    assert sig[39.9] < 0.5 * 1800.0
    out = tmp_path / "wide.json"
    r = cli("align", tmp_path / "l89.9.csv", "--lat-deg", "89.9", "--json", out)
    assert r.rc == 0, r.err
    assert "what the data allow" in r.out
    result = json.loads(out.read_text())
    bound_arcsec = (
        math.degrees(
            0.001 * DEG_PER_SQRT_HOUR / (OMEGA_IE * math.cos(math.radians(89.9)) * math.sqrt(60.0))
        )
        * 3600.0
    )
    sigma = result["imu"]["heading_sigma_arcsec"]
    assert sigma >= 0.9 * bound_arcsec, (sigma, bound_arcsec)
    err = result["truth"]["imu"]["heading"]["error_arcsec"]
    assert abs(err) <= 3.0 * sigma, (err, sigma)
    line = assert_user_error(cli("simulate", "--lat-deg", "90", "--out", tmp_path / "p.csv"))
    assert "--lat-deg: expected a latitude strictly between -90 and 90" in line


@pytest.mark.parametrize(
    ("value", "text"),
    [(-0.0004, "0.00"), (-0.0, "0.00"), (0.004, "0.00"), (-0.006, "-0.01"), (1.5, "1.50")],
)
def test_fixed_has_no_negative_zero(value: float, text: str) -> None:
    assert fmt.fixed(value, 2) == text


def test_signed_and_times() -> None:
    assert fmt.fixed(-1e-9, 1, signed=True) == "0.0"
    assert fmt.fixed(2.25, 1, signed=True) == "+2.2"  # half-even of the binary 2.25
    assert fmt.seconds(29.990000000000002) == "29.99"
    assert fmt.seconds(480.0) == "480"
    assert fmt.sig(-1e-20, 3) == "-1e-20"  # a small value is not a zero
    assert fmt.sig(-0.0, 3) == "0"
    assert fmt.arcsec(1800.4) == "1800"


def test_terminal_output_has_rounded_times_and_no_negative_zero(cli, tmp_path: Path) -> None:
    # 2999 samples at 100 Hz end at 29.99 s, whose float sum prints as 29.990000000000002.
    log = rotalign.simulate("improved", rate_hz=100.0, duration_s=29.99, seed=1)
    path = tmp_path / "l.csv"
    rotalign.write_log(path, log)
    r = cli("align", path, "--lat-deg", "39.9", "--coarse-s", "10")
    assert r.rc == 0, r.err
    assert re.search(r"Attitude at t = 29\.99 s", r.out), r.out
    assert not re.search(r"-0\.0+\b(?!\d)", r.out)
    assert "0000000" not in r.out


def test_analyze_prints_no_negative_zero(cli) -> None:
    # The typical scheme cancels several terms exactly: their values round to zero, and a zero
    # is printed without a sign.
    r = cli("analyze", "--scheme", "typical", "--sensor", "paper")
    assert r.rc == 0, r.err
    assert not re.search(r"-0\.0+(?![0-9])", r.out), r.out
    assert not re.search(r"(?<![0-9.e])-0(?![.0-9])", r.out)
