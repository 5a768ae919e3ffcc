"""The ``rotalign`` command: one function per command, shared option helpers, one error handler.

Commands
--------
schemes
    The built-in rotation schemes, one line each.
analyze
    A scheme over an alignment window: kinematics and the modulation of each sensor error.
simulate
    Write a simulated IMU log (CSV with the encoder column, or NPZ).
align
    Align a log: coarse, then the fine Kalman filter; IMU (and carrier) attitude with 1-sigma.
convert
    Convert a log between any two formats (CSV, NPZ, HDF5, KF-GINS, PSINS .imu/.mat).
montecarlo
    N seeded simulate + align runs with a progress bar; RMS against the filter's sigma.
paper
    The source paper reproduced end to end: an offline HTML report with figures and JSON.
allan
    Noise identification of a still log by Allan deviation; writes the curves, plots and a
    sensor file.

Modules: ``common`` (the shared options and helpers), one module per command (``schemes``,
``analyze``, ``simulate``, ``align``, ``convert``, ``montecarlo``, ``paper``, ``allan``,
``sweep``, ``schema``); this one holds the group, the registration and ``main``.

Adding a command: a ``@click.command()`` function in its own module, using the option
helpers of ``common`` (``scheme_options``, ``site_options``, ``attitude_options``,
``json_option``), registered below; raise ``ConfigError``/``LogError`` (or let the core
raise ``InputError``) for bad input; ``main`` turns them into ``rotalign: error: <one
line>`` with exit status 2.
"""

from __future__ import annotations

import sys
from collections.abc import Sequence

import click

from rotalign import __version__
from rotalign._errors import InputError, RotalignError
from rotalign.cli.align import align
from rotalign.cli.allan import allan
from rotalign.cli.analyze import analyze
from rotalign.cli.common import _one_line
from rotalign.cli.convert import convert
from rotalign.cli.montecarlo import montecarlo
from rotalign.cli.paper import paper
from rotalign.cli.schema import schema_command
from rotalign.cli.schemes import schemes
from rotalign.cli.simulate import simulate
from rotalign.cli.sweep import sweep
from rotalign.messages import as_typed

__all__ = ["cli", "main"]


@click.group(context_settings={"help_option_names": ["-h", "--help"], "max_content_width": 100})
@click.version_option(__version__, prog_name="rotalign")
def cli() -> None:
    """Align rotation-modulated strapdown INS: design schemes, simulate, analyse.

    Frames: navigation East-North-Up; carrier and IMU right-front-up; the IMU turns about up by
    the encoder angle theta, counter-clockwise positive. Headings are clockwise from north.
    Every numeric option carries its unit in its name.
    """


for _command in (
    schemes,
    analyze,
    simulate,
    align,
    convert,
    montecarlo,
    paper,
    allan,
    sweep,
    schema_command,
):
    cli.add_command(_command)


def _click_message(e: click.ClickException) -> str:
    if isinstance(e, click.MissingParameter):
        return e.format_message()
    if isinstance(e, click.BadParameter) and e.param is not None:
        raw = e.param_hint or getattr(e.param, "opts", None) or [e.param.name or ""]
        hint = raw if isinstance(raw, str) else "/".join(raw)
        return f"{hint.strip(chr(39))}: {e.message}"
    return e.format_message()


def main(argv: Sequence[str] | None = None) -> int:
    """Run the CLI; return the exit status (0 ok, 2 bad input, 1 internal error).

    Parameters
    ----------
    argv : sequence of str, optional
        Arguments (default ``sys.argv[1:]``).

    Returns
    -------
    int
        Exit status.
    """

    def error(msg: str) -> None:
        click.echo(f"rotalign: error: {_one_line(msg)}", err=True)

    args = list(sys.argv[1:] if argv is None else argv)
    if not args:
        # No command: the overview, as `--help` prints it, and a failing status.
        with click.Context(cli, info_name="rotalign") as ctx:
            click.echo(cli.get_help(ctx))
        return 2
    try:
        rv = cli.main(
            args=args,
            prog_name="rotalign",
            standalone_mode=False,
        )
        return rv if isinstance(rv, int) else 0
    except click.exceptions.Exit as e:
        return int(e.exit_code)
    except click.exceptions.Abort:
        error("aborted")
        return 2
    except click.ClickException as e:
        error(_click_message(e))
        return 2
    except (InputError, RotalignError) as e:
        error(as_typed(str(e)))
        return 2
    except OSError as e:
        error(f"{e.filename + ': ' if e.filename else ''}{e.strerror or e}")
        return 2
    except Exception as e:  # noqa: BLE001 - the last resort prints one line, not a traceback
        click.echo(
            f"rotalign: internal error: {type(e).__name__}: {_one_line(str(e))} (please "
            f"report this with the command line that caused it)",
            err=True,
        )
        return 1
