"""``rotalign schemes``: the built-in rotation schemes, one line each."""

from __future__ import annotations

import click

from rotalign.cli.common import _examples

__all__ = ["schemes"]


@click.command(
    epilog=_examples(
        "rotalign schemes",
    )
)
def schemes() -> None:
    """List the built-in rotation schemes: name, aliases, description."""
    from rotalign.schemes import builtin_schemes

    rows = builtin_schemes()
    width = max(len(s.name) for s in rows)
    awidth = max(len(", ".join(s.aliases)) for s in rows)
    for s in rows:
        click.echo(f"{s.name:<{width}}  {', '.join(s.aliases):<{awidth}}  {s.description}")
