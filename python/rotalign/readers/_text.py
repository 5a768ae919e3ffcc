"""Stream a text file (plain or gzip) into the core's text parser, chunk by chunk.

The file is never held whole: each chunk's complete rows go straight into the core's column
buffers, so reading a log costs its arrays plus one chunk.
"""

from __future__ import annotations

import gzip
import zlib
from pathlib import Path
from typing import Any

from rotalign import _core
from rotalign._errors import LogError

__all__ = ["CHUNK_BYTES", "is_gzip", "parse_text"]

#: Bytes read per chunk: large enough for the parallel row split, small beside the arrays.
CHUNK_BYTES = 1 << 24


def is_gzip(path: Path) -> bool:
    """Return whether ``path`` starts with the gzip magic bytes."""
    with open(path, "rb") as fh:
        return fh.read(2) == b"\x1f\x8b"


def parse_text(path: Path, source: str, **fmt: Any) -> dict[str, Any]:
    """Parse a text log with ``_core.TextParser(source, **fmt)``; see that class for ``fmt``.

    Parameters
    ----------
    path : pathlib.Path
        The file; gzip-compressed files are recognised by their magic bytes.
    source : str
        Name of the input in messages.
    **fmt
        ``names``, ``positions``, ``delimiter``, ``comment_chars``, ``preamble_rows``,
        ``need_t``.

    Returns
    -------
    dict
        The parser's result: arrays ``t``, ``dtheta``, ``dv``, ``theta`` and the header facts.
    """
    parser = _core.TextParser(source, **fmt)
    gz = is_gzip(path)
    try:
        with gzip.open(path, "rb") if gz else open(path, "rb") as fh:
            while chunk := fh.read(CHUNK_BYTES):
                parser.feed(chunk)
    except (EOFError, zlib.error, gzip.BadGzipFile) as e:
        raise LogError(f"{source}: not a readable gzip file ({e})") from None
    return parser.finish()
