"""``rotalign allan``: noise identification of a still log, in datasheet units, and its files.

Runs ``rotalign.allan`` on every gyro and accelerometer axis (the whole log, or its still
segments pooled), converts to datasheet units, and renders the outputs: the curves and fits
as JSON, a log-log plot (PNG and SVG), and a sensor file that ``align --sensor`` and
``simulate --sensor`` read. Every output is rendered in memory first and then written
atomically, so a failure leaves no partial file.

API
---
identify(log, still_only=False, min_still_s=60.0, tau_range_s=(0, inf)) -> AllanResult
AllanResult.to_dict(), .sensor_table(), sensor_toml(table)
print_allan(result, console)
    The fitted values per axis as rich tables, and the warnings.
render_figure(result) -> (png bytes, svg bytes)
write_outputs(result, out_dir) -> list of paths
"""

from __future__ import annotations

import io
import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from rotalign import units as u
from rotalign._errors import LogError
from rotalign.allan import (
    BIAS_INSTABILITY_FACTOR,
    TERMS,
    AdevCurve,
    NoiseFit,
    chi2_interval,
    fit_noise,
    pooled_adev,
    still_segments,
    turn_reason,
)
from rotalign.io import ImuLog, atomic_write

__all__ = [
    "AllanResult",
    "AxisResult",
    "identify",
    "print_allan",
    "render_figure",
    "sensor_toml",
    "write_outputs",
]

AXES = ("x", "y", "z")
# Peak of a first-order Gauss-Markov Allan deviation: 0.6174 sigma at tau = 1.893 tau_c
# (the closed form in the core's allan module); used to write bias instability as a GM term.
GM_PEAK = 0.6174
GM_PEAK_X = 1.893

# Per sensor: the ADEV unit (name, SI value) and, per term, (field name, SI value of one unit).
UNITS: dict[str, dict[str, Any]] = {
    "gyro": {
        "adev": ("dph", u.DEG_PER_HOUR),
        "quantization": ("quantization_arcsec", u.ARCSEC),
        "white": ("arw_dpsh", u.DEG_PER_SQRT_HOUR),
        "flat": ("bias_instability_dph", u.DEG_PER_HOUR),
        "random_walk": ("rrw_dph_per_sqrt_h", u.DEG_PER_HOUR_PER_SQRT_HOUR),
    },
    "accel": {
        "adev": ("ug", u.MICRO_G),
        "quantization": ("quantization_mps", 1.0),
        "white": ("vrw_ug_per_sqrt_hz", u.MICRO_G_PER_SQRT_HZ),
        "flat": ("bias_instability_ug", u.MICRO_G),
        "random_walk": ("random_walk_ug_per_sqrt_h", u.MICRO_G_PER_SQRT_HOUR),
    },
}


@dataclass(frozen=True, eq=False)
class AxisResult:
    """One sensor axis: its Allan curve and the fitted noise terms (SI)."""

    sensor: str
    axis: str
    curve: AdevCurve
    fit: NoiseFit

    def floor_tau_s(self) -> float:
        """Return the tau of the fitted curve's minimum over the fitted taus, s (the floor)."""
        tau = self.fit.tau_fit_s
        return float(tau[int(np.argmin(self.fit.model(tau)))])

    def to_dict(self) -> dict[str, Any]:
        """Return the curve and the fit in datasheet units (field names carry them)."""
        units = UNITS[self.sensor]
        aname, ascale = units["adev"]
        c = self.curve
        contrib = self.fit.terms(c.tau_s)
        dom = np.argmax(contrib, axis=1)
        edf = c.edf[np.arange(len(c.tau_s)), dom]
        lo, hi = chi2_interval(c.sigma, edf, 0.683)
        fit: dict[str, Any] = {}
        for name, _, _ in TERMS:
            field, scale = units[name]
            low, high = self.fit.interval(name, 0.95)
            fit[field] = {
                "value": self.fit.value(name) / scale,
                "sigma": self.fit.sigma[name] / scale,
                "ci95": [low / scale, high / scale],
            }
        return {
            "curve": {
                "tau_s": c.tau_s.tolist(),
                f"adev_{aname}": (c.sigma / ascale).tolist(),
                f"adev_lo68_{aname}": (lo / ascale).tolist(),
                f"adev_hi68_{aname}": (hi / ascale).tolist(),
                f"fit_{aname}": (self.fit.model(c.tau_s) / ascale).tolist(),
                "edf": edf.tolist(),
                "second_differences": c.count.tolist(),
                "dominant": [TERMS[int(d)][0] for d in dom],
            },
            "fit": fit,
            "fit_tau_s": [float(self.fit.tau_fit_s[0]), float(self.fit.tau_fit_s[-1])],
            "fit_chi2": self.fit.chi2,
            "fit_dof": self.fit.dof,
            "floor_tau_s": self.floor_tau_s(),
        }


