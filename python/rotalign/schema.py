"""The versioned JSON Schemas of rotalign's results, shipped in the package.

Every result document (``rotalign align --json``, ``rotalign montecarlo --json``, a sweep's
``summary.json``) carries ``schema_version`` = ``MAJOR.MINOR`` and follows the schema of its
kind, kept in ``rotalign/data/schema/KIND.schema.json``. Compatibility: a minor version only
adds fields (a reader must ignore fields it does not know); removing or renaming a field, or
changing its unit or meaning, is a new major version. ``rotalign schema KIND`` prints a schema.

API
---
SCHEMA_VERSION
    The version every result written by this build carries.
KINDS
    The result kinds with a schema: ``align``, ``montecarlo``, ``sweep``.
schema(kind)
    The schema of one kind as a dict.
schema_text(kind)
    The schema file's text, as shipped.
"""

from __future__ import annotations

import json
from typing import Any

from rotalign._errors import ConfigError

__all__ = ["KINDS", "SCHEMA_VERSION", "schema", "schema_text"]

SCHEMA_VERSION = "1.0"
KINDS: tuple[str, ...] = ("align", "montecarlo", "sweep")


def schema_text(kind: str) -> str:
    """Return the JSON Schema of a result kind as the text shipped in the package.

    Parameters
    ----------
    kind : str
        ``align``, ``montecarlo`` or ``sweep``.

    Returns
    -------
    str
        The schema document (JSON Schema draft 2020-12).

    Raises
    ------
    ConfigError
        For an unknown kind, naming the known ones.
    """
    if kind not in KINDS:
        raise ConfigError(f"schema: no result kind {kind!r} (expected one of {', '.join(KINDS)})")
    from importlib import resources  # on use: the commands that write no schema skip it

    return (resources.files("rotalign") / "data" / "schema" / f"{kind}.schema.json").read_text()


def schema(kind: str) -> dict[str, Any]:
    """Return the JSON Schema of a result kind as a dict.

    Parameters
    ----------
    kind : str
        ``align``, ``montecarlo`` or ``sweep``.

    Returns
    -------
    dict
        The parsed schema.
    """
    doc: dict[str, Any] = json.loads(schema_text(kind))
    return doc
