"""Error messages in the user's words: internal field names become the options as typed.

The library raises ``ConfigError``/``InputError`` naming the field it checked (``passes:``,
``kf_dt_s:``, the core's SI ``lat:``): right for a Python caller, who passed that keyword, but
not for someone at the command line, who typed ``--passes`` or ``--lat-deg``. The command line
runs every message through ``as_typed`` before printing it.

API
---
FIELD_OPTIONS
    Field name (Python keyword or the core's configuration key) -> the option that sets it.
as_typed(message)
    The message with a leading field name replaced by its option.
"""

from __future__ import annotations

import re

__all__ = ["FIELD_OPTIONS", "as_typed"]

#: Field -> option. Python keywords first, then the core's SI keys (``lat`` is in rad inside,
#: but its messages state the range in deg, so naming ``--lat-deg`` is right).
FIELD_OPTIONS: dict[str, str] = {
    # align / montecarlo: site, filter options and tuning overrides
    "lat_deg": "--lat-deg",
    "height_m": "--height-m",
    "kf_dt_s": "--kf-dt-s",
    "coarse_method": "--coarse",
    "coarse_s": "--coarse-s",
    "encoder": "--encoder",
    "encoder_sigma_arcsec": "--encoder-sigma-arcsec",
    "states": "--states",
    "passes": "--passes",
    "heading_prior_deg": "--heading-prior-deg",
    "level_prior_arcsec": "--level-prior-arcsec",
    "velocity_noise_mps": "--sigma-v-mps",
    "arw_dpsh": "--arw-dpsh",
    "vrw_ug_per_sqrt_hz": "--vrw-ugrthz",
    "gyro_bias_dph": "--gyro-bias-dph",
    "accel_bias_ug": "--accel-bias-ug",
    # simulate / montecarlo
    "rate_hz": "--imu-rate-hz",
    "duration_s": "--duration-s",
    "heading_deg": "--heading-deg",
    "pitch_deg": "--pitch-deg",
    "roll_deg": "--roll-deg",
    "seed": "--seed",
    "runs": "--runs",
    "turn_on_gyro_dph": "--turn-on-gyro-dph",
    "turn_on_accel_ug": "--turn-on-accel-ug",
    "scheme": "--scheme",
    "window_s": "--duration-s",
    "imu_frame": "--imu-frame",
    # the core's configuration keys (possibly dotted: ``fine.kf_dt``)
    "lat": "--lat-deg",
    "height": "--height-m",
    "kf_dt": "--kf-dt-s",
    "duration": "--duration-s",
    "pitch": "--pitch-deg",
    "optional": "--states",
    "positions": "--positions",
    "sense": "--sense",
    "gyro_markov": "--states",
}

# Sections of the binding's configuration dict (``rotalign.align.core_config``).
_CORE_SECTIONS = ("fine", "coarse", "align", "fine.encoder")

# A message that starts with a bare (possibly dotted) identifier and a colon names a field; a
# message that starts with a path (``sensor.toml: gyro.arw: ...``) does not match.
_LEADING_FIELD = re.compile(r"^(?P<field>[a-z_][a-z0-9_]*(?:\.[a-z_][a-z0-9_]*)*): ")


def as_typed(message: str) -> str:
    """Return ``message`` with a leading field name replaced by the option that sets it.

    Parameters
    ----------
    message : str
        A one-line error message, e.g. ``"passes: expected an odd integer >= 1, got 2"``.

    Returns
    -------
    str
        E.g. ``"--passes: expected an odd integer >= 1, got 2"``; unchanged when the message
        does not start with a known field.

    Examples
    --------
    >>> as_typed("fine.kf_dt: expected a number > 0")
    '--kf-dt-s: expected a number > 0'
    """
    m = _LEADING_FIELD.match(message)
    if m is None:
        return message
    field = m.group("field")
    parent, _, leaf = field.rpartition(".")
    # Dotted names are the core's configuration paths (``fine.kf_dt``); any other dotted
    # prefix is a file name (``paper.toml: ...``) and stays as it is.
    option = FIELD_OPTIONS.get(field) if not parent else None
    if parent in _CORE_SECTIONS:
        option = FIELD_OPTIONS.get(leaf)
    if option is None:
        return message
    return option + message[len(field) :]
