"""Short views of results for the Python prompt: one-screen reprs and DataFrames.

``print(result)`` should answer "what heading, how sure" in a few lines; the arrays stay on the
object as attributes. ``to_dataframe()`` gives the history or the Monte Carlo runs as a pandas
DataFrame, one row per record or run, columns named with their units (pandas is optional:
``pip install rotalign[pandas]``).

API
---
align_result_repr(result), history_repr(history), montecarlo_repr(mc)
    The reprs the result classes use.
history_dataframe(history), montecarlo_dataframe(mc)
    The DataFrames.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, Protocol

import numpy as np

from rotalign import fmt

# The views read results through these shapes, not the result classes: align and montecarlo
# import the views, so the views must not import them back (no import circle).


class AttitudeResult(Protocol):
    """An attitude with 1-sigma (``rotalign.align.AttitudeResult``)."""

    @property
    def heading_deg(self) -> float: ...
    @property
    def heading_sigma_arcsec(self) -> float: ...
    @property
    def pitch_deg(self) -> float: ...
    @property
    def pitch_sigma_arcsec(self) -> float: ...
    @property
    def roll_deg(self) -> float: ...
    @property
    def roll_sigma_arcsec(self) -> float: ...


class AlignHistory(Protocol):
    """The filter history (``rotalign.align.AlignHistory``)."""

    @property
    def t_s(self) -> np.ndarray: ...

    @property
    def COLUMNS(self) -> tuple[str, ...]: ...  # noqa: N802 - the class's constant, read only

    def table(self) -> np.ndarray:
        """Return the history as one array in the order of ``COLUMNS``."""
        ...


class AlignResult(Protocol):
    """An alignment result (``rotalign.align.AlignResult``)."""

    @property
    def t_end_s(self) -> float: ...
    @property
    def imu(self) -> AttitudeResult: ...
    @property
    def carrier(self) -> AttitudeResult | None: ...
    @property
    def estimates(self) -> dict[str, Any]: ...
    @property
    def history(self) -> AlignHistory: ...
    @property
    def warnings(self) -> Sequence[Any]: ...


class McResult(Protocol):
    """A Monte Carlo result (``rotalign.montecarlo.McResult``)."""

    @property
    def runs(self) -> int: ...
    @property
    def config(self) -> dict[str, Any]: ...
    @property
    def noise_bound_arcsec(self) -> float: ...
    @property
    def seeds(self) -> np.ndarray: ...
    @property
    def error_arcsec(self) -> np.ndarray: ...
    @property
    def sigma_arcsec(self) -> np.ndarray: ...
    @property
    def carrier_error_arcsec(self) -> np.ndarray | None: ...

    def summary(self) -> dict[str, Any]:
        """Return the per-angle summary (``rms_arcsec``, ``sigma_arcsec``, ...)."""
        ...


__all__ = [
    "align_result_repr",
    "history_dataframe",
    "history_repr",
    "montecarlo_dataframe",
    "montecarlo_repr",
]


def _pandas() -> Any:
    try:
        import pandas as pd
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError(
            "to_dataframe() needs pandas: pip install pandas (or rotalign[pandas])"
        ) from e
    return pd


def _attitude(a: AttitudeResult) -> str:
    # Sigmas to 2 significant digits: a level sigma of 0.04" must not print as 0.0".
    return (
        f'heading {fmt.angle_deg(a.heading_deg)} deg +- {fmt.sig(a.heading_sigma_arcsec, 2)}", '
        f'pitch {fmt.angle_deg(a.pitch_deg)} deg +- {fmt.sig(a.pitch_sigma_arcsec, 2)}", '
        f'roll {fmt.angle_deg(a.roll_deg)} deg +- {fmt.sig(a.roll_sigma_arcsec, 2)}"'
    )


def align_result_repr(result: AlignResult) -> str:
    """Return a few lines: time, IMU and carrier attitude with 1-sigma, estimates, warnings."""
    lines = [f"AlignResult(t_end_s={fmt.seconds(result.t_end_s)},"]
    lines.append(f"  imu: {_attitude(result.imu)},")
    if result.carrier is not None:
        lines.append(f"  carrier: {_attitude(result.carrier)},")
    lines.append(f"  estimates: {', '.join(result.estimates)},")
    lines.append(f"  history: {len(result.history.t_s)} records, warnings: {len(result.warnings)})")
    return "\n".join(lines)


def history_repr(history: AlignHistory) -> str:
    """Return one line: record count and time span."""
    t = history.t_s
    span = f", t {fmt.seconds(float(t[0]))}..{fmt.seconds(float(t[-1]))} s" if len(t) else ""
    return f"AlignHistory({len(t)} records{span}; .table(), .to_dataframe())"


def montecarlo_repr(mc: McResult) -> str:
    """Return a few lines: runs, seed, and the final RMS against the filter's sigma."""
    s = mc.summary()
    lines = [f"McResult(runs={mc.runs}, seed={mc.config.get('seed')},"]
    for name in ("heading", "pitch", "roll"):
        r = s[name]
        lines.append(
            f'  {name}: RMS {fmt.arcsec(r["rms_arcsec"])}", sigma '
            f'{fmt.arcsec(r["sigma_arcsec"])}", RMS/sigma {fmt.fixed(r["rms_over_sigma"], 3)},'
        )
    lines.append(f'  noise bound {fmt.arcsec(mc.noise_bound_arcsec)}"; .to_dataframe())')
    return "\n".join(lines)


def history_dataframe(history: AlignHistory) -> Any:
    """Return the history as a DataFrame with the columns of ``AlignHistory.COLUMNS``."""
    pd = _pandas()
    return pd.DataFrame(history.table(), columns=list(history.COLUMNS))


def montecarlo_dataframe(mc: McResult) -> Any:
    """Return one row per run: seed, final errors and 1-sigma (arcsec), carrier errors."""
    pd = _pandas()
    cols: dict[str, Any] = {"run": np.arange(mc.runs), "seed": mc.seeds.astype(np.uint64)}
    for i, name in enumerate(("heading", "pitch", "roll")):
        cols[f"{name}_error_arcsec"] = mc.error_arcsec[:, i]
        cols[f"{name}_sigma_arcsec"] = mc.sigma_arcsec[:, i]
    if mc.carrier_error_arcsec is not None:
        for i, name in enumerate(("heading", "pitch", "roll")):
            cols[f"carrier_{name}_error_arcsec"] = mc.carrier_error_arcsec[:, i]
    return pd.DataFrame(cols)
