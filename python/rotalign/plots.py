"""Figures of an alignment and of a Monte Carlo study (matplotlib, PNG and SVG).

Alignment (``rotalign align LOG --plot DIR``):

* ``attitude``: heading, pitch and roll against time as the difference from a reference, in
  arcsec, with the filter's +-1-sigma band (a log without the encoder column: the IMU's own
  angles, deg, which turn with the table, and their 1-sigma, arcsec, on a second axis). The
  reference is the simulation truth when the log carries it, else the final estimate (the
  curve then shows convergence onto the answer). With
  the encoder column the carrier's angles are drawn (constant for a still carrier; the IMU's
  turn with the table); the band is the IMU Euler angles' 1-sigma, the same as the carrier's
  for heading and, for pitch and roll, up to how the level sigma is shared between East and
  North.
* ``innovations``: the zero-velocity innovations (mm/s) and the encoder innovation (arcsec)
  with +-3 sigma of each innovation (the filter's h P h^T + r).
* ``sensor_errors``: every estimated sensor error per axis with its 1-sigma.

Monte Carlo (``rotalign montecarlo --plot DIR``): ``montecarlo``, the error histories of all
runs with the filter's +-1-sigma (RMS over runs) and, for heading, the white-noise bound
N/(Omega cos L sqrt(t)).

API
---
alignment_figures(result, theta=None, t_theta=None, truth=None)
    ``{name: Figure}`` for an alignment.
montecarlo_figures(mc)
    ``{name: Figure}`` for a study.
save_figures(figures, directory)
    Write each as ``name.png`` and ``name.svg``; return the paths.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from rotalign.io import atomic_write
from rotalign.truth import imu_attitude_deg

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from rotalign.align import AlignResult
    from rotalign.montecarlo import McResult

__all__ = ["alignment_figures", "montecarlo_figures", "save_figures"]

_ANGLES = ("heading", "pitch", "roll")


def _figure(rows: int, height: float = 2.4) -> tuple[Figure, Any]:
    # The object-oriented API without pyplot: no global figure state, no GUI backend.
    from matplotlib.figure import Figure

    fig = Figure(figsize=(8.0, height * rows), layout="constrained")
    axes = fig.subplots(rows, 1, sharex=True, squeeze=False)[:, 0]
    return fig, axes


def _carrier_history(result: AlignResult, t_theta: np.ndarray, theta: np.ndarray) -> np.ndarray:
    """Return (m, 3) carrier heading, pitch, roll, deg: C_b^n = C_p^n Rz(theta)^T."""
    h = result.history
    th = np.interp(h.t_s, t_theta, theta)
    rows = zip(h.attitude_deg, th, strict=True)
    return np.array([imu_attitude_deg((a[0], a[1], a[2]), -float(x)) for a, x in rows])


def _attitude_figure(
    result: AlignResult,
    t_theta: np.ndarray | None,
    theta: np.ndarray | None,
    truth: tuple[float, float, float] | None,
) -> Figure:
    h = result.history
    carrier = theta is not None and t_theta is not None and result.carrier is not None
    if not carrier:
        return _imu_attitude_figure(result)
    if carrier:
        assert t_theta is not None and theta is not None and result.carrier is not None
        att = _carrier_history(result, t_theta, theta)
        final = result.carrier
        frame = "carrier"
    else:
        att = h.attitude_deg
        final = result.imu
        frame = "IMU"
    use_truth = truth is not None and carrier
    ref = (
        np.asarray(truth)
        if use_truth
        else np.array([final.heading_deg, final.pitch_deg, final.roll_deg])
    )
    what = "truth" if use_truth else "final estimate"
    fig, axes = _figure(3)
    fig.suptitle(f"{frame} attitude minus its {what}, with the filter's 1-sigma")
    for i, (ax, name) in enumerate(zip(axes, _ANGLES, strict=True)):
        d = att[:, i] - ref[i]
        if i == 0:
            d = (d + 180.0) % 360.0 - 180.0
        d_arcsec = d * 3600.0
        s = h.sigma_arcsec[:, i]
        ax.fill_between(h.t_s, -s, s, color="tab:blue", alpha=0.25, label="±1σ (filter)")
        ax.plot(h.t_s, d_arcsec, color="tab:red", lw=1.0, label=f"{name} − {what}")
        ax.set_ylabel(f"{name} error (arcsec)")
        # Early records (the coarse prior) are far larger than the converged answer; the y-range
        # is set by the second half so the convergence the user wants to see stays visible.
        late = slice(len(s) // 2, None)
        span = max(float(np.max(np.abs(d_arcsec[late]), initial=0.0)), float(np.max(s[late])))
        if span > 0:
            ax.set_ylim(-4.0 * span, 4.0 * span)
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper right", fontsize=8)
    axes[-1].set_xlabel("time (s)")
    return fig


def _imu_attitude_figure(result: AlignResult) -> Figure:
    # Without the encoder angle the IMU's angles turn with the table, so a difference from the
    # final value shows the turning, not the filter: draw the angles (deg) and, on a second
    # axis, their 1-sigma (arcsec), which is the convergence.
    h = result.history
    fig, axes = _figure(3)
    fig.suptitle("IMU attitude (no encoder column) and the filter's 1-sigma")
    for i, (ax, name) in enumerate(zip(axes, _ANGLES, strict=True)):
        ax.plot(h.t_s, h.attitude_deg[:, i], color="tab:red", lw=1.0, label=f"IMU {name}")
        ax.set_ylabel(f"{name} (deg)")
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper left", fontsize=8)
        sx = ax.twinx()
        sx.semilogy(h.t_s, h.sigma_arcsec[:, i], color="tab:blue", lw=1.0, label="1σ (filter)")
        sx.set_ylabel("1-sigma (arcsec)")
        sx.legend(loc="upper right", fontsize=8)
    axes[-1].set_xlabel("time (s)")
    return fig


def _innovation_figure(result: AlignResult) -> Figure:
    h = result.history
    encoder = np.isfinite(h.innovation_encoder_arcsec).any()
    fig, axes = _figure(2 if encoder else 1, height=3.0)
    fig.suptitle("Innovations with their ±3σ (the filter's h P hᵀ + r)")
    ax = axes[0]
    for i, axis in enumerate("ENU"):
        line = ax.plot(h.t_s, 1e3 * h.innovation_velocity_mps[:, i], lw=0.8, label=f"δv_{axis}")
        band = 3e3 * h.innovation_velocity_sigma_mps[:, i]
        ax.plot(h.t_s, band, ls="--", lw=0.7, color=line[0].get_color())
        ax.plot(h.t_s, -band, ls="--", lw=0.7, color=line[0].get_color())
    ax.plot([], [], "k--", lw=0.7, label="±3σ")
    ax.set_ylabel("zero-velocity innovation (mm/s)")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper right", fontsize=8)
    if encoder:
        ax = axes[1]
        ax.plot(h.t_s, h.innovation_encoder_arcsec, lw=0.8, color="tab:purple", label="encoder")
        band = 3.0 * h.innovation_encoder_sigma_arcsec
        ax.plot(h.t_s, band, "k--", lw=0.8, label="±3σ")
        ax.plot(h.t_s, -band, "k--", lw=0.8)
        ax.set_ylabel("encoder innovation (arcsec)")
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper right", fontsize=8)
    axes[-1].set_xlabel("time (s)")
    return fig


def _sensor_figure(result: AlignResult) -> Figure:
    from matplotlib.figure import Figure

    names = list(result.estimates)
    fig = Figure(figsize=(8.0, 2.2 * max(len(names), 1)), layout="constrained")
    axes = fig.subplots(max(len(names), 1), 1, squeeze=False)[:, 0]
    fig.suptitle("Estimated sensor errors with 1-sigma (IMU axes x right, y front, z up)")
    for ax, name in zip(axes, names, strict=False):
        v = np.asarray(result.estimates[name]["value"], dtype=float)
        s = np.asarray(result.estimates[name]["sigma"], dtype=float)
        x = np.arange(len(v))
        ax.errorbar(x, v, yerr=s, fmt="o", capsize=4, label="estimate ±1σ")
        ax.axhline(0.0, color="k", lw=0.5)
        ax.set_xticks(x, ["x", "y", "z"][: len(v)] if len(v) <= 3 else [str(i) for i in x])
        ax.set_ylabel(name)
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper right", fontsize=8)
    axes[-1].set_xlabel("axis")
    return fig


def alignment_figures(
    result: AlignResult,
    theta: np.ndarray | None = None,
    t_theta: np.ndarray | None = None,
    truth: tuple[float, float, float] | None = None,
) -> dict[str, Figure]:
    """Return the figures of an alignment.

    Parameters
    ----------
    result : AlignResult
        The alignment.
    theta, t_theta : numpy.ndarray, optional
        The log's encoder angle (rad, counter-clockwise) and its times (s): the carrier's
        attitude is drawn when given.
    truth : tuple of float, optional
        The carrier's true heading, pitch, roll (deg), e.g. from a simulated log.

    Returns
    -------
    dict
        ``{"attitude": Figure, "innovations": Figure, "sensor_errors": Figure}``.
    """
    return {
        "attitude": _attitude_figure(result, t_theta, theta, truth),
        "innovations": _innovation_figure(result),
        "sensor_errors": _sensor_figure(result),
    }


def montecarlo_figures(mc: McResult) -> dict[str, Figure]:
    """Return the error histories of every run with the filter's 1-sigma and the noise bound.

    Parameters
    ----------
    mc : McResult
        The study.

    Returns
    -------
    dict
        ``{"montecarlo": Figure}``.
    """
    t = mc.history_t_s
    sig = mc.history_sigma_mean_arcsec()
    rms = mc.history_rms_arcsec()
    fig, axes = _figure(3)
    fig.suptitle(f"{mc.runs} runs (seed {mc.config.get('seed')}): IMU errors along the alignment")
    duration = float(mc.config.get("duration_s", t[-1] if len(t) else 1.0))
    for i, (ax, name) in enumerate(zip(axes, _ANGLES, strict=True)):
        for run in mc.history_error_arcsec[:, :, i]:
            ax.plot(t, run, color="tab:gray", lw=0.5, alpha=0.4)
        ax.plot(t, rms[:, i], color="tab:red", lw=1.2, label="RMS over runs")
        ax.plot(t, sig[:, i], color="tab:blue", ls="--", lw=1.2, label="±1σ (filter)")
        ax.plot(t, -sig[:, i], color="tab:blue", ls="--", lw=1.2)
        if i == 0:
            # N/(Omega cos L sqrt(t)) scales as 1/sqrt(t) from its value at the window's end.
            tb = t[t > 0]
            bound = mc.noise_bound_arcsec * np.sqrt(duration / tb)
            ax.plot(tb, bound, color="k", ls=":", lw=1.2, label="white-noise bound")
            ax.plot(tb, -bound, color="k", ls=":", lw=1.2)
        late = slice(len(t) // 2, None)
        span = float(np.max(sig[late, i], initial=0.0))
        if span > 0:
            ax.set_ylim(-5.0 * span, 5.0 * span)
        ax.set_ylabel(f"{name} error (arcsec)")
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper right", fontsize=8)
    axes[-1].set_xlabel("time (s)")
    return {"montecarlo": fig}


def save_figures(figures: dict[str, Figure], directory: str | Path) -> list[Path]:
    """Write every figure as ``NAME.png`` and ``NAME.svg`` into ``directory`` (atomically).

    Parameters
    ----------
    figures : dict
        ``{name: Figure}``.
    directory : str or pathlib.Path
        Existing directory.

    Returns
    -------
    list of pathlib.Path
        The files written.
    """
    out = Path(directory)
    paths: list[Path] = []
    for name, fig in figures.items():
        for ext in ("png", "svg"):
            path = out / f"{name}.{ext}"

            def write(fh: Any, fig: Figure = fig, ext: str = ext) -> None:
                fig.savefig(fh, format=ext, dpi=110)

            atomic_write(path, write)
            paths.append(path)
    return paths
