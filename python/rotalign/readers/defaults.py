"""Site defaults from a log's header (PSINS ``.imu``) when the command line gives none."""

from __future__ import annotations

from rotalign._errors import ConfigError
from rotalign.io import ImuLog
from rotalign.readers.warnings import IoWarning

__all__ = ["site_defaults"]


def site_defaults(
    log: ImuLog, lat_deg: float | None, height_m: float | None
) -> tuple[float, float, list[IoWarning]]:
    """Return latitude and height: the given ones, else the header's, else an error / 0 m.

    Parameters
    ----------
    log : ImuLog
        The log (``meta["header_defaults"]`` from a PSINS header).
    lat_deg, height_m : float or None
        The command line's values.

    Returns
    -------
    float, float, list of IoWarning
        Latitude (deg), height (m), and a ``header_defaults`` warning naming what was taken.
    """
    hd = log.meta.get("header_defaults", {}) if isinstance(log.meta, dict) else {}
    used: dict[str, float] = {}
    if lat_deg is None:
        if "lat_deg" not in hd:
            raise ConfigError(
                "--lat-deg: required (the log has no header with a latitude), in deg, north +"
            )
        lat_deg = float(hd["lat_deg"])
        used["lat_deg"] = lat_deg
    if height_m is None:
        height_m = float(hd.get("height_m", 0.0))
        if "height_m" in hd:
            used["height_m"] = height_m
    if not used:
        return lat_deg, height_m, []
    text = ", ".join(
        f"{k.replace('_deg', ' deg').replace('_m', ' m')} = {v:g}" for k, v in used.items()
    )
    return (
        lat_deg,
        height_m,
        [IoWarning("header_defaults", f"{log.source}: using the header's {text}", used)],
    )
