"""The self-contained HTML viewer: page content and size, input checks, and a real headless browser."""

from __future__ import annotations

import base64
import html
import io
import json
import re
import shutil
import time
from pathlib import Path

import numpy as np
import pytest

from spmorph.errors import ArrayShapeError, MeshError, OptionError
from spmorph.geometry import TriMesh, shapes
from spmorph.viz.html import viewer_html, write_viewer

CHROMIUM = Path("/usr/bin/chromium")
#: --disable-gpu makes Chromium draw WebGL with SwiftShader (software, via ANGLE on Vulkan);
#: --enable-unsafe-swiftshader keeps that working on versions that drop the automatic fallback
CHROMIUM_ARGS = [
    "--headless=new",
    "--no-sandbox",
    "--disable-gpu",
    "--enable-unsafe-swiftshader",
    "--disable-background-networking",
    "--disable-component-update",
    "--no-first-run",
    "--disable-sync",
]
BACKGROUND = np.array([246, 246, 246])


def _payload(page: str) -> dict:
    m = re.search(r'<script type="application/json" id="spmorph-data">(.*?)</script>', page, re.S)
    assert m is not None
    return json.loads(m.group(1))


def _decode(b64: str, dtype: str) -> np.ndarray:
    return np.frombuffer(base64.b64decode(b64), dtype=dtype)


def _fields(mesh: TriMesh, count: int) -> dict[str, np.ndarray]:
    x, y, z = mesh.vertices.T
    out = {f"mode {k}": np.sin((k + 1) * 3.0 * x) * np.cos((k % 5 + 1) * 2.0 * y) + z for k in range(count)}
    out["distance"] = np.hypot(x - x.mean(), y - y.mean())  # one-signed: sequential
    return out


@pytest.fixture(scope="module")
def sphere() -> TriMesh:
    return shapes.icosphere(3)


# -- the page, without a browser ---------------------------------------------------------------


def test_page_is_self_contained_and_lists_every_field(sphere: TriMesh) -> None:
    V = sphere.vertices
    fields = {
        "height": V[:, 2],
        'a <b> & "c" </script>': V[:, 0] ** 2,  # a name that must be escaped everywhere
        "normal colours": (V + 1) / 2,
        "rgba": np.column_stack([(V + 1) / 2, np.ones(len(V))]),
    }
    page = viewer_html(sphere, fields, title="Sphere <3>")
    assert page.startswith("<!DOCTYPE html>")
    assert re.search(r"https?://", page) is None
    assert re.search(r"<(link|img|iframe)\b|\bsrc\s*=|@import|url\(", page) is None
    assert page.lower().count("</script") == 2  # the data element and the viewer, nothing injected
    for name in fields:
        assert f'<option value="{html.escape(name, quote=True)}">' in page
    assert "<title>Sphere &lt;3&gt;</title>" in page
    data = _payload(page)
    assert [f["name"] for f in data["fields"]] == list(fields)
    assert [f["kind"] for f in data["fields"]] == ["scalar", "scalar", "color", "color"]


def test_payload_round_trips(sphere: TriMesh) -> None:
    V = sphere.vertices * 3.0 + [10.0, -2.0, 5.0]
    mesh = TriMesh(V, sphere.faces)
    signed, positive = V[:, 0] - 10.0, V[:, 1] + 10.0
    colours = np.clip((V - V.min(0)) / np.ptp(V, axis=0), 0, 1)
    data = _payload(viewer_html(mesh, {"signed": signed, "positive": positive, "colours": colours}))
    assert (data["nVertices"], data["nFaces"]) == (mesh.n_vertices, mesh.n_faces)
    P = _decode(data["positions"], "<f4").reshape(-1, 3)
    np.testing.assert_allclose(P, (V - [10.0, -2.0, 5.0]) / 3.0, atol=1e-6)  # centred, unit radius
    np.testing.assert_array_equal(_decode(data["faces"], "<u4").reshape(-1, 3), mesh.faces)

    s, p, c = data["fields"]
    a = np.abs(signed).max()
    assert s["colormap"] == "diverging" and (s["min"], s["max"]) == (-a, a) and s["labels"][1] == "0"
    assert p["colormap"] == "sequential" and (p["min"], p["max"]) == (positive.min(), positive.max())
    for field, values in ((s, signed), (p, positive)):
        q = _decode(field["data"], "<u2").astype(float) / data["levels"]
        back = field["min"] + q * (field["max"] - field["min"])
        assert np.abs(back - values).max() <= (field["max"] - field["min"]) / data["levels"]
    assert sorted(data["colormaps"]) == ["diverging", "sequential"]
    assert all(_decode(t, "u1").size == 256 * 3 for t in data["colormaps"].values())
    rgb = _decode(c["data"], "u1").reshape(-1, 3)
    assert np.abs(rgb - colours * 255).max() <= 0.5 + 1e-9


