"""``rotalign schema``: print the JSON Schema of a result."""

from __future__ import annotations

import click

from rotalign.cli.common import _examples

__all__ = ["schema_command"]


@click.command(
    name="schema",
    epilog=_examples(
        "rotalign schema align",
    ),
)
@click.argument("kind", type=click.Choice(["align", "montecarlo", "sweep"]))
def schema_command(kind: str) -> None:
    """Print the JSON Schema of a result: align, montecarlo or sweep (summary.json).

    Every result carries schema_version = MAJOR.MINOR and follows this schema. A minor version
    only adds fields (ignore fields you do not know); a major version may remove or change one.
    """
    from rotalign.schema import schema_text

    click.echo(schema_text(kind), nl=False)
