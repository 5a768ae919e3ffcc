"""Where a command's output goes: ``-`` is stdout, a file needs an existing directory.

``--json -`` and ``--history -`` print to stdout so the result can be piped; the human table
then goes to stderr, so stdout carries nothing but the data. A file is written atomically
(``rotalign.io.atomic_write``) into a directory that must already exist: a typo in a path is an
error, never a directory created somewhere unexpected.

API
---
STDOUT
    The path that means stdout (``-``).
is_stdout(path)
    Whether ``path`` is ``-``.
check_target(path, option)
    Refuse an output file whose directory is missing (or is a file), naming the option.
check_directory(path, option)
    Refuse an output directory whose parent is missing.
write_output(path, data, option)
    Write bytes to the file, or to stdout for ``-``.
table_to_stderr(*paths)
    Whether the human-readable table must go to stderr (some output is stdout).
"""

from __future__ import annotations

from pathlib import Path

import click

from rotalign._errors import ConfigError
from rotalign.io import atomic_write

__all__ = [
    "STDOUT",
    "check_directory",
    "check_target",
    "is_stdout",
    "table_to_stderr",
    "write_output",
]

STDOUT = "-"


def is_stdout(path: Path | str | None) -> bool:
    """Return whether ``path`` is ``-`` (stdout)."""
    return path is not None and str(path) == STDOUT


def check_target(path: Path | str | None, option: str) -> None:
    """Refuse an output path whose parent directory is missing, before any work is done.

    Parameters
    ----------
    path : pathlib.Path or str or None
        The output path (None: no output; ``-``: stdout, always fine).
    option : str
        The option as typed, for the message (``--json``).

    Raises
    ------
    ConfigError
        ``--json: out/x.json: directory out does not exist (create it first)``.
    """
    if path is None or is_stdout(path):
        return
    p = Path(path)
    parent = p.parent
    if not parent.exists():
        raise ConfigError(f"{option}: {p}: directory {parent} does not exist (create it first)")
    if not parent.is_dir():
        raise ConfigError(f"{option}: {p}: {parent} is not a directory")
    if p.is_dir():
        raise ConfigError(f"{option}: {p}: is a directory, expected a file name")


def check_directory(path: Path | str, option: str) -> None:
    """Refuse an output directory whose parent is missing (the directory itself may be new).

    Parameters
    ----------
    path : pathlib.Path or str
        The directory.
    option : str
        The option as typed, for the message (``--plot``).

    Raises
    ------
    ConfigError
        When the parent is missing or ``path`` is a file.
    """
    p = Path(path)
    if p.exists() and not p.is_dir():
        raise ConfigError(f"{option}: {p}: is a file, expected a directory")
    if not p.parent.is_dir():
        raise ConfigError(f"{option}: {p}: directory {p.parent} does not exist (create it first)")


def write_output(path: Path | str, data: bytes, option: str) -> None:
    """Write ``data`` to ``path`` atomically, or to stdout when ``path`` is ``-``.

    Parameters
    ----------
    path : pathlib.Path or str
        Output file or ``-``.
    data : bytes
        The whole content.
    option : str
        The option as typed, for the message when the directory is missing.
    """
    if is_stdout(path):
        # click.echo writes bytes to the binary stream under sys.stdout (and is what every
        # other line of the command goes through, so the order is kept).
        click.echo(data, nl=False)
        return
    check_target(path, option)
    atomic_write(Path(path), lambda fh: fh.write(data))


def table_to_stderr(*paths: Path | str | None) -> bool:
    """Return whether any output is stdout, so the human table must go to stderr."""
    return any(is_stdout(p) for p in paths)