def test_colormap_option_and_constant_fields(sphere: TriMesh) -> None:
    z = sphere.vertices[:, 2]
    (f,) = _payload(viewer_html(sphere, {"z": z}, colormap="sequential"))["fields"]
    assert f["colormap"] == "sequential" and f["min"] == z.min()
    (f,) = _payload(viewer_html(sphere, {"z2": z**2}, colormap="diverging"))["fields"]
    assert f["colormap"] == "diverging" and f["min"] == -f["max"] == -np.max(z**2)
    (f,) = _payload(viewer_html(sphere, {"zero": np.zeros(sphere.n_vertices)}))["fields"]
    assert np.all(_decode(f["data"], "<u2") == 32768)  # a constant field sits mid-ramp


def test_without_fields_shows_mesh_colours_or_grey(sphere: TriMesh) -> None:
    (f,) = _payload(viewer_html(sphere, {}))["fields"]
    assert (f["name"], f["kind"]) == ("surface", "color")
    coloured = sphere.replace(colors=np.full((sphere.n_vertices, 3), 0.25))
    (f,) = _payload(viewer_html(coloured, {}))["fields"]
    assert (f["name"], f["kind"]) == ("colors", "color")
    assert set(_decode(f["data"], "u1")) == {64}


def test_page_size_for_100k_faces_and_20_fields(record_property: pytest.RecordProperty) -> None:
    mesh = shapes.grid(250, 200)
    assert mesh.n_faces == 100_000
    fields = _fields(mesh, 19)
    assert len(fields) == 20
    size = len(viewer_html(mesh, fields).encode("utf-8"))
    record_property("page_bytes_100k_faces_20_fields", size)
    assert size < 25_000_000


@pytest.mark.parametrize(
    ("values", "match"),
    [
        (np.zeros(641), r"'bad'.*\(642,\)"),  # wrong length
        (np.zeros((642, 2)), r"'bad'.*\(642, 3\)"),
        (np.zeros((3, 642)), r"'bad'.*transposed"),
        (np.array(["a"] * 642), r"'bad' must be numeric"),
        (np.r_[np.zeros(641), np.nan], r"'bad'.*1 \(641\) vertices have NaN or infinite"),
        (np.r_[np.inf, np.zeros(641)], r"'bad'.*NaN or infinite"),
        (np.full((642, 3), 1.5), r"'bad'.*\[0, 1\]"),
        (np.full((642, 3), np.nan), r"'bad'.*\[0, 1\]"),
        (np.full((642, 3), 300), r"'bad'.*0\.\.255"),
    ],
)
def test_bad_fields_raise_naming_the_field(sphere: TriMesh, values: np.ndarray, match: str) -> None:
    assert sphere.n_vertices == 642
    with pytest.raises(ArrayShapeError, match=match):
        viewer_html(sphere, {"good": sphere.vertices[:, 0], "bad": values})


def test_bad_options_raise(sphere: TriMesh) -> None:
    z = {"z": sphere.vertices[:, 2]}
    with pytest.raises(OptionError, match="colormap.*'auto', 'sequential', 'diverging'"):
        viewer_html(sphere, z, colormap="jet")  # type: ignore[arg-type]
    with pytest.raises(OptionError, match="1280 faces, more than max_faces=1000"):
        viewer_html(sphere, z, max_faces=1000)
    assert viewer_html(sphere, z, max_faces=1280)
    with pytest.raises(OptionError, match="max_faces"):
        viewer_html(sphere, z, max_faces=0)
    with pytest.raises(OptionError, match="mapping"):
        viewer_html(sphere, sphere.vertices[:, 2])  # type: ignore[arg-type]
    with pytest.raises(OptionError, match="non-empty strings"):
        viewer_html(sphere, {3: sphere.vertices[:, 2]})  # type: ignore[dict-item]
    with pytest.raises(OptionError, match="title"):
        viewer_html(sphere, z, title=None)  # type: ignore[arg-type]
    with pytest.raises(MeshError, match="TriMesh"):
        viewer_html(sphere.vertices, z)  # type: ignore[arg-type]
    with pytest.raises(MeshError, match="no faces"):
        viewer_html(TriMesh(np.eye(3), np.zeros((0, 3), dtype=int)), {})


