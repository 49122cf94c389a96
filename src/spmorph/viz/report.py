"""``report.html``: a study's report as one self-contained page, its figures inside it.

The page opens with the claims ledger, then shows every figure with its
title, its caption, the name of (and a link to) its file and the tables it is
drawn from (a link to each CSV and its first rows), then the report's text
and the list of files.  The PNGs are embedded as ``data:`` URIs and the
page has no script, no style sheet and no font from elsewhere, so it opens
offline and can be mailed on its own; the links to the PNG, CSV and viewer
files work beside the folder's other files.  The report's Markdown is
rendered with markdown-it-py (CommonMark with tables, raw HTML off); an image
it names that is one of the study's figures becomes a link to that figure.
"""

from __future__ import annotations

import base64
import html
import os
from collections.abc import Sequence
from pathlib import Path

from .._optional import require
from ..studies.claims import claims_table
from ..studies.results import FigureSpec, StudyResult, Table, ViewerSpec
from .html import PAGE_HEAD, write_page

__all__ = ["report_html", "write_report_html", "TABLE_PREVIEW_ROWS"]

TABLE_PREVIEW_ROWS = 30
"""Rows of each source table shown under a figure (the CSV link has them all)."""


def _file_name(spec: FigureSpec) -> str:
    return f"{spec.name}.html" if isinstance(spec, ViewerSpec) else f"{spec.name}.png"


def _anchor(name: str) -> str:
    return "figure-" + "".join(ch if ch.isalnum() or ch in "-_" else "-" for ch in name)


def _cell(value: object) -> str:
    if isinstance(value, float):
        return f"{value:.4g}"
    return str(value)


def _table_html(table: Table, rows: int | None = None, *, css: str = "") -> str:
    head = "".join(f"<th>{html.escape(h)}</th>" for h in table.header)
    body_rows = table.rows() if rows is None else table.rows()[:rows]
    body = "".join(
        "<tr>" + "".join(f"<td>{html.escape(_cell(v))}</td>" for v in r) + "</tr>" for r in body_rows
    )
    cls = f' class="{css}"' if css else ""
    return f"<table{cls}><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"


def _ledger_html(result: StudyResult) -> str:
    if not result.claims:
        return (
            '<section id="claims"><h2>Claims ledger</h2><p class="note">No claims of a source document are '
            "tested here.</p></section>"
        )
    table = claims_table(result.claims)
    verdicts = table.column("verdict")
    counts: dict[str, int] = {}
    for v in verdicts:
        counts[str(v)] = counts.get(str(v), 0) + 1
    summary = ", ".join(f"{n} {html.escape(v)}" for v, n in counts.items())
    head = "".join(f"<th>{html.escape(h)}</th>" for h in table.header)
    body = "".join(
        f'<tr class="verdict-{html.escape(str(r[-1]).replace(" ", "-"))}">'
        + "".join(f"<td>{html.escape(_cell(v))}</td>" for v in r) + "</tr>" for r in table.rows())
    return (
        f'<section id="claims"><h2>Claims ledger</h2><p>{len(table.rows())} claims: {summary}. Each verdict '
        "is computed from this run's numbers with the literal test beside it; failures come first "
        f'(<a href="claims.csv">claims.csv</a>).</p>'
        f'<table class="ledger"><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table></section>'
    )


def _png_uri(path: Path) -> str:
    return "data:image/png;base64," + base64.b64encode(path.read_bytes()).decode("ascii")


def _figure_html(spec: FigureSpec, folder: Path, tables: dict[str, Table]) -> str:
    name = _file_name(spec)
    path = folder / name
    title = html.escape(spec.title)
    if isinstance(spec, ViewerSpec):
        picture = (f'<p class="viewer">An interactive 3-D viewer (WebGL, works offline): open '
                   f'<a href="{html.escape(name)}">{html.escape(name)}</a> in a browser.</p>')
    elif path.is_file():
        picture = f'<img src="{_png_uri(path)}" alt="{title}">'
    else:
        picture = f'<p class="missing">{html.escape(name)} was not written.</p>'
    sources = []
    for t in spec.tables:
        csv = f"{t}.csv"
        if t in tables:
            table = tables[t]
            shown = min(table.n_rows, TABLE_PREVIEW_ROWS)
            sources.append(
                f'<details><summary>table <a href="{html.escape(csv)}">{html.escape(csv)}</a> '
                f"({table.n_rows} rows{'' if shown == table.n_rows else f', the first {shown} here'})"
                f"{': ' + html.escape(table.description) if table.description else ''}</summary>"
                f"{_table_html(table, TABLE_PREVIEW_ROWS)}</details>"
            )
        else:
            sources.append(f'<p class="source">table <a href="{html.escape(csv)}">{html.escape(csv)}</a></p>')
    return (f'<figure id="{_anchor(spec.name)}"><h3>{title}</h3>{picture}'
            f"<figcaption>{html.escape(spec.caption)}</figcaption>"
            f'<p class="file">File: <a href="{html.escape(name)}">{html.escape(name)}</a></p>'
            + "".join(sources) + "</figure>")


