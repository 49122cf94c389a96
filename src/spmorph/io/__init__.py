"""Files ⇄ geometry: read and write triangle meshes and point clouds.

:func:`read` returns a :class:`~spmorph.geometry.TriMesh`, :func:`write`
stores one (atomically), :func:`read_point_cloud` returns the vertices of a
file as a :class:`~spmorph.geometry.PointCloud`; :mod:`spmorph.io.datasets`
finds and loads the sample meshes.  The format comes from the file suffix,
in any case, unless ``format=`` names one of ``"ply"``, ``"obj"``, ``"off"``,
``"stl"``, ``"vtk"``, ``"vtp"``, ``"vtu"``.  :func:`as_mesh` and
:func:`as_point_cloud` take the objects of trimesh, PyVista, meshio, lapy and
Open3D.

Which library reads what, and why
---------------------------------
PLY — plyfile
    A small, well-kept library that reads every PLY variant (ASCII, binary
    little- and big-endian, any property types) and exposes the elements as
    numpy structured arrays.  Triangle faces are read through its
    memory-mapped fixed-list-length fast path (``known_list_len``) and
    handed to :class:`~spmorph.geometry.TriMesh` as views, so that its copy
    is the only one (about 2 ms for a million faces before that copy and
    its checks; see ``benchmarks/bench_io.py``); files with polygon faces
    fall back to plyfile's general reader (about 3 s per million faces) and
    are fan-triangulated.  Writing uses plyfile for the
    header and numpy for the body, because plyfile serializes list
    properties one face at a time.  Vertex colours (``red green blue
    [alpha]``, uchar, ushort or float) and texture coordinates (``s t``,
    ``u v``, ``texture_u texture_v``) are read; colours are written as uchar.
OBJ — spmorph's own reader and writer
    trimesh splits and duplicates vertices per texture coordinate (with
    trimesh 5.2.5 the ICT rig's 26,719 vertices become 28,911 with
    ``process=False``, 257,701 with ``maintain_order=True``), and meshio
    fails when a file has a different number of ``vt`` than ``v`` lines
    (Spot: 2,930 ``v``, 3,225 ``vt``).  Spectral
    processing needs the file's vertices as they are, so spmorph parses OBJ
    itself, vectorized with numpy: ``v`` lines kept in order, faces ``v``,
    ``v/vt``, ``v//vn``, ``v/vt/vn`` with negative (relative) indices,
    polygons fan-triangulated, texture coordinates kept per face corner
    (so that ``texture_colors=True`` can bake the texture image into vertex
    colours), the ``v x y z r g b`` colour extension.
OFF — spmorph's own reader and writer
    meshio's OFF reader accepts triangles only, needs the count line split
    by single spaces, knows neither ``COFF`` colours nor counts on the
    header line, and parses numbers with ``np.fromfile(sep=" ")``, which
    stops at a bad token with only a DeprecationWarning; the format is
    small enough to parse here (``[ST][C][N]OFF``, polygons, comments).
Legacy VTK, VTP, VTU, STL — spmorph's own readers and writers
    meshio reads no POLYDATA and no ``.vtp``, and it (like VTK) allocates
    what headers declare; these small documented formats are parsed here
    with every count checked against :func:`max_bytes` first, compressed
    blocks inflated with an output bound, and errors naming the line.
    ``.vtk`` is written as ASCII POLYDATA 4.2 by default (what lapy reads).
    See ``docs/io.md`` for the measurements beside PyVista.
Texture images — Pillow
    Imported only when a texture is baked.

Errors
------
Only regular files are read (FIFOs and devices are refused; a missing file
is a :class:`~spmorph.errors.MissingFileError`, also a FileNotFoundError).
Any malformed input (garbage bytes, truncation, wrong counts,
bad numbers, indices out of range) raises
:class:`~spmorph.errors.FormatError` naming the file, and the line for the
text formats; data that parse but make no valid mesh raise the
:class:`~spmorph.errors.MeshError` of the
:class:`~spmorph.geometry.TriMesh` constructor, naming the file.  Nothing
is unpickled.

Resource limit
--------------
Before reading, a file larger than :func:`max_bytes`, or whose header
declares element counts (PLY elements, OFF counts, VTK ``POINTS`` and
``CELLS``, VTP/VTU ``NumberOf...``, the triangle count of a binary STL), or
whose text parse (estimated from its bytes and words) would need more memory
than it, is refused with a
:class:`~spmorph.errors.FormatError` naming the file, the element and the
size.  The limit is ``$SPMORPH_MAX_BYTES`` (bytes), else
:data:`DEFAULT_MAX_BYTES` (4 GiB).

Examples
--------
>>> import tempfile, pathlib, spmorph
>>> mesh = spmorph.shapes.icosphere(1)
>>> with tempfile.TemporaryDirectory() as tmp:
...     spmorph.io.write(pathlib.Path(tmp) / "ico.ply", mesh)
...     again = spmorph.io.read(pathlib.Path(tmp) / "ico.ply")
>>> again.n_faces, bool((again.vertices == mesh.vertices).all())
(80, True)
"""


from ..errors import DataNotFoundError
from . import datasets, texture
from ._api import (
    DEFAULT_MAX_BYTES,
    FORMATS,
    POINT_FORMATS,
    MeshFormat,
    format_of,
    max_bytes,
    read,
    read_point_cloud,
    write,
)
from ._convert import as_mesh, as_point_cloud
from ._obj import ObjData, parse_obj
from ._points import POINT_SET_FORMATS
from .texture import bake_texture_colors, load_texture

__all__ = [
    "FORMATS",
    "POINT_FORMATS",
    "POINT_SET_FORMATS",
    "MeshFormat",
    "format_of",
    "read",
    "read_point_cloud",
    "write",
    "as_mesh",
    "as_point_cloud",
    "max_bytes",
    "DEFAULT_MAX_BYTES",
    "datasets",
    "texture",
    "DataNotFoundError",
    "bake_texture_colors",
    "load_texture",
    "ObjData",
    "parse_obj",
]
