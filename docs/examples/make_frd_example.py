"""Write ``frd_rates.csv``: a log as another tool would record it, for the README walkthrough.

A still carrier at 39.9 deg N, heading 30 deg, pitch 0.5 deg, roll -0.3 deg; the IMU turns by
the improved scheme and has the paper's sensor errors (seed 1); 180 s at 10 Hz. The samples are
written the way many tools log them: axes forward-right-down (x front, y right, z down),
interval-mean rates in deg/s and g, the encoder angle clockwise in rad. Values are rounded to
10 significant digits (1e-10 relative: far below any sensor's resolution). The truth is stated
in a comment, not as rotalign's simulation metadata, so ``rotalign align`` treats the file as
foreign. Run from the repository root: ``python docs/examples/make_frd_example.py``.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

import rotalign
from rotalign import units as u
from rotalign.convert import _TO_RFU


def main() -> None:
    """Simulate, convert to FRD rates and write the example next to this script."""
    log = rotalign.simulate(
        "improved",
        lat_deg=39.9,
        height_m=50.0,
        heading_deg=30.0,
        pitch_deg=0.5,
        roll_deg=-0.3,
        rate_hz=10.0,
        duration_s=180.0,
        sensor="paper",
        seed=1,
    )
    dt = np.diff(log.t, prepend=log.t[0] - (log.t[1] - log.t[0]))[:, None]
    m = _TO_RFU["frd"]  # v_rfu = M v_frd, so v_frd = M^T v_rfu (rows: v @ M)
    gyro = np.round(log.dtheta @ m / dt / u.DEG_PER_S, 12)
    accel = np.round(log.dv @ m / dt / u.STANDARD_GRAVITY, 12)
    assert log.theta is not None
    rows = [
        '# source = "rotalign docs/examples/make_frd_example.py"',
        '# truth = {"heading_deg": 30.0, "pitch_deg": 0.5, "roll_deg": -0.3, '
        '"lat_deg": 39.9, "height_m": 50.0}',
        '# columns = "t s; gyro x,y,z deg/s; accel x,y,z g; theta rad clockwise; FRD axes"',
        "t,dthx,dthy,dthz,dvx,dvy,dvz,theta",
    ]
    for k in range(len(log)):
        vals = [log.t[k], *gyro[k], *accel[k], 0.0 - log.theta[k]]  # 0 - x: no "-0"
        rows.append(",".join(f"{v:.10g}" for v in vals))
    out = Path(__file__).with_name("frd_rates.csv")
    out.write_text("\n".join(rows) + "\n")
    print(f"wrote {out}: {len(log)} samples")


if __name__ == "__main__":
    main()
