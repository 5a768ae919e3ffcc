"""The paper report: the physics of its summary, reproducibility, its files, its failure modes.

Every expected value below is a closed form of docs/theory.md (§1.2, §1.3, §3, §4, §7) or a
number it quotes, with the tolerance argued where it is used; the report's own flags and bands
are never the reference. One quick report (the full physics, a 3 x 2 sweep grid, 20 runs per
scheme) is built once for the module through the command line.
"""

from __future__ import annotations

import contextlib
import io
import json
import math
import re
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from conftest import assert_user_error
from rotalign import units as u
from rotalign.montecarlo import chi_ratio_band
from rotalign.paper import report as report_mod
from rotalign.paper.common import PaperConfig
from rotalign.paper.report import build_report

RUNS = 20
SEED = 11
LAT = 39.9
T = 480.0
OM_CL = u.OMEGA_IE * math.cos(math.radians(LAT))
# docs/theory.md §1.3: N / (Omega cos L sqrt(T)) for ARW 0.001 deg/sqrt(h) = 49.0".
BOUND = 0.001 * u.DEG_PER_SQRT_HOUR / (OM_CL * math.sqrt(T)) / u.ARCSEC
# Two-sided 99.9 % normal quantile, for means of the Monte Carlo runs.
Z999 = 3.29


@pytest.fixture(scope="module")
def built_run(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, dict[str, Any], str, str]:
    """The module's one report, built through the command line, with what it printed."""
    from rotalign.cli import main

    out = tmp_path_factory.mktemp("paper") / "report"
    printed = io.StringIO()
    with contextlib.redirect_stdout(printed):
        rc = main(["paper", "--out", str(out), "--runs", str(RUNS), "--seed", str(SEED), "--quick"])
    assert rc == 0
    summary = json.loads((out / "summary.json").read_text(encoding="utf-8"))
    return out, summary, (out / "index.html").read_text(encoding="utf-8"), printed.getvalue()


@pytest.fixture(scope="module")
def built(
    built_run: tuple[Path, dict[str, Any], str, str],
) -> tuple[Path, dict[str, Any], str]:
    return built_run[:3]


def res(summary: dict[str, Any], key: str) -> dict[str, Any]:
    return summary["sections"][key]["results"]


def test_noise_bound_is_the_closed_form(built: tuple[Path, dict[str, Any], str]) -> None:
    # The report's bound for the paper's ARW 0.001 deg/sqrt(h) must be docs/theory.md's 49.0".
    assert BOUND == pytest.approx(49.0, abs=0.05)
    c = res(built[1], "c")["schemes"]["improved"]["heading"]
    assert c["noise_bound_arcsec"] == pytest.approx(BOUND, rel=1e-6)


def test_improved_rms_inside_chi2_band_of_sigma(built: tuple[Path, dict[str, Any], str]) -> None:
    # With the encoder aid the deterministic part of the paper's set is a few arcsec against
    # sigma ~53" (docs/theory.md §4: +6.1" for (c)); it raises the expected RMS by
    # sqrt(1 + (6/53)^2) - 1 < 0.7 %, far inside the 99 % chi-square band of 20 runs.
    c = res(built[1], "c")["schemes"]["improved"]["heading"]
    assert c["runs"] == RUNS
    lo, hi = chi_ratio_band(RUNS, 0.99)
    assert lo < c["rms_arcsec"] / c["sigma_arcsec"] < hi, c
    # The filter's sigma: docs/theory.md §7, rotating scheme plus encoder measurement 53.3"
    # (3 %: discretisation and the coarse start); never below the white-noise bound.
    assert c["sigma_arcsec"] == pytest.approx(53.3, rel=0.03)
    assert c["sigma_arcsec"] > BOUND


def test_improved_without_aid_carries_the_asymmetry(
    built: tuple[Path, dict[str, Any], str],
) -> None:
    # The paper's filter: the deterministic part is docs/theory.md §4's -97" for (c) with
    # k_a|w| (10 %, the quoted KF tolerance of section 7); the runs scatter about it with the
    # filter's sigma: the mean within 3.29 standard errors (99.9 %), std/sigma in the
    # chi-square band of n - 1 degrees of freedom.
    c = res(built[1], "c")["schemes"]["improved"]["off"]
    assert c["deterministic_arcsec"] == pytest.approx(-97.0, rel=0.10)
    se = c["std_arcsec"] / math.sqrt(RUNS)
    assert abs(c["mean_arcsec"] - c["deterministic_arcsec"]) < Z999 * se, c
    lo, hi = chi_ratio_band(RUNS - 1, 0.99)
    assert lo < c["std_arcsec"] / c["sigma_arcsec"] < hi, c
    # So the RMS is well above sigma: the paper's 45" is not what its own set gives.
    assert c["rms_arcsec"] > 1.5 * c["sigma_arcsec"]


def test_static_is_bias_limited(built: tuple[Path, dict[str, Any], str]) -> None:
    # docs/theory.md §1.2 at heading 0: delta psi = -eps_E/(Omega cos L) + tan L grad_E/g with the
    # constant 0.02 deg/h, the ramp's held 0.005 deg/h and 50 ug: -357.5 - 89.4 + 8.6 = -438".
    # The filter reports a share 0.96 of it, weights the ramp by its history (docs/theory.md: -73"
    # instead of -89") and adds the vertical lag -5": 10 % covers these.
    eps = -0.02 * u.DEG_PER_HOUR / OM_CL / u.ARCSEC
    assert eps == pytest.approx(-357.5, abs=0.1)
    ramp = -0.005 * u.DEG_PER_HOUR / OM_CL / u.ARCSEC
    accel = math.tan(math.radians(LAT)) * 50.0 * u.MICRO_G / u.STANDARD_GRAVITY / u.ARCSEC
    closed = eps + ramp + accel
    st = res(built[1], "c")["schemes"]["static"]["off"]
    assert st["deterministic_arcsec"] == pytest.approx(closed, rel=0.10)
    # The turn-on spread equals the prior, so the filter's sigma is the Bayesian posterior of
    # a 1800" heading prior against the unobservable sqrt(357.5^2 + 8.6^2)" (3 %: the noise
    # and the ramp's share; docs/theory.md §7 quotes 351").
    b = math.hypot(eps, accel)
    posterior = 1.0 / math.sqrt(1.0 / 1800.0**2 + 1.0 / b**2)
    assert st["sigma_arcsec"] == pytest.approx(posterior, rel=0.03)
    assert st["sigma_arcsec"] == pytest.approx(351.0, rel=0.03)
    # The runs: centred on the deterministic part, spread by sigma.
    assert abs(st["mean_arcsec"] - st["deterministic_arcsec"]) < Z999 * st[
        "std_arcsec"
    ] / math.sqrt(RUNS)
    lo, hi = chi_ratio_band(RUNS - 1, 0.99)
    assert lo < st["std_arcsec"] / st["sigma_arcsec"] < hi