@dataclass(frozen=True, eq=False)
class AllanResult:
    """Noise identification of a log: every axis, and which samples were used."""

    source: str
    dt_s: float
    samples: int
    segments_s: tuple[tuple[float, float], ...]
    method: str
    axes: tuple[AxisResult, ...]
    warnings: tuple[str, ...]

    def axis(self, sensor: str, axis: str) -> AxisResult:
        """Return one axis (``sensor`` gyro or accel, ``axis`` x, y or z)."""
        return next(a for a in self.axes if a.sensor == sensor and a.axis == axis)

    def to_dict(self) -> dict[str, Any]:
        """Return everything as a JSON-ready dict."""
        out: dict[str, Any] = {
            "source": self.source,
            "sample_interval_s": self.dt_s,
            "samples": self.samples,
            "used_segments_s": [list(s) for s in self.segments_s],
            "method": self.method,
            "estimator": "overlapping Allan deviation; weighted non-negative least squares of "
            "sigma^2 = q^2/(4 tau^2) + N^2/tau + (0.664 B)^2 + K^2 tau/3, weights edf/(2 "
            "sigma^4); 1-sigma from the fit covariance (times chi2/dof when above 1), "
            "ci95 = the coefficient's normal interval mapped through sqrt; curve bands: "
            "68 % chi-square of the edf",
            "warnings": list(self.warnings),
        }
        for sensor in ("gyro", "accel"):
            out[sensor] = {a.axis: a.to_dict() for a in self.axes if a.sensor == sensor}
        return out

    def sensor_table(self) -> dict[str, Any]:
        """Return the sensor file's table (``rotalign.config.SensorSpec`` fields only).

        Densities and random walks per axis; the quantisation step (one per triad) as the
        median over the axes; bias instability as a first-order Gauss-Markov term whose Allan
        peak equals the fitted floor, 0.6174 sigma = 0.664 B, at the floor's tau (tau_c =
        tau_floor / 1.893), written when any axis has one.
        """
        table: dict[str, Any] = {
            "description": f"identified by rotalign allan from {self.source} ({self.method})"
        }
        for sensor in ("gyro", "accel"):
            units = UNITS[sensor]
            rows = [self.axis(sensor, a) for a in AXES]
            sec: dict[str, Any] = {}
            for name in ("white", "random_walk"):
                field, scale = units[name]
                sec[field] = [r.fit.value(name) / scale for r in rows]
            qfield, qscale = units["quantization"]
            sec[qfield] = float(np.median([r.fit.quantization for r in rows])) / qscale
            b = [r.fit.flat for r in rows]
            if any(x > 0.0 for x in b):
                ffield = "sigma_dph" if sensor == "gyro" else "sigma_ug"
                bscale = units["flat"][1]
                taus = [r.floor_tau_s() for r, x in zip(rows, b, strict=True) if x > 0.0]
                sec["markov"] = {
                    ffield: [x * BIAS_INSTABILITY_FACTOR / GM_PEAK / bscale for x in b],
                    "tau_s": float(np.median(taus)) / GM_PEAK_X,
                }
            table[sensor] = sec
        return table


def _toml_value(v: Any) -> str:
    if isinstance(v, str):
        return json.dumps(v)
    if isinstance(v, list):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    return repr(float(v))