def test_write_viewer_is_atomic(tmp_path: Path, sphere: TriMesh) -> None:
    out = tmp_path / "view.html"
    assert write_viewer(out, sphere, {"z": sphere.vertices[:, 2]}, title="first") == out
    assert "<title>first</title>" in out.read_text(encoding="utf-8")
    write_viewer(str(out), sphere, {"z": sphere.vertices[:, 2]}, title="second")  # replaces
    assert "<title>second</title>" in out.read_text(encoding="utf-8")
    with pytest.raises(ArrayShapeError):
        write_viewer(out, sphere, {"z": np.zeros(3)})
    assert "<title>second</title>" in out.read_text(encoding="utf-8")  # untouched
    assert sorted(p.name for p in tmp_path.iterdir()) == ["view.html"]  # no temporary files left


# -- in a real browser: headless Chromium through Playwright ---------------------------------


@pytest.fixture(scope="module")
def browser(tmp_path_factory: pytest.TempPathFactory):
    """A persistent headless Chromium context with a fresh profile (skips without Chromium or Playwright)."""
    if not CHROMIUM.exists() or shutil.which(str(CHROMIUM)) is None:
        pytest.skip(f"{CHROMIUM} is absent; install it with: apt-get install chromium")
    sync_api = pytest.importorskip(
        "playwright.sync_api", reason="playwright is not installed (pip install playwright)"
    )
    with sync_api.sync_playwright() as pw:
        context = pw.chromium.launch_persistent_context(
            str(tmp_path_factory.mktemp("chromium-profile")),
            executable_path=str(CHROMIUM),
            headless=True,
            args=CHROMIUM_ARGS,
            viewport={"width": 640, "height": 480},
            offline=True,
        )
        try:
            yield context
        finally:
            context.close()


class Viewer:
    """A page opened on a viewer file, recording console errors, page errors and requests."""

    def __init__(self, context, path: Path) -> None:  # noqa: ANN001 - a Playwright BrowserContext
        self.page = context.new_page()
        self.errors: list[str] = []
        self.requests: list[str] = []
        self.page.on(
            "console", lambda m: self.errors.append(f"console: {m.text}") if m.type == "error" else None
        )
        self.page.on("pageerror", lambda e: self.errors.append(f"page error: {e}"))
        self.page.on("request", lambda r: self.requests.append(r.url))
        start = time.perf_counter()
        self.page.goto(path.as_uri())
        self.page.wait_for_function("window.spmorphViewer && (spmorphViewer.ready || spmorphViewer.error)")
        self.load_seconds = time.perf_counter() - start
        self.state = self.page.evaluate(
            "({error: spmorphViewer.error, context: spmorphViewer.context, fields: spmorphViewer.fields,"
            " loadMs: spmorphViewer.loadMs})"
        )
        assert self.state["error"] is None, self.state["error"]
        assert self.state["context"] in ("webgl2", "webgl")

    def pixels(self) -> np.ndarray:
        from PIL import Image

        png = self.page.locator("#view").screenshot()
        return np.asarray(Image.open(io.BytesIO(png)).convert("RGB")).astype(int)

    def check_clean(self) -> None:
        assert self.errors == []
        assert all(u.startswith(("file:", "data:", "blob:", "about:")) for u in self.requests), self.requests

    def close(self) -> None:
        self.page.close()


def _drawn_fraction(img: np.ndarray) -> float:
    return float(np.mean(np.abs(img - BACKGROUND).max(axis=2) > 8))


def _changed_fraction(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.mean(np.abs(a - b).max(axis=2) > 8))