def test_rotating_schemes_share_one_white_noise_sigma(
    built: tuple[Path, dict[str, Any], str],
) -> None:
    # docs/theory.md §7: continuous, (b), (c) 53.5" without the aid; two-position 59.1".
    s = res(built[1], "c")["schemes"]
    for name in ("continuous", "typical", "improved"):
        assert s[name]["off"]["sigma_arcsec"] == pytest.approx(53.5, rel=0.03), name
    assert s["two-position"]["off"]["sigma_arcsec"] == pytest.approx(59.1, rel=0.03)


def test_turntable_heading_scatter_matches_the_noise_bound(
    built: tuple[Path, dict[str, Any], str],
) -> None:
    # 24 rows: heading error = filter noise (sigma ~53.3") + the installation's mounting
    # (5" 1-sigma, shared by 8 rows; 0.9 % of the variance). The sample std of 24 values
    # against sqrt(sigma^2 + 5^2) must lie in the 99 % chi-square band of 23 degrees of freedom.
    d = res(built[1], "d")
    assert len(d["rows"]) == 24
    sig = math.sqrt(sum(r["heading_sigma_arcsec"] ** 2 for r in d["rows"]) / 24)
    assert sig == pytest.approx(53.3, rel=0.03)
    errs = [r["heading_error_arcsec"] for r in d["rows"]]
    mean = sum(errs) / 24
    std = math.sqrt(sum((e - mean) ** 2 for e in errs) / 23)
    assert std == pytest.approx(d["std_arcsec"]["heading"], rel=1e-5)
    lo, hi = chi_ratio_band(23, 0.99)
    assert lo < std / math.hypot(sig, 5.0) < hi
    # The paper's 12.5" (recomputed from its printed rows) is below the bound of the gyro it
    # states, and section f says so.
    assert d["paper_std_recomputed_arcsec"] == pytest.approx([3.7, 2.7, 12.5], abs=0.05)
    assert d["noise_bound_arcsec"] == pytest.approx(BOUND, rel=1e-6)
    assert d["paper_std_recomputed_arcsec"][2] < BOUND
    rows = res(built[1], "f")["rows"]
    heading_row = next(r for r in rows if r["paper"] == 'heading std 12.5"')
    assert "Below" in heading_row["reason"] and "bound" in heading_row["reason"]


def test_single_factors_reproduce_theory(built: tuple[Path, dict[str, Any], str]) -> None:
    cases = res(built[1], "b")["cases"]
    # docs/theory.md §4: the y-gyro asymmetry 7 ppm gives -96" for (c), -0.1" with the aid.
    assert cases["asymmetry"]["off"]["final_error_arcsec"] == pytest.approx(-96.0, rel=0.10)
    assert abs(cases["asymmetry"]["heading"]["final_error_arcsec"]) < 1.0
    # The vertical 0.05 deg/h is not modulated: a lag of about eps_U T/2 (docs/theory.md §2.2), 12".
    lag = 0.05 * u.DEG_PER_HOUR * T / 2.0 / u.ARCSEC
    assert cases["constant"]["off"]["final_error_arcsec"] == pytest.approx(-lag, rel=0.15)
    # Symmetric SF under reversal is bounded by 180 deg x k_z = 9.7" (docs/theory.md §4); the
    # filter's response may overshoot the open-loop peak slightly (20 %).
    peak = math.pi * 15e-6 / u.ARCSEC
    assert cases["scale"]["off"]["max_abs_error_second_half_arcsec"] < 1.2 * peak
    # Misalignment 10": heading < 1.5", level about m (docs/theory.md §3.6: 8.7-11.2").
    mis = cases["misalignment"]["off"]
    assert abs(mis["final_error_arcsec"]) < 1.5
    for k in ("carrier_pitch_error_arcsec", "carrier_roll_error_arcsec"):
        assert 7.0 < abs(mis[k]) < 13.0
    # The ideal IMU aligns to round-off.
    assert abs(cases["ideal"]["off"]["final_error_arcsec"]) < 0.05
    # Random walk 0.0005: RMS inside the chi-square band of its sigma (docs/theory.md §7: 29.6"),
    # whose bound is half of 49".
    mc = res(built[1], "b")["arw_monte_carlo"]["off"]
    lo, hi = chi_ratio_band(RUNS, 0.99)
    assert lo < mc["rms_arcsec"] / mc["sigma_arcsec"] < hi
    assert mc["sigma_arcsec"] == pytest.approx(29.6, rel=0.03)
    assert mc["noise_bound_arcsec"] == pytest.approx(BOUND / 2.0, rel=1e-6)


def test_equations_against_closed_forms(built: tuple[Path, dict[str, Any], str]) -> None:
    eq = res(built[1], "a")["equations"]
    # eq. 2: zero horizontal mean over whole periods and on a period boundary (round-off).
    assert all(abs(x) < 1e-12 for x in eq["eq2"]["period_mean_b_dph"][:2])
    assert all(abs(x) < 1e-12 for x in eq["eq2"]["boundary_window_mean_b_dph"][:2])
    assert abs(eq["eq2"]["window_mean_b_dph"][1]) > 1e-4  # 480 s is not whole periods
    # eq. 5: the schedule's exact moments against docs/theory.md §3.3's corrected form, derived
    # here in the code's counter-clockwise sense: <E^b_x + i E^b_y> = exp(i theta0)
    # [-i e'(t_m)/w + e''/w^2], theta0 the angle at the period start (whole turns after the
    # spin-up, which sweeps w^2/(2 alpha)). 7 printed digits: rel 1e-5.
    e5 = eq["eq5"]
    w = 18.0 * u.DEG_PER_S
    alpha = 1.4 / 1.4043
    theta0 = w**2 / (2.0 * alpha)
    a, c = e5["drift_x_dph"], e5["drift_y_dph"]
    tm = e5["t0_s"] + e5["period_s"] / 2.0
    de = complex(a["a1_per_s"] + 2 * a["a2_per_s2"] * tm, c["c1_per_s"] + 2 * c["c2_per_s2"] * tm)
    dde = complex(2 * a["a2_per_s2"], 2 * c["c2_per_s2"])
    closed = complex(math.cos(theta0), math.sin(theta0)) * (-1j * de / w + dde / w**2)
    assert e5["period_s"] == pytest.approx(20.0, rel=1e-9)
    assert e5["numeric_mean_b_dph"][0] == pytest.approx(closed.real, rel=1e-5)
    assert e5["numeric_mean_b_dph"][1] == pytest.approx(closed.imag, rel=1e-5)
    # TV5: (b) leaks Ts/2 in phase and nothing in quadrature; (c) adds S = 6.36881 s (TV2).
    assert eq["eq5"]["first_moment_s"]["typical"] == pytest.approx([0.5, 0.0], abs=1e-9)
    assert eq["eq5"]["first_moment_s"]["improved"][0] == pytest.approx(0.5, abs=1e-9)
    assert abs(eq["eq5"]["first_moment_s"]["improved"][1]) == pytest.approx(6.36881, abs=1e-4)
    # eq. 12: <|theta'|> = 720 deg / 45.2605 s = 15.91 deg/s; 7 ppm of it is 0.40 deg/h of
    # vertical drift (plus k_a of the Earth's vertical rate, < 0.01 %).
    assert eq["eq12"]["mean_abs_rate_period_dps"] == pytest.approx(720.0 / 45.2605, rel=1e-5)
    assert eq["eq12"]["equivalent_vertical_drift_dph"] == pytest.approx(
        7e-6 * 720.0 / 45.2605 * 3600.0, rel=1e-4
    )
    # eq. 15: the turntable-rate misalignment term averages to zero over a period, any dwell.
    for v in eq["eq15"]["by_dwell_s"].values():
        assert max(abs(x) for x in v["mean_rate_trig_radps"]) < 1e-12