def sensor_toml(table: dict[str, Any]) -> str:
    """Render a sensor table (two levels of sections at most) as TOML text."""
    lines = ["# Sensor file written by `rotalign allan` (fields of the rotalign sensor format)."]
    head = [(k, v) for k, v in table.items() if not isinstance(v, dict)]
    lines += [f"{k} = {_toml_value(v)}" for k, v in head]

    def section(name: str, body: dict[str, Any]) -> None:
        lines.append("")
        lines.append(f"[{name}]")
        lines.extend(f"{k} = {_toml_value(v)}" for k, v in body.items() if not isinstance(v, dict))
        for k, v in body.items():
            if isinstance(v, dict):
                section(f"{name}.{k}", v)

    for k, v in table.items():
        if isinstance(v, dict):
            section(k, v)
    return "\n".join(lines) + "\n"


def identify(
    log: ImuLog,
    *,
    still_only: bool = False,
    min_still_s: float = 60.0,
    tau_range_s: tuple[float, float] = (0.0, math.inf),
) -> AllanResult:
    """Allan deviation and noise fit of every axis of a still log.

    Parameters
    ----------
    log : ImuLog
        The log (increments in the IMU frame, SI).
    still_only : bool
        Use only the still segments (pooled); otherwise a log that turns is refused.
    min_still_s : float
        Shortest still segment kept, s.
    tau_range_s : tuple of float
        Tau range of the fit, s (the curve is computed and shown over all tau).

    Returns
    -------
    AllanResult
        Curves and fits per axis.
    """
    name = log.source or "log"
    if len(log) < 8:
        raise LogError(f"{name}: expected at least 8 samples for an Allan deviation")
    dt = float(np.median(np.diff(log.t)))
    warnings: list[str] = []
    if still_only:
        segs = still_segments(log, min_s=min_still_s)
        if not segs:
            raise LogError(
                f"{name}: no still segment of at least {min_still_s:g} s (--min-still-s) found"
            )
        method = f"{len(segs)} still segments, second differences pooled over them"
    else:
        reason = turn_reason(log)
        if reason is not None:
            raise LogError(
                f"{name}: the log turns ({reason}); the Allan deviation needs a still log: "
                "use --still-only to keep its still segments"
            )
        segs = [(0, len(log))]
        method = "the whole log"
        found = still_segments(log, min_s=min_still_s)
        kept = sum(b - a for a, b in found) * dt
        if kept < 0.9 * len(log) * dt:
            warnings.append(
                f"only {kept:.0f} s of {len(log) * dt:.0f} s look still (disturbances raise "
                "the short-tau curve); --still-only uses those alone"
            )
    axes: list[AxisResult] = []
    for sensor, data in (("gyro", log.dtheta), ("accel", log.dv)):
        for i, axis in enumerate(AXES):
            try:
                curve = pooled_adev([data[a:b, i] for a, b in segs], dt)
                fit = fit_noise(curve, tau_range_s)
            except LogError as e:
                raise LogError(f"{name}: {sensor} {axis}: {e}") from None
            if fit.dof > 0 and fit.chi2 / fit.dof > 10.0:
                warnings.append(
                    f"{sensor} {axis}: the noise model misses the curve (chi2/dof = "
                    f"{fit.chi2 / fit.dof:.3g}; vibration or a sinusoid?): narrow the fit with "
                    "--fit-tau-min-s/--fit-tau-max-s"
                )
            axes.append(AxisResult(sensor, axis, curve, fit))
    return AllanResult(
        source=name,
        dt_s=dt,
        samples=len(log),
        # Rounded to the microsecond: dt's last-bit error would show otherwise.
        segments_s=tuple((round(a * dt, 6), round(b * dt, 6)) for a, b in segs),
        method=method,
        axes=tuple(axes),
        warnings=tuple(warnings),
    )


def _fmt(v: float, s: float) -> str:
    return f"{v:.4g} ± {s:.2g}"


def print_allan(result: AllanResult, console: Any) -> None:
    """Print the fitted noise terms of every axis (value ± 1-sigma) and the warnings.

    Parameters
    ----------
    result : AllanResult
        The identification.
    console : rich.console.Console
        Where to print.
    """
    from rich.table import Table

    console.print(f"{result.source}: {result.samples} samples at {1.0 / result.dt_s:g} Hz; "
                  f"used {result.method}")  # fmt: skip
    for sensor in ("gyro", "accel"):
        units = UNITS[sensor]
        t = Table(title=f"{sensor}: fitted noise terms (value ± 1-sigma)")
        t.add_column("axis")
        for name, _, _ in TERMS:
            t.add_column(units[name][0])
        t.add_column("chi2/dof")
        for axis in AXES:
            r = result.axis(sensor, axis)
            cells = [
                _fmt(r.fit.value(n) / units[n][1], r.fit.sigma[n] / units[n][1])
                for n, _, _ in TERMS
            ]
            t.add_row(axis, *cells, f"{r.fit.chi2:.3g}/{r.fit.dof}")
        console.print(t)
    for w in result.warnings:
        console.print(f"warning: {w}")