@pytest.mark.slow
def test_browser_draws_and_switches_fields(browser, tmp_path: Path, sphere: TriMesh) -> None:  # noqa: ANN001
    mesh = shapes.icosphere(4)
    V = mesh.vertices
    fields = {"x": V[:, 0], "height": V[:, 2] + 2.0, "colours": (V + 1) / 2}
    path = write_viewer(tmp_path / "sphere.html", mesh, fields, title="A sphere")
    v = Viewer(browser, path)
    try:
        page = v.page
        assert v.state["fields"] == list(fields)
        assert page.text_content("#title") == "A sphere"
        assert page.text_content("#field-name") == "x"
        assert page.is_visible("#colorbar")
        assert (page.text_content("#cb-min"), page.text_content("#cb-mid")) == ("-1", "0")
        first = v.pixels()
        assert _drawn_fraction(first) > 0.2  # the sphere covers much of the canvas

        page.select_option("#field", "height")  # through the <select>
        assert page.evaluate("spmorphViewer.field") == "height"
        assert page.text_content("#cb-mid") == ""  # sequential: no centre label
        second = v.pixels()
        assert _changed_fraction(first, second) > 0.1
        assert _drawn_fraction(second) > 0.2

        page.evaluate("spmorphViewer.setField('colours')")  # through the JS API
        assert page.input_value("#field") == "colours"
        assert page.text_content("#field-name") == "colours (colours)"
        assert not page.is_visible("#colorbar")
        third = v.pixels()
        assert _changed_fraction(second, third) > 0.1
        with pytest.raises(Exception, match="unknown field"):
            page.evaluate("spmorphViewer.setField('nope')")
        v.errors.clear()  # that error was on purpose

        box = page.locator("#view").bounding_box()
        cx, cy = box["x"] + box["width"] / 2, box["y"] + box["height"] / 2
        frames = page.evaluate("spmorphViewer.frames")
        page.mouse.move(cx, cy)
        page.mouse.down()
        page.mouse.move(cx + 120, cy + 40, steps=6)
        page.mouse.up()
        page.wait_for_function(f"spmorphViewer.frames > {frames}")
        rotated = v.pixels()
        assert _changed_fraction(third, rotated) > 0.05
        frames = page.evaluate("spmorphViewer.frames")
        page.mouse.wheel(0, 600)  # zoom out: the sphere shrinks
        page.wait_for_function(f"spmorphViewer.frames > {frames}")
        assert _drawn_fraction(v.pixels()) < _drawn_fraction(rotated) - 0.05
        v.check_clean()
    finally:
        v.close()


@pytest.mark.slow
def test_browser_loads_100k_faces_20_fields(
    browser,  # noqa: ANN001
    tmp_path: Path,
    record_property: pytest.RecordProperty,
) -> None:
    mesh = shapes.grid(250, 200)
    fields = _fields(mesh, 19)
    path = write_viewer(tmp_path / "grid.html", mesh, fields)
    v = Viewer(browser, path)
    try:
        record_property("page_bytes", path.stat().st_size)
        record_property("load_seconds", round(v.load_seconds, 3))
        record_property("first_frame_ms_since_navigation", v.state["loadMs"])
        assert v.load_seconds < 30, f"the page took {v.load_seconds:.1f} s to show its first frame"
        assert len(v.state["fields"]) == 20
        first = v.pixels()
        assert _drawn_fraction(first) > 0.1
        v.page.select_option("#field", "distance")
        assert _changed_fraction(first, v.pixels()) > 0.05
        v.check_clean()
    finally:
        v.close()


def test_caption_is_shown_escaped_under_the_title(sphere: TriMesh) -> None:
    page = viewer_html(sphere, {"z": sphere.vertices[:, 2]}, title="t", caption="φ₁ <b>bold</b> & more")
    assert '<p id="caption">φ₁ &lt;b&gt;bold&lt;/b&gt; &amp; more</p>' in page
    assert 'id="caption"' not in viewer_html(sphere, {"z": sphere.vertices[:, 2]})
    with pytest.raises(OptionError, match="caption must be a string"):
        viewer_html(sphere, {"z": sphere.vertices[:, 2]}, caption=3)  # type: ignore[arg-type]