def test_tradeoff_asymmetry_grows_with_rate(built: tuple[Path, dict[str, Any], str]) -> None:
    # Without the aid the asymmetry's heading error is proportional to the number of moves,
    # i.e. to the rate when the dwell is short; at 18 deg/s, 1 s it is section c's value.
    e = res(built[1], "e")
    rates, dwells = e["rates_dps"], e["dwells_s"]
    j = dwells.index(1.0)
    det = [abs(e["grid"]["off"]["deterministic_arcsec"][i][j]) for i in range(len(rates))]
    assert det == sorted(det)
    c = res(built[1], "c")["schemes"]["improved"]["off"]["deterministic_arcsec"]
    assert e["analysis"]["off"]["paper_point"]["deterministic_arcsec"] == pytest.approx(c, abs=1e-6)
    # sigma does not depend on the rate for white noise (docs/theory.md §1.3): 3 % over the grid.
    sig = [e["grid"]["heading"]["sigma_arcsec"][i][j] for i in range(len(rates))]
    assert max(sig) / min(sig) < 1.03


def test_report_has_all_sections_and_figures(built: tuple[Path, dict[str, Any], str]) -> None:
    out, summary, page = built
    assert set(summary["sections"]) == set("abcdef")
    for key in "abcdef":
        assert f'<section id="section-{key}">' in page
        assert re.search(rf"<h2>{key}\. [^<]+</h2>", page)
    stems = [f for s in summary["sections"].values() for f in s["figures"]]
    assert len(stems) >= 10
    for stem in stems:
        png = (out / "figures" / f"{stem}.png").read_bytes()
        svg = (out / "figures" / f"{stem}.svg").read_text(encoding="utf-8")
        assert png.startswith(b"\x89PNG\r\n\x1a\n")
        assert "<svg" in svg
        assert f'id="fig-{stem}"' in page
    # Self-contained: every figure embedded, no scripts, no external references.
    # (plus the front matter's schemes figure)
    assert page.count('src="data:image/png;base64,') == len(stems) + 1
    assert "<script" not in page and "<link" not in page
    # Links stay inside the report folder (test_links_resolve_inside_the_report checks them).
    assert not re.search(r"(src|href)=\"(?!data:|#|theory\.html|figures/|summary\.json)", page)
    assert "http://" not in page and "https://" not in page
    # The configuration and the seed are in the summary and in the page's header.
    assert summary["seed"] == SEED and summary["config"]["runs"] == RUNS
    assert f"--seed {SEED}" in page


def test_summary_is_clean_json(built: tuple[Path, dict[str, Any], str]) -> None:
    out = built[0]
    text = (out / "summary.json").read_text(encoding="utf-8")
    for bad in ("NaN", "Infinity", str(out), "/tmp"):
        assert bad not in text
    # Sorted keys: dumping the parsed document with sorted keys gives the same text.
    assert json.dumps(json.loads(text), indent=1, sort_keys=True, ensure_ascii=False) + "\n" == text


def test_same_seed_same_summary_bytes(
    built: tuple[Path, dict[str, Any], str], tmp_path: Path
) -> None:
    cfg = PaperConfig.quick_config(runs=RUNS, seed=SEED)
    again = build_report(cfg, tmp_path / "again").parent
    assert (again / "summary.json").read_bytes() == (built[0] / "summary.json").read_bytes()
    # SVGs carry no dates and a fixed hash salt: identical too.
    for svg in sorted((built[0] / "figures").glob("*.svg")):
        assert (again / "figures" / svg.name).read_bytes() == svg.read_bytes(), svg.name


def test_other_seed_other_summary(built: tuple[Path, dict[str, Any], str], tmp_path: Path) -> None:
    # The determinism test above could pass with a report that ignores the seed.
    cfg = PaperConfig.quick_config(runs=RUNS, seed=SEED + 1)
    other = build_report(cfg, tmp_path / "other").parent
    a = json.loads((built[0] / "summary.json").read_text(encoding="utf-8"))
    b = json.loads((other / "summary.json").read_text(encoding="utf-8"))
    ha = res(a, "c")["schemes"]["improved"]["heading"]["rms_arcsec"]
    hb = res(b, "c")["schemes"]["improved"]["heading"]["rms_arcsec"]
    assert ha != hb
    # The deterministic parts do not depend on the seed.
    assert (
        res(a, "c")["schemes"]["improved"]["off"]["deterministic_arcsec"]
        == (res(b, "c")["schemes"]["improved"]["off"]["deterministic_arcsec"])
    )


