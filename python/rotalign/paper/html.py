"""The report page: one self-contained ``index.html`` (figures as base64 PNG, CSS inline).

No scripts, no external references: it reads offline and prints. Every text is escaped; its
theory citations link to ``theory.html`` in the same folder (``rotalign.paper.theory``).

API
---
render(sections, header, figures_dir) -> str
    The page for the sections (in order), a header (title, citation, configuration rows) and
    the directory holding the figures' PNG files.
"""

from __future__ import annotations

import base64
from collections.abc import Sequence
from html import escape
from pathlib import Path
from typing import Any

from rotalign.paper.common import Section, Table
from rotalign.paper.theory import THEORY_HTML, link_citations

__all__ = ["render"]

_CSS = """
:root { color-scheme: light; }
body { font: 15px/1.45 "DejaVu Sans", "Liberation Sans", Arial, sans-serif; color: #111;
       background: #fff; margin: 0 auto; max-width: 64em; padding: 1.5em 2em 4em; }
h1 { font-size: 1.6em; margin: 0.2em 0 0.3em; }
h2 { font-size: 1.3em; margin: 2em 0 0.4em; border-bottom: 2px solid #345; padding-bottom: 0.15em; }
h3 { font-size: 1.05em; margin: 1.2em 0 0.3em; }
p { margin: 0.4em 0 0.7em; }
header .cite { color: #333; font-style: italic; }
nav ul { columns: 2; margin: 0.5em 0; list-style: none; padding-left: 1em; }
details { margin: 0.8em 0 1.2em; }
details > summary { cursor: pointer; font-weight: bold; }
.verdicts td:nth-child(3) { font-weight: bold; }
dl.appendix dt { font-weight: bold; margin-top: 0.6em; }
dl.appendix dd { margin: 0.2em 0 0.4em 1.2em; }
figure { margin: 1.2em 0; text-align: center; break-inside: avoid; page-break-inside: avoid; }
figure img { max-width: 100%; height: auto; border: 1px solid #ddd; }
figcaption { font-size: 0.9em; color: #222; text-align: left; margin-top: 0.3em; }
.tablewrap { overflow-x: auto; margin: 0.8em 0 1.2em; }
table { border-collapse: collapse; font-size: 0.82em; width: 100%; }
caption { text-align: left; font-weight: bold; padding: 0.3em 0; }
th, td { border: 1px solid #bbb; padding: 0.2em 0.4em; vertical-align: top; text-align: left; }
th { background: #e8edf2; }
tbody tr:nth-child(even) td { background: #f7f9fb; }
td.num { text-align: right; white-space: nowrap; font-variant-numeric: tabular-nums; }
.note { font-size: 0.85em; color: #333; margin-top: 0.2em; }
ul.findings li { margin: 0.2em 0; }
table.config td:first-child { white-space: nowrap; width: 16em; }
code { font-family: "DejaVu Sans Mono", monospace; font-size: 0.92em; }
@media print {
  body { max-width: none; padding: 0; font-size: 10.5pt; }
  h2 { break-before: page; page-break-before: always; }
  table, .tablewrap { break-inside: auto; font-size: 8pt; }
  tr { break-inside: avoid; page-break-inside: avoid; }
  nav { display: none; }
}
"""

# A cell reads as a number when it is one (optionally signed, with a unit mark).
_NUMERIC = set('0123456789+-−." ')


def _is_num(cell: str) -> bool:
    c = cell.strip()
    return bool(c) and c[0] in "+-−0123456789" and all(ch in _NUMERIC for ch in c)


def _text(text: str) -> str:
    """Escape a text and link its theory citations to the rendered notes in the report folder."""
    return link_citations(escape(text))


def _paragraphs(text: str) -> str:
    return "".join(f"<p>{_text(p.strip())}</p>" for p in text.split("\n\n") if p.strip())


def _table(t: Table, number: str, cls: str = "") -> str:
    head = "".join(f'<th scope="col">{escape(c)}</th>' for c in t.columns)
    body = "".join(
        "<tr>"
        + "".join(
            f'<td class="num">{escape(c)}</td>' if _is_num(c) else f"<td>{_text(c)}</td>"
            for c in row
        )
        + "</tr>"
        for row in t.rows
    )
    note = f'<p class="note">{_text(t.note)}</p>' if t.note else ""
    klass = f' class="{cls}"' if cls else ""
    html = (
        f'<div class="tablewrap"><table{klass}><caption>Table {number}. {escape(t.title)}'
        f"</caption><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>{note}</div>"
    )
    if t.collapsed:
        # Folded: the short table above carries what matters; this is the full record.
        return (
            f"<details><summary>Table {number}. {escape(t.title)} ({len(t.rows)} rows; "
            f"click to open)</summary>{html}</details>"
        )
    return html


