"""Write the command reference ``docs/cli.md`` from the click definitions, so it cannot drift.

Usage::

    python tools/cli_reference.py            # rewrite docs/cli.md
    python tools/cli_reference.py --check    # exit 1 (naming the first differing line) if stale

Each command gets its synopsis, its help text, its examples (the lines of the command's
epilog that start with ``rotalign``; ``tests/test_cli_reference.py`` runs them) and a table of
its options with type, default and help, in the order click shows them in ``--help``.
"""

from __future__ import annotations

import argparse
import inspect
import sys
from pathlib import Path

import click

ROOT = Path(__file__).resolve().parent.parent
TARGET = ROOT / "docs" / "cli.md"

HEADER = """# rotalign command reference

Generated from the command definitions by `tools/cli_reference.py`; do not edit by hand
(`make test` fails when this page and the code disagree). Every command also answers `--help`.
Errors are one line on stderr (`rotalign: error: ...`) naming the option as typed, with exit
status 2 for bad input or options and 1 for an internal error; `align --strict` exits 3 when it
warns.
"""


def _cell(text: str) -> str:
    return " ".join(text.split()).replace("|", "\\|")


def _type_name(p: click.Parameter) -> str:
    if isinstance(p, click.Option) and p.is_flag:
        return "flag"
    t = p.type
    if isinstance(t, click.Choice):
        return "|".join(str(c) for c in t.choices)
    if isinstance(t, click.Path):
        return "path"
    name = getattr(t, "name", str(t))
    return {"float range": "float", "integer range": "integer"}.get(name, name)


def _default(p: click.Parameter) -> str:
    if not isinstance(p, click.Option) or p.default is None or p.is_flag and not p.default:
        return ""
    d = p.default
    # click >= 8.3 marks "no default" with a sentinel object rather than None.
    if callable(d) or type(d).__name__ == "Sentinel":
        return ""
    if isinstance(d, (tuple, list)):
        return " ".join(str(x) for x in d) if d else ""
    return str(d)


def _examples(cmd: click.Command) -> list[str]:
    lines = (cmd.epilog or "").splitlines()
    return [ln.strip() for ln in lines if ln.strip().startswith("rotalign ")]


def render(group: click.Group) -> str:
    """Return the markdown reference of every command of ``group``."""
    # The contexts click itself would make (context_settings such as -h for help): a bare
    # Context would fall back to click's defaults.
    ctx = click.Context(group, info_name="rotalign", **group.context_settings)
    out = [HEADER]
    names = group.list_commands(ctx)
    out.append("Commands: " + ", ".join(f"[`{n}`](#rotalign-{n})" for n in names) + ".\n")
    for name in names:
        cmd = group.get_command(ctx, name)
        if cmd is None:
            continue
        sub = click.Context(cmd, info_name=name, parent=ctx, **cmd.context_settings)
        out.append(f"## rotalign {name}\n")
        out.append(f"    rotalign {name} " + " ".join(cmd.collect_usage_pieces(sub)) + "\n")
        if cmd.help:
            text = inspect.cleandoc(click.unstyle(cmd.help)).replace("\b\n", "")
            out.append(text.strip() + "\n")
        examples = _examples(cmd)
        if examples:
            out.append("Examples:\n")
            out.extend("    " + e for e in examples)
            out.append("")
        rows = []
        for p in cmd.get_params(sub):
            if isinstance(p, click.Argument):
                rows.append((p.human_readable_name, _type_name(p), "", "(argument)"))
                continue
            if not isinstance(p, click.Option) or p.hidden:
                continue
            names_ = ", ".join(f"`{o}`" for o in (*p.opts, *p.secondary_opts))
            rows.append((names_, _type_name(p), _default(p), p.help or ""))
        if rows:
            out.append("| option | type | default | meaning |")
            out.append("|---|---|---|---|")
            for n, t, d, h in rows:
                out.append(f"| {n} | {_cell(t)} | {_cell(d)} | {_cell(h)} |")
            out.append("")
    return "\n".join(out).rstrip() + "\n"


def main(argv: list[str] | None = None) -> int:
    """Rewrite docs/cli.md, or with ``--check`` report whether it is current."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="exit 1 if docs/cli.md is stale")
    args = parser.parse_args(argv)
    from rotalign.cli import cli

    text = render(cli)
    if args.check:
        old = TARGET.read_text() if TARGET.exists() else ""
        if old != text:
            new_lines, old_lines = text.splitlines(), old.splitlines()
            i = next(
                (k for k, (a, b) in enumerate(zip(new_lines, old_lines, strict=False)) if a != b),
                min(len(new_lines), len(old_lines)),
            )
            print(
                f"{TARGET.relative_to(ROOT)}:{i + 1}: stale; run python tools/cli_reference.py",
                file=sys.stderr,
            )
            return 1
        return 0
    TARGET.write_text(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
