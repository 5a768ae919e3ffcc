"""Python API: short reprs with the data as attributes, DataFrames, top-level align/monte_carlo."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

import rotalign
from rotalign.align import AlignResult


@pytest.fixture(scope="module")
def log() -> rotalign.ImuLog:
    return rotalign.simulate(
        "improved", lat_deg=39.9, heading_deg=30.0, rate_hz=20.0, duration_s=60.0, seed=4
    )


@pytest.fixture(scope="module")
def result(log: rotalign.ImuLog) -> AlignResult:
    return rotalign.align(log, lat_deg=39.9, tuning="ideal")


def test_top_level_align_is_the_function_and_the_module(log, result) -> None:
    import rotalign.align as module

    same = module.align(log, lat_deg=39.9, tuning="ideal")
    # Same data, same configuration: a deterministic filter gives the identical answer.
    assert same.imu == result.imu
    assert rotalign.align.Tuning is module.Tuning
    assert callable(rotalign.monte_carlo)


def test_result_repr_is_short_and_says_the_heading(result: AlignResult) -> None:
    text = repr(result)
    assert len(text.splitlines()) <= 6 and len(text) < 800
    assert f"{result.carrier.heading_deg:.6f}" in text
    assert "array" not in text
    assert str(result) == text
    assert repr(result.history).startswith("AlignHistory(60 records")
    assert isinstance(result.history.attitude_deg, np.ndarray)  # the data stay attributes


def test_history_dataframe(result: AlignResult) -> None:
    df = result.history.to_dataframe()
    assert list(df.columns) == list(result.history.COLUMNS)
    assert len(df) == len(result.history.t_s)
    np.testing.assert_array_equal(df["heading_sigma_arcsec"], result.history.sigma_arcsec[:, 0])
    assert isinstance(df, pd.DataFrame)


def test_montecarlo_repr_and_dataframe() -> None:
    mc = rotalign.monte_carlo(
        "improved", runs=3, seed=5, duration_s=40.0, rate_hz=20.0, sensor="paper"
    )
    text = repr(mc)
    assert text.startswith("McResult(runs=3, seed=5") and len(text.splitlines()) <= 6
    df = mc.to_dataframe()
    assert len(df) == 3
    assert list(df["seed"]) == [int(s) for s in mc.seeds]
    np.testing.assert_array_equal(df["heading_error_arcsec"], mc.error_arcsec[:, 0])
    # The RMS in the repr is the RMS of the frame's column (sqrt of the mean square).
    rms = float(np.sqrt(np.mean(df["heading_error_arcsec"] ** 2)))
    assert f'RMS {rotalign.fmt.arcsec(rms)}"' in text