def _markdown(text: str, figures: dict[str, FigureSpec]) -> str:
    """The report's Markdown as HTML; an image that is one of the figures becomes a link to it."""
    markdown_it = require("markdown_it", "viz", purpose="report.html (markdown-it-py)")
    md = markdown_it.MarkdownIt("commonmark", {"html": False}).enable("table")

    def image(renderer, tokens, idx, options, env):  # noqa: ANN001, ANN202 - markdown-it's renderer signature
        src = str(tokens[idx].attrGet("src") or "")
        spec = figures.get(src)
        if spec is None:  # not a figure of this study: a link, never a request
            return f'<a href="{html.escape(src)}">{html.escape(src)}</a>'
        return (f'<a class="figref" href="#{_anchor(spec.name)}">figure: {html.escape(spec.title)} '
                f"({html.escape(src)})</a>")

    md.add_render_rule("image", image)
    return md.render(text)


def report_html(
    result: StudyResult, folder: str | os.PathLike[str], files: Sequence[str | os.PathLike[str]] = ()
) -> str:
    """The page for ``result``, whose figures and tables were written into ``folder``.

    Parameters
    ----------
    result : StudyResult
    folder : path
        Where ``spmorph study`` wrote the PNGs (read here to embed them), CSVs and the rest.
    files : sequence of paths, optional
        The files written, listed at the end with links (by name, relative to ``folder``).

    Returns
    -------
    str
        The HTML document.
    """
    folder = Path(folder)
    tables = {t.name: t for t in result.output_tables()}
    figures = {_file_name(s): s for s in result.figures}
    head, _, body = result.report.partition("\n")
    title = head[2:].strip() if head.startswith("# ") else f"spmorph study {result.name}"
    text = body if head.startswith("# ") else result.report
    contents = "".join(
        f'<li><a href="#{_anchor(s.name)}">{html.escape(s.title)}</a> '
        f'<span class="file">({html.escape(_file_name(s))})</span></li>'
        for s in result.figures
    )
    listed = sorted({Path(f).name for f in files} | {"report.html"})
    file_list = "".join(f'<li><a href="{html.escape(n)}">{html.escape(n)}</a></li>' for n in listed)
    return _TEMPLATE.format(
        title=html.escape(title),
        study=html.escape(result.name),
        ledger=_ledger_html(result),
        count=len(result.figures),
        contents=contents,
        figures="".join(_figure_html(s, folder, tables) for s in result.figures),
        report=_markdown(text, figures),
        files=file_list,
    )


def write_report_html(result: StudyResult, folder: str | os.PathLike[str],
                      files: Sequence[str | os.PathLike[str]] = ()) -> Path:
    """Write :func:`report_html` as ``folder/report.html`` (UTF-8, atomically) and return its path.

    Parameters
    ----------
    result : StudyResult
    folder : str or path-like
        The study's output folder (the figures' files are read from it).
    files : sequence of str or path-like, optional
        The files of the folder the page lists.

    Returns
    -------
    pathlib.Path
    """
    return write_page(Path(folder) / "report.html", report_html(result, folder, files))


_TEMPLATE = PAGE_HEAD + """<style>
body {{ font: 15px/1.5 system-ui, sans-serif; color: #222; max-width: 1200px; margin: 0 auto;
  padding: 0 16px 48px; }}
h1 {{ font-size: 24px; margin: 20px 0 4px; }}
h2 {{ font-size: 19px; margin-top: 32px; border-bottom: 1px solid #ddd; }}
h3 {{ font-size: 16px; margin: 0 0 8px; }}
table {{ border-collapse: collapse; font-size: 13px; margin: 8px 0; }}
th, td {{ border: 1px solid #ccc; padding: 2px 6px; text-align: left; vertical-align: top; }}
th {{ background: #f3f3f3; }}
figure {{ margin: 24px 0; padding: 12px; border: 1px solid #ddd; border-radius: 4px; }}
figure img {{ max-width: 100%; height: auto; display: block; }}
figcaption {{ margin: 8px 0 4px; }}
.file, .note, .source {{ color: #555; font-size: 13px; margin: 4px 0; }}
details {{ font-size: 13px; margin: 4px 0; }}
details table {{ display: block; overflow-x: auto; max-width: 100%; }}
.ledger tr.verdict-not-reproduced td:last-child {{ background: #f8d7d3; }}
.ledger tr.verdict-partly-reproduced td:last-child {{ background: #fbecc6; }}
.ledger tr.verdict-not-testable td:last-child {{ background: #e8e8e8; }}
.ledger tr.verdict-reproduced td:last-child {{ background: #d7efd9; }}
.missing {{ color: #a00; }}
</style>
</head>
<body>
<header><h1>{title}</h1>
<p class="note">Written by spmorph (<code>{study}</code>): this page holds the report, its
{count} figures and previews of their tables; the files it names lie beside it.</p></header>
{ledger}
<section id="figures"><h2>Figures</h2><ol>{contents}</ol>
{figures}
</section>
<section id="report"><h2>Report</h2>
{report}
</section>
<section id="files"><h2>Files</h2><ul>{files}</ul></section>
</body>
</html>
"""
