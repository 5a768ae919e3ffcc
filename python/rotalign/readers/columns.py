"""A user's CSV: the ``--columns`` map from rotalign's keys to the user's column names.

Keys: ``t``; increments ``dthx dthy dthz`` and ``dvx dvy dvz``; or rates ``wx wy wz`` (gyro)
and ``fx fy fz`` (specific force); ``theta``. Each triad must be all increments or all rates.
"""

from __future__ import annotations

from dataclasses import dataclass

from rotalign._errors import ConfigError

__all__ = ["ColumnMap", "parse_columns"]

_SLOT = {
    "t": 0,
    "dthx": 1,
    "dthy": 2,
    "dthz": 3,
    "dvx": 4,
    "dvy": 5,
    "dvz": 6,
    "wx": 1,
    "wy": 2,
    "wz": 3,
    "fx": 4,
    "fy": 5,
    "fz": 6,
    "theta": 7,
}
_RATE_KEYS = frozenset({"wx", "wy", "wz", "fx", "fy", "fz"})
_EXPECTED = "t=NAME,wx|dthx=NAME,...,fz|dvz=NAME[,theta=NAME]"


@dataclass(frozen=True)
class ColumnMap:
    """The parsed ``--columns``.

    Attributes
    ----------
    names : list of (str, int)
        The user's column name for each slot (0 t, 1-3 gyro, 4-6 accelerometer, 7 theta).
    gyro_rate, accel_rate : bool
        Whether the gyro / accelerometer columns are rates (``wx..``, ``fx..``).
    """

    names: list[tuple[str, int]]
    gyro_rate: bool
    accel_rate: bool


def parse_columns(text: str) -> ColumnMap:
    """Parse ``t=time,wx=gyro_x,...`` into a ``ColumnMap`` (``ConfigError`` when malformed)."""
    names: list[tuple[str, int]] = []
    keys: set[str] = set()
    for part in text.split(","):
        key, eq, val = part.partition("=")
        key, val = key.strip().lower(), val.strip()
        if not eq or key not in _SLOT or not val:
            raise ConfigError(f"--columns: expected KEY=NAME pairs ({_EXPECTED}), got '{part}'")
        if key in keys or any(s == _SLOT[key] for _, s in names):
            raise ConfigError(f"--columns: {key} given twice")
        keys.add(key)
        names.append((val, _SLOT[key]))
    rate = {k in _RATE_KEYS for k in keys if _SLOT[k] in (1, 2, 3)}
    arate = {k in _RATE_KEYS for k in keys if _SLOT[k] in (4, 5, 6)}
    if len(rate) > 1 or len(arate) > 1:
        raise ConfigError("--columns: a triad mixes rates and increments (wx with dthy ...)")
    missing = [
        k
        for k, s in (
            ("t", 0),
            ("wx|dthx", 1),
            ("wy|dthy", 2),
            ("wz|dthz", 3),
            ("fx|dvx", 4),
            ("fy|dvy", 5),
            ("fz|dvz", 6),
        )
        if all(s != slot for _, slot in names)
    ]
    if missing:
        raise ConfigError(f"--columns: missing {', '.join(missing)} (expected {_EXPECTED})")
    return ColumnMap(names=names, gyro_rate=True in rate, accel_rate=True in arate)