_SLOPES = {"quantization": "-1", "white": "-1/2", "flat": "0", "random_walk": "+1/2"}


def render_figure(result: AllanResult) -> tuple[bytes, bytes]:
    """Draw the curves with 68 % bands, the fitted model and its terms; return PNG, SVG bytes."""
    from rotalign.paper.common import PNG_DPI, new_figure, style

    fig = new_figure(10.0, 4.2)
    with style():
        panels = fig.subplots(1, 2)
        for ax, sensor in zip(panels, ("gyro", "accel"), strict=True):
            aname, ascale = UNITS[sensor]["adev"]
            unit = "deg/h" if sensor == "gyro" else "µg"
            for color, axis in zip(("C0", "C1", "C2"), AXES, strict=True):
                r = result.axis(sensor, axis)
                c = r.curve
                d = r.to_dict()["curve"]
                y = c.sigma / ascale
                lo = np.asarray(d[f"adev_lo68_{aname}"])
                hi = np.asarray(d[f"adev_hi68_{aname}"])
                ax.errorbar(
                    c.tau_s, y, yerr=[y - lo, hi - y], fmt="o", ms=3, color=color,
                    label=f"{axis}", capsize=2,
                )  # fmt: skip
                # The model and its terms over the fitted tau range only.
                tau = np.geomspace(r.fit.tau_fit_s[0], r.fit.tau_fit_s[-1], 200)
                ax.loglog(tau, r.fit.model(tau) / ascale, "-", color=color, lw=1.0)
                terms = r.fit.terms(tau)
                for k, (name, _, _) in enumerate(TERMS):
                    if r.fit.coefficients[k] > 0.0:
                        ax.loglog(tau, np.sqrt(terms[:, k]) / ascale, ":", color=color, lw=0.8)
                        j = len(tau) // 2 if name != "random_walk" else -1
                        ax.annotate(
                            f"{_SLOPES[name]}", (tau[j], math.sqrt(terms[j, k]) / ascale),
                            fontsize=7, color=color,
                        )  # fmt: skip
            ax.set_xscale("log")
            ax.set_yscale("log")
            ax.set_xlabel("cluster time tau (s)")
            ax.set_ylabel(f"Allan deviation ({unit})")
            ax.set_title(
                f"{'Gyros' if sensor == 'gyro' else 'Accelerometers'}: points ±68 %, fit (solid), "
                "terms (dotted, slope)",
                fontsize=8,
            )
            ax.legend(fontsize=7)
        out = []
        for fmt, meta in (("png", {"Software": None}), ("svg", {"Date": None})):
            buf = io.BytesIO()
            fig.savefig(buf, format=fmt, dpi=PNG_DPI, metadata=meta)
            out.append(buf.getvalue())
    return out[0], out[1]


def _put(data: bytes) -> Any:
    def writer(fh: Any) -> None:
        fh.write(data)

    return writer


def write_outputs(result: AllanResult, out_dir: Path) -> list[Path]:
    """Write allan.json, allan.png, allan.svg and sensor.toml into ``out_dir``.

    Everything is rendered before the first file is written; each file is written
    atomically.

    Parameters
    ----------
    result : AllanResult
        The identification.
    out_dir : pathlib.Path
        Output directory (created).

    Returns
    -------
    list of pathlib.Path
        The written files.
    """
    png, svg = render_figure(result)
    files = {
        "allan.json": (json.dumps(result.to_dict(), indent=2, sort_keys=True) + "\n").encode(),
        "allan.png": png,
        "allan.svg": svg,
        "sensor.toml": sensor_toml(result.sensor_table()).encode(),
    }
    out_dir.mkdir(parents=True, exist_ok=True)
    return [atomic_write(out_dir / name, _put(data)) for name, data in files.items()]
