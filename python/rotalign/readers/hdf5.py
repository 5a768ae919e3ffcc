"""HDF5 logs (h5py, the ``hdf5`` extra): one dataset per CSV column at the file's root.

Datasets ``t``, ``dthx`` ... ``dvz`` (and ``theta``), each (n,) float64, rotalign's layout;
the metadata as a JSON text attribute ``meta`` of the root group. A dataset ``imu`` of shape
(n, 7) (``t`` then Δθ then Δv, like the CSV columns) is read too.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any, BinaryIO

import numpy as np

from rotalign._errors import ConfigError, LogError
from rotalign.io import COLUMNS, ImuLog, atomic_write
from rotalign.readers.warnings import IoWarning

__all__ = ["read_hdf5", "write_hdf5"]


def _h5py() -> Any:
    try:
        import h5py  # type: ignore[import-untyped,import-not-found,unused-ignore]
    except ImportError:
        raise ConfigError("HDF5 logs need h5py: pip install 'rotalign[hdf5]' (or h5py)") from None
    return h5py


def read_hdf5(path: Path, source: str) -> tuple[ImuLog, list[IoWarning]]:
    """Read an HDF5 log.

    Parameters
    ----------
    path : pathlib.Path
        The file.
    source : str
        Name for messages.

    Returns
    -------
    ImuLog, list of IoWarning
        The samples (no warnings).
    """
    h5py = _h5py()
    try:
        f = h5py.File(path, "r")
    except OSError as e:
        raise LogError(f"{source}: not a readable HDF5 file ({e})") from None
    with f:
        meta: dict[str, Any] = {}
        if "meta" in f.attrs:
            try:
                meta = json.loads(str(f.attrs["meta"]))
            except json.JSONDecodeError:
                raise LogError(f"{source}: attribute meta: expected a JSON text") from None
        cols: dict[str, np.ndarray] = {}
        if "imu" in f and not all(c in f for c in COLUMNS[:7]):
            imu = np.asarray(f["imu"], dtype=float)
            if imu.ndim != 2 or imu.shape[1] not in (7, 8):
                raise LogError(f"{source}: imu: expected shape (n, 7), got {imu.shape}")
            cols = {c: imu[:, i] for i, c in enumerate(COLUMNS[: imu.shape[1]])}
        else:
            for c in COLUMNS:
                if c in f:
                    try:
                        cols[c] = np.asarray(f[c], dtype=float)
                    except (TypeError, ValueError):
                        raise LogError(f"{source}: {c}: expected a numeric dataset") from None
                elif c != "theta":
                    raise LogError(
                        f"{source}: missing dataset {c} (expected datasets "
                        f"t,dthx,dthy,dthz,dvx,dvy,dvz[,theta] or imu)"
                    )
        n = cols["t"].shape[0] if cols["t"].ndim == 1 else -1
        for c, a in cols.items():
            if a.shape != (n,):
                raise LogError(f"{source}: {c}: expected shape ({max(n, 0)},), got {a.shape}")
    return (
        ImuLog(
            t=cols["t"],
            dtheta=np.column_stack([cols["dthx"], cols["dthy"], cols["dthz"]]),
            dv=np.column_stack([cols["dvx"], cols["dvy"], cols["dvz"]]),
            theta=cols.get("theta"),
            meta=meta,
            source=source,
        ),
        [],
    )


def write_hdf5(path: Path, log: ImuLog) -> Path:
    """Write a log as HDF5 (datasets named as the CSV columns), atomically."""
    h5py = _h5py()

    def writer(fh: BinaryIO) -> None:
        with h5py.File(fh, "w") as f:
            f.attrs["meta"] = json.dumps(log.meta, sort_keys=True)
            f["t"] = log.t
            for i, c in enumerate(("dthx", "dthy", "dthz")):
                f[c] = log.dtheta[:, i]
            for i, c in enumerate(("dvx", "dvy", "dvz")):
                f[c] = log.dv[:, i]
            if log.theta is not None:
                f["theta"] = log.theta

    return atomic_write(path, writer)
