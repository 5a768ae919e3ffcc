"""The project's theory notes shipped with the report: ``theory.md`` and ``theory.html``.

The report cites ``docs/theory.md §n`` for every closed form. That file is package data
(``rotalign/paper/theory.md``, the repository's ``docs/theory.md``), so the installed wheel has
it; ``write_theory`` copies it into the report folder and renders it to ``theory.html`` with
one anchor per section (``#s7-2`` for §7.2), and ``link_citations`` turns every citation in
the report page into a link to that anchor.

API
---
theory_text() -> str
    The notes' Markdown.
write_theory(out_dir) -> set of str
    Write ``theory.md`` and ``theory.html`` into the report folder; return the anchors.
anchor(section) -> str
    ``"7.2"`` -> ``"s7-2"``.
link_citations(escaped_html) -> str
    Wrap every ``docs/theory.md §n`` of an escaped HTML text in a link to ``theory.html``.
"""

from __future__ import annotations

import re
from importlib import resources
from pathlib import Path

__all__ = ["THEORY_HTML", "THEORY_MD", "anchor", "link_citations", "theory_text", "write_theory"]

THEORY_HTML = "theory.html"
THEORY_MD = "theory.md"
_CITE = re.compile(r"docs/theory\.md(?: (§(\d+(?:\.\d+)?)| Appendix A))?")
_HEADING = re.compile(r"^(#{1,3}) (?:(\d+(?:\.\d+)?)\.? |(Appendix A)\. )?(.*)$")

_CSS = """
body { font: 15px/1.5 "DejaVu Sans", "Liberation Sans", Arial, sans-serif; color: #111;
       background: #fff; margin: 0 auto; max-width: 60em; padding: 1.5em 2em 4em; }
table { border-collapse: collapse; font-size: 0.9em; }
th, td { border: 1px solid #bbb; padding: 0.2em 0.4em; text-align: left; }
th { background: #e8edf2; }
pre, code { font-family: "DejaVu Sans Mono", monospace; font-size: 0.92em; }
"""


def theory_text() -> str:
    """Return the theory notes (Markdown) from the package data."""
    return resources.files("rotalign.paper").joinpath(THEORY_MD).read_text(encoding="utf-8")


def anchor(section: str) -> str:
    """Return the HTML anchor of a section number: ``"7.2"`` -> ``"s7-2"``."""
    return "s" + section.replace(".", "-")


def _render(md: str) -> tuple[str, set[str]]:
    from markdown_it import MarkdownIt

    lines, ids = [], set()
    for line in md.splitlines():
        m = _HEADING.match(line)
        if m and (m.group(2) or m.group(3)):
            ident = anchor(m.group(2)) if m.group(2) else "appendix-a"
            ids.add(ident)
            # An explicit anchor before the heading: the Markdown renderer stays untouched.
            lines.append(f'<a id="{ident}"></a>\n')
        lines.append(line)
    parser = MarkdownIt("commonmark", {"html": True}).enable("table")
    return parser.render("\n".join(lines)), ids


def write_theory(out_dir: Path) -> set[str]:
    """Write ``theory.md`` and ``theory.html`` into ``out_dir``; return the section anchors."""
    from rotalign.io import atomic_write

    md = theory_text()
    body, ids = _render(md)
    page = (
        '<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8">'
        "<title>rotalign: theory notes</title>"
        f"<style>{_CSS}</style></head><body>"
        '<p><a href="index.html">← the report</a> · the same text as Markdown: '
        f'<a href="{THEORY_MD}">{THEORY_MD}</a></p>'
        f"{body}</body></html>\n"
    )
    atomic_write(out_dir / THEORY_MD, lambda fh: fh.write(md.encode("utf-8")))
    atomic_write(out_dir / THEORY_HTML, lambda fh: fh.write(page.encode("utf-8")))
    return ids


def link_citations(text: str) -> str:
    """Return escaped HTML ``text`` with each theory citation a link into ``theory.html``."""

    def sub(m: re.Match[str]) -> str:
        frag = ""
        if m.group(2):
            frag = "#" + anchor(m.group(2))
        elif m.group(1):
            frag = "#appendix-a"
        return f'<a href="{THEORY_HTML}{frag}">{m.group(0)}</a>'

    return _CITE.sub(sub, text)