def test_failure_leaves_no_report(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    def boom(ctx: Any) -> Any:
        raise RuntimeError("simulated failure in section d")

    monkeypatch.setattr(report_mod.turntable, "run", boom)
    out = tmp_path / "report"
    with pytest.raises(RuntimeError, match="section d"):
        build_report(PaperConfig.quick_config(runs=2), out)
    assert list(tmp_path.iterdir()) == []


def test_failure_keeps_the_earlier_report(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    # The first section fails: the test above already fails one half-way through (section d),
    # so this one need not pay for the sections before the failure.
    out = tmp_path / "report"
    out.mkdir()
    (out / "index.html").write_text("earlier report\n")
    monkeypatch.setattr(report_mod.modulation, "run", lambda ctx: 1 / 0)
    with pytest.raises(ZeroDivisionError):
        build_report(PaperConfig.quick_config(runs=2), out)
    assert [p.name for p in tmp_path.iterdir()] == ["report"]
    assert (out / "index.html").read_text() == "earlier report\n"


def test_cli_refuses_a_directory_of_other_files(tmp_path: Path, cli: Any) -> None:
    busy = tmp_path / "busy"
    busy.mkdir()
    (busy / "notes.txt").write_text("keep me\n")
    run = cli("paper", "--out", busy, "--runs", "2", "--quick")
    assert_user_error(run, str(busy), "expected an empty directory or an earlier report")
    assert [p.name for p in busy.iterdir()] == ["notes.txt"]
    assert [p.name for p in tmp_path.iterdir()] == ["busy"]


def test_cli_refuses_bad_counts(tmp_path: Path, cli: Any) -> None:
    assert_user_error(cli("paper", "--out", tmp_path / "r", "--runs", "1"), "--runs")
    assert_user_error(cli("paper", "--out", tmp_path / "r", "--seed", "-3"), "--seed")
    f = tmp_path / "file"
    f.write_text("x")
    assert_user_error(cli("paper", "--out", f, "--runs", "2", "--quick"), "--out")
    assert [p.name for p in tmp_path.iterdir()] == ["file"]


def test_cli_final_line_names_the_report(built_run: tuple[Path, dict[str, Any], str, str]) -> None:
    # The module's report was built through the command line: its last stdout line.
    out, _, _, printed = built_run
    assert printed.strip().splitlines()[-1] == f"report: {out / 'index.html'}"


def _cos2_closed_form(rate_dps: float, dwell_s: float) -> tuple[float, float]:
    """<cos 2 theta> over a period of (b)/(c) and the period, s (docs/theory.md §3.6).

    Per 180 deg move: cruise -sin(2 theta_a)/w, the two acceleration phases
    2 int_0^{t_a} cos(alpha tau^2) d tau (Simpson on 2001 points: error ~1e-14 s).
    """
    w = rate_dps * u.DEG_PER_S
    alpha = 1.4 / 1.4043
    ta = w / alpha
    theta_a = w**2 / (2.0 * alpha)
    tau = np.linspace(0.0, ta, 2001)
    f = np.cos(alpha * tau**2)
    h = tau[1] - tau[0]
    simpson = h / 3.0 * (f[0] + f[-1] + 4.0 * f[1:-1:2].sum() + 2.0 * f[2:-1:2].sum())
    per_move = 2.0 * simpson - math.sin(2.0 * theta_a) / w
    period = 4.0 * (math.pi / w + w / alpha + dwell_s)
    return 4.0 * (dwell_s + per_move) / period, period


def test_eq15_average_against_a_numerical_period_average(
    built: tuple[Path, dict[str, Any], str],
) -> None:
    from rotalign.paper.common import PaperConfig
    from rotalign.paper.modulation import scheme_spec
    from rotalign.schemes import build_scheme

    b = res(built[1], "a")["equations"]["eq15"]["earth_rate_block"]
    # <cos 2 theta> from the closed form of the schedule (independent of the core): 7 digits.
    c2, period = _cos2_closed_form(18.0, 1.0)
    # summary.json keeps 7 significant digits: 5e-7 relative at most.
    assert b["period_s"] == pytest.approx(period, rel=1e-6)
    assert b["mean_cos2"] == pytest.approx(c2, rel=1e-5)
    assert c2 == pytest.approx(0.1162, abs=5e-5)
    # The average of Rz(theta) M Rz(theta)^T over one period of (c), by the trapezoid rule on
    # theta(t) at 1 ms (the integrand is smooth between the schedule's corners: error ~dt^2,
    # below 1e-5" here), for M = [[0, 10"], [5", 0]].
    sch = build_scheme(scheme_spec("improved", PaperConfig()), duration_s=480.0)
    t = np.linspace(0.0, sch.period, int(round(sch.period / 1e-3)) + 1)
    th = sch.theta(t)
    d1, d2 = b["delta_1_arcsec"], b["delta_2_arcsec"]
    m = np.array([[0.0, d1], [d2, 0.0]])
    c, s = np.cos(th), np.sin(th)
    r = np.array([[c, -s], [s, c]])  # (2, 2, m)
    rmr = np.einsum("ijk,jl,mlk->imk", r, m, r)
    avg = np.trapezoid(rmr, t, axis=2) / (t[-1] - t[0])
    assert avg[0, 1] == pytest.approx(b["upper_arcsec"], abs=1e-4)
    assert avg[1, 0] == pytest.approx(b["lower_arcsec"], abs=1e-4)
    assert abs(avg[0, 0]) < 1e-6 and abs(avg[1, 1]) < 1e-6
    # docs/theory.md §3.6 check values: +3.37" and -1.63", against the paper's 7.72" on both.
    assert avg[0, 1] == pytest.approx(3.37, abs=0.005)
    assert avg[1, 0] == pytest.approx(-1.63, abs=0.005)
    assert b["paper_arcsec"] == pytest.approx(7.5 + 2.0 * 5.0 / period, rel=1e-6)
    # The symmetric coefficient is about 2 (d1 + d2) T_s / T: 4 T_s / T is the dwells' share.
    assert b["four_ts_over_t"] == pytest.approx(4.0 / period, rel=1e-6)


def test_paper_literal_monte_carlo_readings(built: tuple[Path, dict[str, Any], str]) -> None:
    from rotalign.paper import stats

    lit = res(built[1], "c")["paper_literal"]
    assert lit["runs"] == 10 and lit["turn_on_spread"] == 0.0 and lit["encoder"] == "off"
    n = lit["runs"]
    lo, hi = chi_ratio_band(n - 1, 0.99)
    for name in ("two-position", "improved"):
        s = lit["schemes"][name]
        # Fixed biases: the runs scatter only by the white noise the filter's sigma describes
        # (docs/theory.md §1.3): std/sigma in the 99 % chi-square band of n - 1 = 9 dof, the
        # mean within 3.29 standard errors (99.9 %) of the noise-free run's mu.
        assert lo < s["std_arcsec"] / s["filter_sigma_arcsec"] < hi, s
        assert abs(s["mean_arcsec"] - s["mu_arcsec"]) < Z999 * s["sigma_arcsec"] / math.sqrt(n)
        # The readings are the closed-form probabilities of the stated model.
        assert s["p_std_below"] == pytest.approx(
            stats.chi2_cdf((n - 1) * (s["paper_arcsec"] / s["sigma_arcsec"]) ** 2, n - 1)
        )
    imp, tp = lit["schemes"]["improved"], lit["schemes"]["two-position"]
    # sigma is the filter's 53.5" / 59.1" (3 %, docs/theory.md §7), so P(s <= 45") is
    # P(χ²₉ <= 9 (45/53.5)²) = 0.30 (0.27-0.33 over the 3 %) and P(s <= 30") = 0.015
    # (0.012-0.018): 45" as a std is consistent with the asymmetry, 30" is improbable.
    assert 0.26 < imp["p_std_below"] < 0.34 and imp["as_std"] == "consistent"
    assert 0.011 < tp["p_std_below"] < 0.019 and tp["as_std"] == "improbable"
    # As an RMS: with the asymmetry mu ~ -97" (docs/theory.md §4), so RMS ~ 111" and 45" is
    # improbable; without it (mu within a few arcsec) it is consistent.
    assert imp["mu_arcsec"] == pytest.approx(-97.0, rel=0.10)
    assert abs(imp["mu_without_axis_asymmetry_arcsec"]) < 5.0
    assert imp["as_rms"] == "improbable" and imp["p_rms_below"] < 1e-4
    assert imp["as_rms_without_axis_asymmetry"] == "consistent"
    # Static: bias-limited mu (docs/theory.md §1.2, -444" with every term). sigma is the std s
    # of the same 10 runs, so the paper's std against ours is a ratio of two sample variances:
    # P(paper's std <= 120") = P(F(9, 9) <= (120/s)^2), the reference from SciPy. As an RMS,
    # even with sigma at its upper 97.5 % limit s sqrt(9 / chi2_{0.025, 9}), mu = -444" puts
    # an RMS of 120" far in the lower tail.
    from scipy import stats as sps

    st = lit["schemes"]["static"]
    assert st["mu_arcsec"] == pytest.approx(-444.0, rel=0.10)
    ref = sps.f.cdf((120.0 / st["std_arcsec"]) ** 2, n - 1, n - 1)
    assert st["p_std_below"] == pytest.approx(ref, rel=1e-6)
    assert st["sigma_for_rms_arcsec"] == pytest.approx(
        st["std_arcsec"] * math.sqrt((n - 1) / sps.chi2.ppf(0.025, n - 1)), rel=1e-6
    )
    assert st["as_rms"] == "improbable" and st["p_rms_below"] < 1e-4


def test_report_front_matter(built: tuple[Path, dict[str, Any], str]) -> None:
    out, summary, page = built
    # The verdicts first, then the contents (no doubled "a. a."), the schemes figure and the
    # appendix; long tables folded into <details>.
    assert page.index('id="summary"') < page.index("<h3>Contents</h3>") < page.index("<main>")
    assert "a. a." not in page and 'type="a"' not in page
    assert 'id="fig-schemes"' in page and (out / "figures" / "schemes.png").exists()
    assert 'id="appendix"' in page and "docs/theory.md §3.6" in page
    assert page.count("<details>") >= 2
    verdicts = {v["claim"]: v for v in summary["verdicts"]}
    assert any("45" in k for k in verdicts) and any("eq. 15" in k for k in verdicts)
    assert {a["topic"] for a in summary["assumptions"]} >= {
        "latitude",
        "asymmetry convention",
        "time-varying drift",
        "accelerometers",
    }
    # The two-position timing of the schemes figure: the move centred in the window.
    tim = summary["schemes_timing"]
    assert (tim["move_start_s"] + tim["move_end_s"]) / 2.0 == pytest.approx(T / 2.0, abs=0.2)
    # Section f's static decomposition adds up to section a's static total.
    f = res(summary, "f")["static_decomposition_arcsec"]
    total = res(summary, "a")["schemes"]["static"]["heading_arcsec"]
    assert sum(f.values()) == pytest.approx(total, abs=1e-3)
    assert f["gyro ramp"] == pytest.approx(-72.0, abs=2.0)  # not the held value's -89"
    assert f["misalignment x Earth rate"] == pytest.approx(-18.5, abs=1.0)


def test_repository_cites_only_itself() -> None:
    # The physics notes outside the repository must not be cited: every "theory.md" is the
    # project's docs/theory.md, and nothing names design.md or the shared directory.
    root = Path(__file__).resolve().parent.parent
    bad = []
    for path in [*root.glob("*.md"), *root.glob("docs/*.md")] + [
        p
        for d in ("python", "tests", "crates", "bench")
        for p in (root / d).rglob("*")
        if p.suffix in (".py", ".rs", ".md", ".toml")
        and "target" not in p.parts
        and p != Path(__file__).resolve()  # this test spells the patterns out
    ]:
        for i, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
            # theory.py ships docs/theory.md as package data (the symlink theory.md beside it);
            # a quoted "theory.md" is that copy's file name in the report folder.
            shipped = path.name in ("theory.md", "theory.py")
            if (re.search(r"(?<!docs/)(?<![\"`])theory\.md", line) and not shipped) or re.search(
                r"design\.md|/work/shared|\.\./shared|theory §", line
            ):
                bad.append(f"{path.relative_to(root)}:{i}: {line.strip()}")
    assert bad == []


# --- The verdict table, section e, the statistics, the links (issue 16) --------------------

#: Every claim of the paper, by its number: the abstract, eqs. 2/5/9/12/15/22, figs. 2-6, table
#: 1 (its std and "better than 15″"), §2's rate and reversal time, and the conclusions.
CLAIMS = {
    "abstract",
    "eq2",
    "eq5",
    "eq9",
    "eq12",
    "eq15",
    "eq22",
    "fig2-ideal",
    "fig2-constant",
    "fig2-ramp",
    "fig3-scale",
    "fig3-asymmetry",
    "fig4",
    "fig5",
    "fig6-static",
    "fig6-two-position",
    "fig6-improved",
    "table1-std",
    "table1-15",
    "sec2-rate",
    "sec2-reversal",
    "sec2-warmup",
    "concl-two-position",
    "concl-static",
    "concl-c-vs-b",
    "concl-convergence",
}

# A number as prose prints it; references to the paper's own numbering are stripped first.
_NUM = re.compile(r"(?<![\w.])[+\-−]?\d+(?:\.\d+)?(?:e[+\-]?\d+)?")
_REF = re.compile(
    r"(eqs?\.|figs?\.|table|§)\s?\d+(?:\.\d+)*(?:[,/]\s?\d+)*|\(\d+\)|[kδε]′?[₀-₉]|χ²|T_s|Rz|"
    r"0\.01·e\^\(−t/300 s\)|0\.0005 °/√h|\d+-state|30′|30″|1σ|±"
)


def _tokens(text: str) -> list[str]:
    return _NUM.findall(_REF.sub(" ", text))


def _leaves(obj: Any) -> list[float]:
    if isinstance(obj, dict):
        return [x for v in obj.values() for x in _leaves(v)]
    if isinstance(obj, list):
        return [x for v in obj for x in _leaves(v)]
    if isinstance(obj, bool):
        return []
    if isinstance(obj, (int, float)):
        return [float(obj)]
    return []


def _printed(token: str, values: list[float]) -> bool:
    # The token is a printed rounding of some value: within half a unit of its last digit
    # (or of its last significant digit, for "e" and "g" formats), magnitudes compared.
    t = token.replace("−", "-")
    x = abs(float(t))
    mant = t.split("e")[0]
    dec = len(mant.split(".")[1]) if "." in mant else 0
    scale = 10.0 ** int(t.split("e")[1]) if "e" in t else 1.0
    tol = 0.5 * 10.0**-dec * scale * 1.0001
    if x > 0 and dec == 0 and "e" not in t:
        tol = max(tol, 0.5)
    return any(abs(abs(v) - x) <= tol for v in values)


def test_verdict_table_lists_every_claim(built: tuple[Path, dict[str, Any], str]) -> None:
    rows = built[1]["verdicts"]
    ids = [r["id"] for r in rows]
    assert set(ids) == CLAIMS and len(ids) == len(CLAIMS)
    for r in rows:
        # Each names its rule and what it rests on: a closed form or rotalign's filter.
        assert r["rule"] and r["basis"] and r["verdict"]
        assert "closed form" in r["basis"] or "rotalign's 12-state filter" in r["basis"], r
        assert "paper's filter" not in json.dumps(r, ensure_ascii=False)
    # Two-position's "30.0′" is an unknown misprint, both readings tested.
    tp = next(r for r in rows if r["id"] == "fig6-two-position")
    assert "misprint" in tp["verdict"] and "1800" in tp["evidence"] and '30"' in tp["evidence"]
    # Table 1's "better than 15″": the paper's own rows, recounted here: 7 of 24, the largest
    # 24.5″ (0.0068 deg of installation 2 at 45 deg).
    from rotalign.paper.turntable import PAPER_TABLE1

    heads = [abs(p[4]) * 3600.0 for p in PAPER_TABLE1]
    t15 = next(r for r in rows if r["id"] == "table1-15")
    assert t15["values"]["over"] == sum(h > 15.0 for h in heads) == 7
    assert t15["values"]["largest"] == pytest.approx(max(heads)) and max(heads) == pytest.approx(
        24.48
    )
    assert t15["verdict"] == "false as printed"
    # The page shows the table with every claim.
    page = built[2]
    table = page[
        page.index('class="verdicts"') : page.index("</table>", page.index('class="verdicts"'))
    ]
    assert table.count("<tr>") == len(CLAIMS) + 1


def test_every_number_in_the_verdicts_is_a_summary_field(
    built: tuple[Path, dict[str, Any], str],
) -> None:
    # Every number the verdict rows print is one of the row's recorded values (a field of
    # summary.json), printed with rounding; and section e's notes print only its analysis.
    for r in built[1]["verdicts"]:
        vals = _leaves(r["values"])
        for field in ("claim", "verdict", "evidence"):
            for tok in _tokens(r[field]):
                assert _printed(tok, vals), (r["id"], field, tok, r[field])
    # The check can fail: a number no value explains is caught.
    assert not _printed("12.3", [12.0, 12.4])
    e = built[1]["sections"]["e"]
    vals = _leaves(e["results"]["analysis"]) + [0.05, 1.0, 95.0, 18.0]
    for note in e["notes"]:
        for tok in _tokens(note):
            assert _printed(tok, vals), (tok, note)


def _sections(summary: dict[str, Any]) -> dict[str, Any]:
    import copy

    from rotalign.paper.common import Section

    return {
        k: Section(key=k, title="", lead="", summary=copy.deepcopy(v["results"]))
        for k, v in summary["sections"].items()
    }


def _set(d: dict[str, Any], path: str, value: Any) -> None:
    keys = path.split("/")
    for k in keys[:-1]:
        d = d[k]
    d[keys[-1]] = value


# One perturbation per claim that must move its verdict: no verdict is written in advance.
_NOT_PAIR = {"ratio": 1.0, "ratio_ci": [0.8, 1.2], "p_two_sided": 0.5, "runs": 20, "t": 0.0}
PERTURB: dict[str, list[tuple[str, str, Any]]] = {
    "abstract": [("c", "schemes/improved/off/noise_bound_arcsec", 20.0)],
    "eq2": [("a", "equations/eq2/period_mean_b_dph", [1e-3, 1e-3, 0.02])],
    "eq5": [("a", "equations/eq5/closed_form_mean_b_dph", [1.0, 1.0])],
    "eq9": [("a", "equations/eq9/rotation_axis_heading_arcsec/improved", 30.0)],
    "eq12": [("a", "equations/eq12/equivalent_vertical_drift_dph", 0.0)],
    "eq15": [
        ("a", "equations/eq15/earth_rate_block/upper_arcsec", 7.720943),
        ("a", "equations/eq15/earth_rate_block/lower_arcsec", 7.720943),
    ],
    "eq22": [("a", "equations/eq22/schemes/improved/effective_arw_x_dpsh", 0.001)],
    "fig2-ideal": [("b", "cases/ideal/off/final_error_arcsec", 5.0)],
    "fig2-constant": [("b", "cases/constant/off/final_error_arcsec", 0.5)],
    "fig2-ramp": [("b", "cases/ramp/off/final_error_arcsec", 9.0)],
    "fig3-scale": [("b", "cases/scale/off/max_abs_error_second_half_arcsec", 30.0)],
    "fig3-asymmetry": [("b", "cases/asymmetry/off/final_error_arcsec", 0.5)],
    "fig4": [("b", "cases/misalignment/off/final_error_arcsec", 3.0)],
    "fig5": [("b", "arw_paper_10_arcsec/p_one_run_abs_below", 0.999)],
    "fig6-static": [("c", "paper_literal/schemes/static/p_rms_below", 0.5)],
    "fig6-two-position": [("c", "paper_literal/schemes/two-position/p_std_below", 0.5)],
    "fig6-improved": [("c", "paper_literal/schemes/improved/p_rms_below", 0.5)],
    "table1-std": [("d", "paper_heading_sigma_interval_95_arcsec", [50.0, 90.0])],
    "table1-15": [("d", "paper_rows_over_bound", 0)],
    "sec2-rate": [("e", "analysis/off/paper_vs_optimum", {**_NOT_PAIR, "p_two_sided": 1e-3})],
    "sec2-reversal": [("a", "schemes/improved/schedule/accel_time_s", 0.175)],
    "sec2-warmup": [("c", "slow_drift/cases/warmup/heading_arcsec/improved", -500.0)],
    "concl-two-position": [("c", "paired/improved_vs_two-position_off", _NOT_PAIR)],
    "concl-static": [("c", "paired/improved_vs_static_off", _NOT_PAIR)],
    "concl-c-vs-b": [
        ("c", "paired/improved_vs_typical_off", {**_NOT_PAIR, "p_two_sided": 1e-3, "ratio": 0.8})
    ],
    "concl-convergence": [
        ("c", "convergence/static/settle_s", 479.0),
        ("c", "convergence/two-position/settle_s", 479.0),
        ("c", "convergence/improved/settle_s", 100.0),
    ],
}


def test_no_verdict_is_written_in_advance(built: tuple[Path, dict[str, Any], str]) -> None:
    from rotalign.paper import verdicts

    assert set(PERTURB) == CLAIMS
    before = {r["id"]: r["verdict"] for r in built[1]["verdicts"]}
    # The rows rebuilt from summary.json alone are the rows the report printed.
    assert {r["id"]: r["verdict"] for r in verdicts.verdict_rows(_sections(built[1]))} == before
    for ident, changes in PERTURB.items():
        secs = _sections(built[1])
        for key, path, value in changes:
            _set(secs[key].summary, path, value)
        after = {r["id"]: r["verdict"] for r in verdicts.verdict_rows(secs)}
        assert after[ident] != before[ident], (ident, before[ident])


def test_verdict_rules() -> None:
    from rotalign.paper import verdicts as v

    assert v.within(1.0, -0.9) == "reproduced" and v.within(1.0, -11.4) == "not reproduced"
    assert v.about(3.0, -1.1) == "smaller than claimed" and v.about(3.0, 2.0) == "reproduced"
    assert v.about(3.0, 7.0) == "larger than claimed"
    assert v.by_tail(0.015) == "improbable" and v.by_tail(0.3) == "consistent"
    assert v.by_tail(0.99) == "improbable"
    assert v.by_pair({"p_two_sided": 0.01, "ratio": 1.9}) == "reversed"
    assert v.by_pair({"p_two_sided": 0.01, "ratio": 0.5}) == "supported"
    assert v.by_pair({"p_two_sided": 0.2, "ratio": 0.5}) == "not resolved"


def test_tradeoff_is_a_paired_monte_carlo(built: tuple[Path, dict[str, Any], str]) -> None:
    # Section e: sweep_runs runs per grid point on the same seeds. The RMS of each point is
    # the RMS of its stored errors; the points tied with the best are those a paired t-test
    # of squared errors (SciPy's ttest_rel on e², an independent implementation) cannot tell
    # apart at 5 %; the optimum is called an edge point exactly when it is one.
    from scipy import stats as sps

    e = res(built[1], "e")
    n = e["runs_per_point"]
    assert n == PaperConfig.quick_config().sweep_runs and e["common_random_numbers"]
    rates, dwells = e["rates_dps"], e["dwells_s"]
    for mode in ("off", "heading"):
        g, an = e["grid"][mode], e["analysis"][mode]
        err = np.asarray(g["errors_by_seed_arcsec"])
        assert err.shape == (len(rates), len(dwells), n)
        rms = np.sqrt(np.mean(err**2, axis=2))
        assert np.allclose(rms, np.asarray(g["rms_arcsec"]), rtol=1e-6)
        bi, bj = an["optimum_index"]
        assert (bi, bj) == np.unravel_index(int(np.argmin(rms)), rms.shape)
        tied = set()
        for i in range(len(rates)):
            for j in range(len(dwells)):
                if (i, j) != (bi, bj):
                    p = sps.ttest_rel(err[i, j] ** 2, err[bi, bj] ** 2).pvalue
                    assert an["p_vs_optimum"][i][j] == pytest.approx(p, rel=1e-5, abs=1e-9)
                    if p >= 0.05:
                        tied.add((i, j))
        assert {tuple(t) for t in an["indistinguishable_from_optimum"]} == tied
        edge = bi in (0, len(rates) - 1) or bj in (0, len(dwells) - 1)
        assert bool(an["edge_side"]) == edge
    notes = built[1]["sections"]["e"]["notes"]
    for note, mode in zip(notes, ("off", "heading"), strict=True):
        assert ("edge" in note) == bool(e["analysis"][mode]["edge_side"])
        assert "No sharp optimum" not in note
    # With the aid the deterministic part is a few arcsec: each point's RMS/sigma lies in the
    # 99.9 % chi-square band of n runs (6 points: a false failure below 1 %).
    lo, hi = chi_ratio_band(n, 0.999)
    g = e["grid"]["heading"]
    ratio = np.asarray(g["rms_arcsec"]) / np.asarray(g["sigma_arcsec"])
    assert np.all((lo < ratio) & (ratio < hi)), ratio


def test_turntable_intervals(built: tuple[Path, dict[str, Any], str]) -> None:
    # The sigma behind a 24-row std of 12.5": 12.5 sqrt(23 / chi2_q) with the tabulated
    # chi-square quantiles of 23 dof, 38.076 (97.5 %) and 11.689 (2.5 %): 9.71-17.53".
    d = res(built[1], "d")
    lo, hi = d["paper_heading_sigma_interval_95_arcsec"]
    assert lo == pytest.approx(12.5 * math.sqrt(23 / 38.076), rel=1e-3)
    assert hi == pytest.approx(12.5 * math.sqrt(23 / 11.689), rel=1e-3)
    # The ARW is proportional to the bound: 0.001 deg/sqrt(h) x sigma / 49.0".
    a_lo, a_hi = d["arw_for_paper_heading_interval_95_dpsh"]
    assert a_lo == pytest.approx(0.001 * lo / BOUND, rel=1e-4)
    assert a_hi == pytest.approx(0.001 * hi / BOUND, rel=1e-4)
    # The paper's printed std is the plain std of its rows, not the demeaned one.
    assert d["paper_std_recomputed_arcsec"][2] == pytest.approx(12.5, abs=0.05)
    assert abs(d["paper_std_installation_means_removed_arcsec"]["heading"] - 12.5) > 0.3
    # Without the aid each row carries the asymmetry's -97" (docs/theory.md §4, 10 %) in common.
    assert d["aid_off"]["heading_mean_arcsec"] == pytest.approx(-97.0, rel=0.3)


def test_static_decomposition_is_labelled(built: tuple[Path, dict[str, Any], str]) -> None:
    # Section f: the closed-form prediction (section a) beside one filter run per term. The
    # constant drift alone through the filter: -eps_E/(Omega cos L) = -357.5" plus the
    # vertical lag of a few arcsec (docs/theory.md §1.2, §2.2: within 5 %).
    f = res(built[1], "f")
    assert "prediction" in f["static_decomposition_is"]
    runs, pred = f["static_filter_run_per_term_arcsec"], f["static_decomposition_arcsec"]
    assert runs["gyro bias (constant)"] == pytest.approx(-357.5, rel=0.05)
    # The prediction (the modulation analysis' model of the filter) and the filter runs agree
    # to the 10 % docs/theory.md §7.1 quotes for deterministic single-factor tests.
    for k, v in runs.items():
        assert v == pytest.approx(pred[k], rel=0.10, abs=0.5), k


def test_links_resolve_inside_the_report(built: tuple[Path, dict[str, Any], str]) -> None:
    from html.parser import HTMLParser

    out = built[0]

    class Links(HTMLParser):
        def __init__(self) -> None:
            super().__init__()
            self.links: list[str] = []
            self.ids: set[str] = set()

        def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
            a = dict(attrs)
            if a.get("id"):
                self.ids.add(str(a["id"]))
            for k in ("href", "src"):
                if a.get(k) and not str(a[k]).startswith("data:"):
                    self.links.append(str(a[k]))

    pages = {}
    for name in ("index.html", "theory.html"):
        p = Links()
        p.feed((out / name).read_text(encoding="utf-8"))
        pages[name] = p
    checked = 0
    for name, p in pages.items():
        for link in p.links:
            target, _, frag = link.partition("#")
            target = target or name
            assert "://" not in link and not target.startswith("/"), link
            assert (out / target).is_file(), (name, link)
            if frag:
                assert frag in pages[target].ids, (name, link)
            checked += 1
    assert checked > 20
    # Every theory citation of the page is a link into the rendered notes, §7.2 included.
    page = re.sub(r'alt="[^"]*"', "", built[2])
    assert page.count("docs/theory.md §") == page.count('">docs/theory.md §')
    assert 'href="theory.html#s7-2"' in page or 'href="theory.html#s7"' in page
    assert (out / "theory.md").read_text(encoding="utf-8") == (
        Path(__file__).resolve().parents[1] / "docs" / "theory.md"
    ).read_text(encoding="utf-8")


def test_scheme_colours_are_one_mapping(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    # Every line or bar labelled with a scheme in the report's figures carries that scheme's
    # one colour (the a_residual and schemes figures used different cycles before).
    from matplotlib.colors import to_hex

    from rotalign.paper import frontmatter, modulation
    from rotalign.paper.common import SCHEME_COLORS, SCHEMES, Context

    labels = {lab: name for name, lab in SCHEMES} | {lab: name for name, lab in frontmatter._SHOWN}
    figs: list[Any] = []
    for mod in (modulation, frontmatter):
        monkeypatch.setattr(mod, "save_figure", lambda fig, stem, d: figs.append(fig))
    ctx = Context(PaperConfig.quick_config(), tmp_path)
    modulation._fig_residual(ctx)
    frontmatter.scheme_figure(ctx)
    seen = 0
    for fig in figs:
        for ax in fig.axes:
            for art in [*ax.get_lines(), *ax.patches]:
                name = labels.get(art.get_label())
                if name is None:
                    continue
                col = art.get_color() if hasattr(art, "get_color") else art.get_facecolor()
                assert to_hex(col) == to_hex(SCHEME_COLORS[name]), (art.get_label(), col)
                seen += 1
    assert seen >= 6


def test_theory_agrees_with_the_report(built: tuple[Path, dict[str, Any], str]) -> None:
    # docs/theory.md quotes the filter's numbers rounded; they must be this run's (the
    # deterministic slow-drift runs and the static sigma do not depend on the seed), and its
    # 90 % bands for 10 runs must be the chi-square quantiles (SciPy): the std's 9 dof, the
    # RMS's 10.
    from scipy import stats as sps

    text = (Path(__file__).resolve().parents[1] / "docs" / "theory.md").read_text(encoding="utf-8")
    row = next(ln for ln in text.splitlines() if ln.startswith("| warm-up 0.01"))
    cells = [c.strip().rstrip('"').replace("−", "-") for c in row.split("|")[2:4]]
    slow = res(built[1], "c")["slow_drift"]["cases"]
    warm = slow["warmup"]["heading_arcsec"]
    assert float(cells[0]) == pytest.approx(warm["static"], abs=0.5)
    assert float(cells[1]) == pytest.approx(warm["two-position"], abs=0.5)
    row = next(
        ln
        for ln in text.splitlines()
        if ln.startswith("| ramp 0 → 0.005 °/h over 200 s, held, horizontal")
    )
    cells = [c.strip().rstrip('"').replace("−", "-") for c in row.split("|")[2:4]]
    assert float(cells[0]) == pytest.approx(slow["ramp"]["heading_arcsec"]["static"], abs=0.5)
    assert float(cells[1]) == pytest.approx(
        slow["ramp"]["heading_arcsec"]["two-position"], abs=0.05
    )
    static = res(built[1], "c")["schemes"]["static"]["off"]["sigma_arcsec"]
    assert f'static | {static:.0f}"' in text
    for dof, label in (
        (9, "[{:.2f}, {:.2f}] at 90 % for n = 10;"),
        (10, "[{:.2f}, {:.2f}] at 90 %"),
    ):
        lo, hi = (math.sqrt(sps.chi2.ppf(p, dof) / dof) for p in (0.05, 0.95))
        assert label.format(lo, hi) in text, (dof, lo, hi)


def test_section_f_carries_the_verdicts(built: tuple[Path, dict[str, Any], str]) -> None:
    # Every row of section f's comparison (figs. 2-4 included) carries its claim's verdict
    # from the summary table, and the 18 deg/s row reads section e's Monte Carlo.
    verdict = {r["id"]: r["verdict"] for r in built[1]["verdicts"]}
    rows = res(built[1], "f")["rows"]
    assert len(rows) >= 19
    for r in rows:
        assert r["verdict"] == verdict[r["claim_id"]], r
    assert {"fig2-constant", "fig2-ramp", "fig3-scale", "fig4"} <= {r["claim_id"] for r in rows}
    rate = next(r for r in rows if r["claim_id"] == "sec2-rate")
    e = res(built[1], "e")["analysis"]["off"]["paper_point"]
    assert f'{e["rms_arcsec"]:.1f}"' in rate["ours"]
