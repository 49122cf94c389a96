"""report.html: one self-contained page with the ledger, every figure beside its caption, and its tables."""

from __future__ import annotations

import html
import re
import shutil
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("matplotlib", reason="the viz extra (matplotlib) is not installed")
pytest.importorskip("markdown_it", reason="markdown-it-py (the viz extra) is not installed")

from spmorph import shapes  # noqa: E402
from spmorph.cli.study import write_study  # noqa: E402
from spmorph.studies import (  # noqa: E402
    BarFigure,
    LineFigure,
    MeshFigure,
    Series,
    StudyResult,
    Table,
    ViewerSpec,
)
from spmorph.studies.claims import judge_all, not_testable  # noqa: E402

CHROMIUM = Path("/usr/bin/chromium")


def _caption(name: str) -> str:
    return f"The caption of {name}: what it shows, and that <b> & quotes \"stay\" text."


@pytest.fixture(scope="module")
def written(tmp_path_factory: pytest.TempPathFactory) -> tuple[StudyResult, Path, list[Path]]:
    out = tmp_path_factory.mktemp("report")
    sphere = shapes.icosphere(2)
    x = np.array([1.0, 2.0, 4.0])
    figures = (
        LineFigure("lines", "Errors against h", "h (length²)", "error (dimensionless)",
                   (Series("a", x, x**2), Series("b", x, x)), logx=True, logy=True, caption=_caption("lines"),
                   tables=("errors",)),
        BarFigure("bars", "Timings", ("pinkall", "meyer"), {"ms": [0.1, 0.2]}, ylabel="milliseconds",
                  caption=_caption("bars"), tables=("errors", "absent")),
        MeshFigure("maps", "Coordinates", (sphere,), ((sphere.vertices[:, 0], sphere.vertices[:, 1]),),
                   cell_size=(64, 64), colorbar_label="coordinate", caption=_caption("maps")),
        ViewerSpec("viewer", "A viewer", sphere, {"x": sphere.vertices[:, 0]}, caption=_caption("viewer")),
    )
    claims = (judge_all("A paper", "Fig. 1", "a beats b everywhere", "error(a) < error(b) at every h",
                        {"h=1": True, "h=2": False}),
              not_testable("A paper", "Sec. 2", "the method is fast", "none", "no timing in the source"))
    report = ("# Toy study\n\nSome text with a figure ![](lines.png) and a table:\n\n| a | b |\n|---|---|\n| "
              "1 | 2 |\n")
    result = StudyResult(
        "toy",
        (Table("errors", {"h": list(x), "error": list(x**2)}, "one row per h"),),
        figures,
        report,
        {"k": 3},
        claims,
    )
    return result, out, write_study(result, out)


def test_report_html_is_written_beside_report_md(written) -> None:  # noqa: ANN001
    _, out, files = written
    assert out / "report.html" in files and (out / "report.md").is_file()


def test_every_png_is_embedded_and_linked_and_every_caption_is_next_to_its_figure(written) -> None:  # noqa: ANN001
    result, out, _ = written
    page = (out / "report.html").read_text(encoding="utf-8")
    pngs = sorted(p.name for p in out.glob("*.png"))
    assert pngs == ["bars.png", "lines.png", "maps.png"]
    figures = re.findall(r"<figure id=\"figure-([^\"]+)\">(.*?)</figure>", page, re.S)
    assert [name for name, _ in figures] == [s.name for s in result.figures]
    for spec, (_, body) in zip(result.figures, figures, strict=True):
        file = f"{spec.name}.html" if isinstance(spec, ViewerSpec) else f"{spec.name}.png"
        assert f"<figcaption>{html.escape(spec.caption)}</figcaption>" in body  # inside the same <figure>
        assert f'<a href="{file}">{file}</a>' in body
        if file.endswith(".png"):
            assert body.count('<img src="data:image/png;base64,') == 1  # embedded, not fetched
    assert len(re.findall(r"data:image/png;base64,", page)) == len(pngs)
    # the tables a figure is drawn from: linked, and previewed when the study has them
    assert page.count('<a href="errors.csv">errors.csv</a>') >= 2 and "absent.csv" in page


def test_ledger_opens_the_page_and_nothing_is_loaded_from_elsewhere(written) -> None:  # noqa: ANN001
    _, out, _ = written
    page = (out / "report.html").read_text(encoding="utf-8")
    assert page.index('id="claims"') < page.index('id="figures"') < page.index('id="report"')
    assert "verdict-partly-reproduced" in page and "no timing in the source" in page
    assert re.search(r"https?://", page) is None
    assert re.search(r"<(script|link|iframe)\b|@import|url\(", page) is None
    assert set(re.findall(r'\bsrc="([a-z]+):', page)) == {"data"}
    # the report's own image of a figure becomes a link to that figure; its table is a table
    assert '<a class="figref" href="#figure-lines">' in page and "<table>" in page


@pytest.fixture(scope="module")
def browser(tmp_path_factory: pytest.TempPathFactory):
    if not CHROMIUM.exists() or shutil.which(str(CHROMIUM)) is None:
        pytest.skip(f"{CHROMIUM} is absent; install it with: apt-get install chromium")
    sync_api = pytest.importorskip(
        "playwright.sync_api", reason="playwright is not installed (pip install playwright)"
    )
    with sync_api.sync_playwright() as pw:
        context = pw.chromium.launch_persistent_context(
            str(tmp_path_factory.mktemp("chromium-profile")), executable_path=str(CHROMIUM), headless=True,
            args=["--headless=new", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
                  "--disable-component-update", "--no-first-run", "--disable-sync"],
            viewport={"width": 1000, "height": 800}, offline=True)
        try:
            yield context
        finally:
            context.close()


@pytest.mark.slow
def test_the_page_shows_every_figure_with_its_caption_in_a_browser(browser, written) -> None:  # noqa: ANN001
    result, out, _ = written
    page = browser.new_page()
    errors: list[str] = []
    requests: list[str] = []
    page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.on("request", lambda r: requests.append(r.url))
    try:
        page.goto((out / "report.html").as_uri())
        page.wait_for_load_state("load")
        shown = page.evaluate(
            """() => [...document.querySelectorAll('figure')].map(f => ({
                id: f.id, caption: f.querySelector('figcaption').textContent,
                images: [...f.querySelectorAll('img')].map(i => [i.complete, i.naturalWidth]),
                captionBelowImage: !f.querySelector('img') ||
                    f.querySelector('figcaption').getBoundingClientRect().top >=
                    f.querySelector('img').getBoundingClientRect().bottom - 1 }))""")
        assert [f["id"] for f in shown] == [f"figure-{s.name}" for s in result.figures]
        for spec, fig in zip(result.figures, shown, strict=True):
            assert fig["caption"] == spec.caption
            assert fig["captionBelowImage"]
            assert all(done and width > 0 for done, width in fig["images"])  # every PNG decoded
        assert sum(len(f["images"]) for f in shown) == 3
        assert errors == []
        assert all(u.startswith(("file:", "data:")) for u in requests), requests
    finally:
        page.close()