def _figure(stem: str, caption: str, number: str, figures_dir: Path) -> str:
    data = base64.b64encode((figures_dir / f"{stem}.png").read_bytes()).decode("ascii")
    return (
        f'<figure id="fig-{escape(stem)}"><img src="data:image/png;base64,{data}" '
        f'alt="{escape(caption, quote=True)}">'
        f"<figcaption><b>Figure {number}.</b> {_text(caption)} "
        f'<span class="note">(files: <a href="figures/{escape(stem)}.png"><code>'
        f'figures/{escape(stem)}.png</code></a>, <a href="figures/{escape(stem)}.svg"><code>'
        f"figures/{escape(stem)}.svg</code></a>)</span></figcaption></figure>"
    )


def render(sections: Sequence[Section], header: dict[str, Any], figures_dir: Path) -> str:
    """Return the page as a string.

    Parameters
    ----------
    sections : sequence of Section
        Sections a-f in order.
    header : dict
        ``title``, ``citation``, ``intro`` (text), ``config`` (list of (name, value) strings),
        ``footer`` and ``front``: ``summary_lead``, ``verdicts`` (Table), ``schemes``
        (FigureSpec), ``assumptions`` (Table), ``encoder_aid``, ``appendix_lead`` (text) and
        ``appendix`` ((title, text) pairs).
    figures_dir : pathlib.Path
        Where ``<stem>.png`` of every figure is.

    Returns
    -------
    str
        The HTML document.
    """
    cfg_rows = "".join(
        f"<tr><td>{_text(k)}</td><td>{_text(v)}</td></tr>" for k, v in header["config"]
    )
    nav = "".join(
        f'<li><a href="#{ref}">{escape(label)}</a></li>'
        for ref, label in [
            ("summary", "Summary: the verdicts"),
            ("schemes", "The schemes, the assumptions, the encoder aid"),
        ]
        + [(f"section-{s.key}", f"{s.key}. {s.title}") for s in sections]
        + [("appendix", "Appendix: what a reader needs")]
    )
    nav += (
        f'<li><a href="{THEORY_HTML}">The theory notes (docs/theory.md, in this folder)</a></li>'
        '<li><a href="summary.json">summary.json: every number of this report</a></li>'
    )
    front = header["front"]
    parts = [
        "<!DOCTYPE html>",
        '<html lang="en"><head><meta charset="utf-8">',
        '<meta name="viewport" content="width=device-width, initial-scale=1">',
        f"<title>{escape(header['title'])}</title><style>{_CSS}</style></head><body>",
        f"<header><h1>{escape(header['title'])}</h1>",
        f'<p class="cite">{escape(header["citation"])}</p>',
        '<section id="summary"><h2>Summary: the verdicts</h2>',
        _paragraphs(front["summary_lead"]),
        _table(front["verdicts"], "S1", "verdicts"),
        "</section>",
        f"<nav><h3>Contents</h3><ul>{nav}</ul></nav>",
        _paragraphs(header["intro"]),
        '<table class="config"><caption>Configuration (everything here is also in '
        "summary.json)</caption>"
        f"<tbody>{cfg_rows}</tbody></table>",
        '<section id="schemes"><h2>The schemes, the assumptions, the encoder aid</h2>',
        _figure(front["schemes"].stem, front["schemes"].caption, "S1", figures_dir),
        _table(front["assumptions"], "S2"),
        "<h3>The encoder aid (rotalign's, not the paper's)</h3>",
        _paragraphs(front["encoder_aid"]),
        "</section></header><main>",
    ]
    for s in sections:
        parts.append(f'<section id="section-{s.key}"><h2>{escape(s.key)}. {escape(s.title)}</h2>')
        parts.append(_paragraphs(s.lead))
        # The main table, then the figures, then the detail tables.
        tables = [_table(t, f"{s.key}{i}") for i, t in enumerate(s.tables, 1)]
        parts.extend(tables[:1])
        for i, f in enumerate(s.figures, 1):
            parts.append(_figure(f.stem, f.caption, f"{s.key}{i}", figures_dir))
        parts.extend(tables[1:])
        if s.notes:
            parts.append(
                '<h3>Findings</h3><ul class="findings">'
                + "".join(f"<li>{_text(n)}</li>" for n in s.notes)
                + "</ul>"
            )
        parts.append("</section>")
    appendix = "".join(
        f"<dt>{_text(title)}</dt><dd>{_text(text)}</dd>" for title, text in front["appendix"]
    )
    parts.append(
        '</main><aside id="appendix"><h2>Appendix: what a reader needs</h2>'
        f"{_paragraphs(front['appendix_lead'])}"
        f'<dl class="appendix">{appendix}</dl></aside>'
        f'<footer><p class="note">{escape(header["footer"])}</p></footer></body></html>'
    )
    return "\n".join(parts) + "\n"
