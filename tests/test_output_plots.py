"""Figures: files written (PNG and SVG), axes labelled, the result's data drawn."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import rotalign
from rotalign.plots import alignment_figures, montecarlo_figures, save_figures


@pytest.fixture(scope="module")
def log() -> rotalign.ImuLog:
    return rotalign.simulate(
        "improved", lat_deg=39.9, heading_deg=30.0, rate_hz=20.0, duration_s=60.0, seed=6
    )


def test_align_plot_writes_png_and_svg(cli, log, tmp_path: Path) -> None:
    path = tmp_path / "l.csv"
    rotalign.write_log(path, log)
    r = cli("align", path, "--lat-deg", "39.9", "--plot", tmp_path / "figs")
    assert r.rc == 0, r.err
    for name in ("attitude", "innovations", "sensor_errors"):
        assert (tmp_path / "figs" / f"{name}.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        svg = (tmp_path / "figs" / f"{name}.svg").read_text()
        assert svg.lstrip().startswith("<?xml") and "<svg" in svg


def test_attitude_figure_draws_the_error_against_the_truth(log) -> None:
    res = rotalign.align(log, lat_deg=39.9)
    truth = (30.0, 0.0, 0.0)
    figs = alignment_figures(res, log.theta, log.t, truth)
    axes = figs["attitude"].axes
    assert [a.get_ylabel() for a in axes] == [
        "heading error (arcsec)",
        "pitch error (arcsec)",
        "roll error (arcsec)",
    ]
    assert axes[-1].get_xlabel() == "time (s)"
    # The last point of the heading curve is the final carrier heading minus the truth.
    x, y = axes[0].get_lines()[0].get_data()
    np.testing.assert_array_equal(x, res.history.t_s)
    assert y[-1] == pytest.approx((res.carrier.heading_deg - 30.0) * 3600.0, abs=1e-3)
    # The +-1-sigma band spans exactly the filter's heading sigma at each record.
    band = axes[0].collections[0].get_paths()[0].vertices
    assert band[:, 1].max() == pytest.approx(res.history.sigma_arcsec[:, 0].max())


def test_save_figures_writes_both_formats(log, tmp_path: Path) -> None:
    figs = alignment_figures(rotalign.align(log, lat_deg=39.9))
    paths = save_figures(figs, tmp_path)
    assert sorted(p.name for p in paths) == sorted(
        f"{n}.{e}" for n in ("attitude", "innovations", "sensor_errors") for e in ("png", "svg")
    )


def test_innovation_and_sensor_figures(log) -> None:
    res = rotalign.align(log, lat_deg=39.9)
    figs = alignment_figures(res)
    inn = figs["innovations"].axes
    assert inn[0].get_ylabel() == "zero-velocity innovation (mm/s)"
    assert inn[1].get_ylabel() == "encoder innovation (arcsec)"
    lines = inn[0].get_lines()
    dv_mm_s = 1e3 * res.history.innovation_velocity_mps[:, 0]
    np.testing.assert_allclose(lines[0].get_ydata(), dv_mm_s)
    # The drawn bound is 3 sigma of each innovation, h P h^T + r: never below 3 sigma of the
    # zero-velocity measurement itself (3 mm/s at 1 mm/s), and the history's own sigma.
    band = np.asarray(lines[1].get_ydata())
    np.testing.assert_allclose(band, 3e3 * res.history.innovation_velocity_sigma_mps[:, 0])
    assert band.min() >= 3.0 * (1 - 1e-9)
    np.testing.assert_allclose(lines[2].get_ydata(), -band)
    sens = figs["sensor_errors"].axes
    assert [a.get_ylabel() for a in sens] == list(res.estimates)
    _, y = sens[0].get_lines()[0].get_data()
    np.testing.assert_allclose(y, res.estimates["gyro_bias_dph"]["value"])


def test_montecarlo_figure_draws_every_run_and_the_bound(cli, tmp_path: Path) -> None:
    mc = rotalign.monte_carlo("improved", runs=3, seed=2, duration_s=40.0, rate_hz=20.0)
    ax = montecarlo_figures(mc)["montecarlo"].axes
    assert [a.get_ylabel() for a in ax] == [
        "heading error (arcsec)",
        "pitch error (arcsec)",
        "roll error (arcsec)",
    ]
    lines = ax[0].get_lines()
    # 3 runs, then RMS, +sigma, -sigma, +bound, -bound.
    assert len(lines) == 3 + 5
    np.testing.assert_allclose(lines[0].get_ydata(), mc.history_error_arcsec[0, :, 0])
    np.testing.assert_allclose(lines[4].get_ydata(), mc.history_sigma_mean_arcsec()[:, 0])
    # The white-noise bound N/(Omega cos L sqrt(t)) at the window's end is the summary's.
    tb, yb = lines[6].get_data()
    assert tb[-1] == pytest.approx(40.0) and yb[-1] == pytest.approx(mc.noise_bound_arcsec)
    r = cli("montecarlo", "--runs", "2", "--duration-s", "40", "--imu-rate-hz", "20",
            "--plot", tmp_path / "mc")  # fmt: skip
    assert r.rc == 0, r.err
    assert (tmp_path / "mc" / "montecarlo.png").is_file()
    assert (tmp_path / "mc" / "montecarlo.svg").is_file()


def test_attitude_figure_without_encoder_draws_the_imu_angles_and_sigma(log) -> None:
    res = rotalign.align(log, lat_deg=39.9)
    ax = alignment_figures(res)["attitude"].axes  # no theta given: the IMU's own angles
    # The three angle axes first, then their twin 1-sigma axes.
    assert [a.get_ylabel() for a in ax[:3]] == ["heading (deg)", "pitch (deg)", "roll (deg)"]
    assert [a.get_ylabel() for a in ax[3:]] == ["1-sigma (arcsec)"] * 3
    heading = ax[0].get_lines()[0].get_ydata()
    np.testing.assert_array_equal(heading, res.history.attitude_deg[:, 0])
    np.testing.assert_array_equal(ax[3].get_lines()[0].get_ydata(), res.history.sigma_arcsec[:, 0])
