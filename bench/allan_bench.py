"""Allan deviation benchmark: the overlapping estimator and the fit on a 4-hour 100 Hz log.

Measures what ``rotalign allan`` pays per axis: the core's overlapping Allan deviation
(1.44 M samples, tau from 10 ms to an hour) and the weighted non-negative fit, then the whole
identification of six axes (without the plot). Prints the medians of 5 runs.
"""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable
from typing import Any

from rotalign import simulate
from rotalign.allan import adev, fit_noise
from rotalign.allan_report import identify
from rotalign.config import SensorSpec


def best_of(n: int, f: Callable[[], Any]) -> tuple[float, Any]:
    """Median wall time of ``n`` calls of ``f`` (s) and the last result."""
    times = []
    out = None
    for _ in range(n):
        t0 = time.perf_counter()
        out = f()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), out


def main() -> None:
    """Run the benchmark and print its figures."""
    spec = SensorSpec.model_validate(
        {"gyro": {"arw_dpsh": 0.002}, "accel": {"vrw_ug_per_sqrt_hz": 20.0}}
    )
    log = simulate("static", duration_s=4 * 3600.0, rate_hz=100.0, sensor=spec, seed=1)
    n = len(log)
    x = log.dtheta[:, 2].copy()
    a_s, curve = best_of(5, lambda: adev(x, 0.01))
    f_s, _ = best_of(5, lambda: fit_noise(curve))
    i_s, _ = best_of(5, lambda: identify(log))
    print(f"allan_bench: {n} samples (4 h at 100 Hz), {len(curve.tau_s)} cluster times, seed 1")
    print(f"  adev (one axis)     median {a_s * 1e3:7.1f} ms  {n / a_s / 1e6:6.1f} M samples/s")
    print(f"  fit_noise (one axis) median {f_s * 1e3:7.1f} ms")
    print(f"  identify (6 axes, still detector) median {i_s * 1e3:7.1f} ms")


if __name__ == "__main__":
    main()
