"""``read``, ``read_point_cloud`` and ``write``: format dispatch, error policy, atomic output."""

from __future__ import annotations

import logging
import os
from pathlib import Path
from typing import Literal, cast, get_args

import numpy as np

from .._files import atomic_output
from ..errors import FormatError, MeshError, OptionError, check_choice
from ..geometry.mesh import PointCloud, TriMesh
from ._common import DEFAULT_MAX_BYTES, MeshData, max_bytes
from ._obj import ObjData
from ._points import POINT_SET_FORMATS, read_npy, read_xyz

__all__ = [
    "FORMATS",
    "POINT_FORMATS",
    "MeshFormat",
    "format_of",
    "read",
    "read_point_cloud",
    "write",
    "DEFAULT_MAX_BYTES",
    "max_bytes",
]

logger = logging.getLogger("spmorph.io")

MeshFormat = Literal["ply", "obj", "off", "stl", "vtk", "vtp", "vtu"]
#: The formats :func:`read` and :func:`write` know, by name (and file suffix).
FORMATS: tuple[str, ...] = get_args(MeshFormat)
#: The formats :func:`read_point_cloud` knows: mesh formats with vertices, and point sets.
POINT_FORMATS: tuple[str, ...] = ("ply", "obj", "off", "vtk", "vtp", "vtu", "xyz", "npy")


def format_of(path: str | os.PathLike[str], format: str | None = None) -> str:
    """The format name for ``path``: ``format`` if given, else its suffix (case-insensitive).

    Raises
    ------
    OptionError
        If the name or suffix is not one of :data:`FORMATS`.

    Examples
    --------
    >>> format_of("Face.PLY"), format_of("mesh.dat", "obj")
    ('ply', 'obj')
    """
    if format is not None:
        return check_choice("format", str(format).lower(), FORMATS)
    suffix = Path(path).suffix.lower().lstrip(".")
    if suffix not in FORMATS:
        listed = ", ".join(repr(f) for f in FORMATS)
        shown = f"suffix {'.' + suffix!r}" if suffix else "no suffix"
        raise OptionError(f"{path}: cannot tell the format from its {shown}; "
                          f"pass format= one of {listed}")
    return suffix


def _read_data(path: Path, fmt: str, *, faces: bool) -> tuple[MeshData, ObjData | None]:
    """The format reader's record, and for OBJ the parsed file with its per-corner UVs.

    Every reader opens its file through :func:`spmorph.io._common.open_input`
    (regular files only, at most :func:`max_bytes`).
    """
    if fmt == "ply":
        from ._ply import read_ply

        return read_ply(path, faces=faces), None
    if fmt == "obj":
        from ._obj import read_obj

        obj, data = read_obj(path)
        return data, obj
    if fmt == "off":
        from ._off import read_off

        return read_off(path, faces=faces), None
    if fmt == "stl":
        from ._stl import read_stl

        return read_stl(path), None
    if fmt == "vtk":
        from ._vtk import read_vtk

        return read_vtk(path, faces=faces), None
    from ._vtkxml import read_vtk_xml

    return read_vtk_xml(path, fmt, faces=faces), None


def read(
    path: str | os.PathLike[str],
    *,
    format: MeshFormat | None = None,
    texture_colors: bool = False,
    texture: str | os.PathLike[str] | None = None,
    allow_external_textures: bool = False,
) -> TriMesh:
    r"""Read a triangle mesh from a PLY, OBJ, OFF, STL, legacy VTK, VTP or VTU file.

    Parameters
    ----------
    path : str or path-like
        The file: a regular file (FIFOs, devices and sockets are refused, so
        that nothing blocks or reads without end).  Its suffix (any case)
        gives the format unless ``format`` is given.
    format : {"ply", "obj", "off", "stl", "vtk", "vtp", "vtu"}, optional
        The format, overriding the suffix.
    texture_colors : bool, default False
        OBJ only: bake the texture image into per-vertex colours, replacing
        any ``v x y z r g b`` colours (the mean
        of bilinear samples at the vertex's face-corner UVs; see
        :func:`spmorph.io.texture.bake_texture_colors`).  The image is
        ``texture`` if given, else the ``map_Kd`` of the materials the faces
        use (from the ``mtllib`` beside the file), else the one image beside
        the file named ``<stem>``, ``<stem>_texture`` or ``<stem>_diffuse``
        for its stem or a ``_``-separated prefix of it
        (``spot_triangulated.obj`` finds ``spot_texture.png``).
    texture : str or path-like, optional
        The texture image to bake; implies ``texture_colors=True``.  Taken
        as given (it is the caller's choice, not the file's).
    allow_external_textures : bool, default False
        Let the file's ``mtllib`` and ``map_Kd`` paths lead outside the
        OBJ file's folder (``../``, absolute paths, symbolic links out of
        it); by default they are refused, so that a downloaded model cannot
        make spmorph read other files.  CLI: ``--allow-external-textures``.

    Returns
    -------
    TriMesh
        Vertices in file order (STL: exactly equal positions merged, in
        order of first appearance); polygons fan-triangulated; ``colors``
        and ``uvs`` when the file has them (OBJ: a vertex's ``vt`` if
        unique, else its first corner's).

    Raises
    ------
    MissingFileError
        No such file; a :class:`FileNotFoundError` too.
    FilePermissionError
        The file may not be read; a :class:`PermissionError` too.
    FormatError
        The file is not a regular file, is malformed, truncated, or has no
        faces; or its size, its parse, or the element counts its header
        declares would need more memory than :func:`~spmorph.io.max_bytes`
        (``SPMORPH_MAX_BYTES``, default 4 GiB), checked before anything is
        allocated.  The message names the file (and the line, for text
        formats).
    MeshError
        The data parse but do not make a valid mesh (NaN coordinates, a
        face index out of range in a binary file); the message names the file.
    OptionError
        Unknown ``format``, or ``texture_colors`` for a format other than OBJ.

    Notes
    -----
    Nothing is ever unpickled or executed.  See :mod:`spmorph.io` for the
    library behind each format and why.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     obj = pathlib.Path(tmp) / "tri.obj"
    ...     _ = obj.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    ...     mesh = read(obj)
    >>> mesh.n_vertices, mesh.faces.tolist()
    (3, [[0, 1, 2]])
    """
    path = Path(path)
    fmt = format_of(path, format)
    bake = bool(texture_colors) or texture is not None
    if bake and fmt != "obj":
        raise OptionError(f"texture_colors is supported for OBJ files only, not {fmt!r}")
    data, obj = _read_data(path, fmt, faces=True)
    if data.faces is None or len(data.faces) == 0:
        raise FormatError(path, "the file has no faces (a point cloud? use spmorph.io.read_point_cloud)")
    colors = data.colors
    if bake:
        from ._obj import find_texture
        from .texture import bake_texture_colors, load_texture

        obj = cast(ObjData, obj)  # fmt == "obj"
        if not (obj.corner_uv >= 0).any():
            raise FormatError(path, "texture_colors=True, but no face corner has a texture coordinate (vt)")
        image_path = (Path(texture) if texture is not None
                      else find_texture(path, obj, allow_external=bool(allow_external_textures)))
        has_uv = (obj.corner_uv >= 0)[..., None]
        cuv = np.where(has_uv, obj.uv_table[np.maximum(obj.corner_uv, 0)], np.nan)
        colors = bake_texture_colors(load_texture(image_path), obj.faces, cuv, data.vertices.shape[0])
        logger.debug("%s: baked %s into vertex colours", path, image_path)
    try:
        return TriMesh(data.vertices, data.faces, colors=colors, uvs=data.uvs)
    except MeshError as exc:
        raise exc.with_path(str(path)) from None


def read_point_cloud(path: str | os.PathLike[str], *,
                     format: Literal["ply", "obj", "off", "vtk", "vtp", "vtu", "xyz", "npy"] | None = None
                     ) -> PointCloud:
    r"""Read the vertices of a mesh file, or a point set, as a point cloud (faces are ignored).

    Mesh files: PLY, OBJ, OFF, VTK, VTP or VTU.

    Parameters
    ----------
    path : str or path-like
    format : {"ply", "obj", "off", "vtk", "vtp", "vtu", "xyz", "npy"}, optional
        Overrides the suffix.  ``xyz``: text, ``x y z`` per line (spaces,
        tabs or commas; ``#`` comments; further columns ignored); ``npy``:
        an ``(n, 3)`` NumPy array (never unpickled).

    Returns
    -------
    PointCloud
        Points in file order, with normals (PLY ``nx ny nz``, ``NOFF``, VTK
        ``NORMALS``) and colours when the file has them.

    Raises
    ------
    FormatError, MeshError, OptionError
        As for :func:`read`.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     off = pathlib.Path(tmp) / "pts.off"
    ...     _ = off.write_text("OFF\n2 0 0\n0 0 0\n1 2 3\n")
    ...     cloud = read_point_cloud(off)
    >>> cloud.points.tolist()
    [[0.0, 0.0, 0.0], [1.0, 2.0, 3.0]]
    """
    path = Path(path)
    if format is not None:
        fmt = check_choice("point-cloud format", str(format).lower(), POINT_FORMATS)
    elif path.suffix.lower().lstrip(".") in POINT_SET_FORMATS:
        fmt = path.suffix.lower().lstrip(".")
    else:
        fmt = check_choice("point-cloud format", format_of(path), POINT_FORMATS)
    if fmt in POINT_SET_FORMATS:
        data = read_xyz(path) if fmt == "xyz" else read_npy(path)
    else:
        data, _ = _read_data(path, fmt, faces=False)
    try:
        return PointCloud(data.vertices, normals=data.normals, colors=data.colors)
    except MeshError as exc:
        raise exc.with_path(str(path)) from None


def write(
    path: str | os.PathLike[str],
    mesh: TriMesh,
    *,
    format: MeshFormat | None = None,
    binary: bool | None = None,
    colors: bool | None = None,
    overwrite: bool = False,
) -> None:
    """Write a triangle mesh, atomically.

    Parameters
    ----------
    path : str or path-like
        The output file; its suffix gives the format unless ``format`` is given.
    mesh : TriMesh
    format : {"ply", "obj", "off", "stl", "vtk", "vtp", "vtu"}, optional
    binary : bool, optional
        Binary PLY (little-endian), STL, legacy VTK (big-endian), VTP and
        VTU (appended raw data, zlib-compressed); False for their ASCII
        forms.  The default is binary, except for legacy ``.vtk``, which is
        ASCII (the only form lapy's ``TriaMesh.read_vtk`` reads).  OBJ and
        OFF are always text.
    colors : bool, optional
        Write the mesh's vertex colours.  The default writes them where the
        usual readers of the format understand them: every format but OFF,
        which is written as plain ``OFF`` (``COFF`` is read by neither lapy
        nor VTK) unless ``colors=True``.  ``colors=False`` drops them
        everywhere.  CLI: ``spmorph convert --colors``.
    overwrite : bool, default False
        Replace an existing file; otherwise an existing ``path`` raises
        :class:`~spmorph.errors.OutputExistsError`.

    Notes
    -----
    What each format keeps:

    ========  ======================  ===============  ========
    format    positions               colours          uvs
    ========  ======================  ===================  ========
    ply       float64 (exact)         uchar (8-bit)        s, t
    obj       shortest repr (exact)   float (exact)        vt
    off       shortest repr (exact)   COFF 0..255, if      ST
                                      ``colors=True``
    stl       binary float32; ASCII   —                    —
              shortest repr (exact)
    vtk       double (exact)          uint8 ``RGB(A)``     uvs
                                      ``SCALARS``
    vtp, vtu  Float64 (exact)         UInt8 ``RGB(A)``     uvs
    ========  ======================  ===================  ========

    8-bit colours are ``round(255 c)``.  The data go to a temporary file in
    the same directory, which is renamed over ``path`` only when complete;
    on any error it is removed and ``path`` is untouched.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> mesh = TriMesh([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]], colors=[[255, 0, 0]] * 3)
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     write(pathlib.Path(tmp) / "tri.ply", mesh)
    ...     again = read(pathlib.Path(tmp) / "tri.ply")
    >>> again.colors[0].tolist()
    [1.0, 0.0, 0.0]
    """
    if not isinstance(mesh, TriMesh):
        raise TypeError(f"write() needs a TriMesh; got {type(mesh).__name__}")
    path = Path(path)
    fmt = format_of(path, format)
    comment = _comment()
    V = np.asarray(mesh.vertices)
    F = np.asarray(mesh.faces)
    C = None if mesh.colors is None else np.asarray(mesh.colors)
    UV = None if mesh.uvs is None else np.asarray(mesh.uvs)
    if colors is None:
        if fmt == "off" and C is not None:
            logger.info(
                "%s: written as plain OFF without its vertex colours; pass colors=True for COFF", path
            )
        keep = fmt != "off"
    else:
        keep = bool(colors)
    if not keep:
        C = None
    as_binary = (fmt != "vtk") if binary is None else bool(binary)
    with atomic_output(path, overwrite=overwrite) as tmp:
        _write_data(tmp, fmt, mesh, V, F, C, UV, binary=as_binary, comment=comment)
    logger.debug("wrote %s (%s, %d vertices, %d faces)", path, fmt, mesh.n_vertices, mesh.n_faces)


def _comment() -> str:
    from importlib.metadata import PackageNotFoundError, version

    try:
        v = version("spmorph")
    except PackageNotFoundError:  # a source tree
        v = "0+unknown"
    return f"written by spmorph {v}"


def _write_data(tmp: Path, fmt: str, mesh: TriMesh, V: np.ndarray, F: np.ndarray, C: np.ndarray | None,
                UV: np.ndarray | None, *, binary: bool, comment: str) -> None:
    if fmt == "ply":
        from ._ply import write_ply

        write_ply(tmp, V, F, C, UV, binary=binary, comment=comment)
    elif fmt == "obj":
        from ._obj import write_obj

        write_obj(tmp, V, F, C, UV, comment=comment)
    elif fmt == "off":
        from ._off import write_off

        write_off(tmp, V, F, C, UV, comment=comment)
    elif fmt == "stl":
        from ._stl import write_stl

        if C is not None or UV is not None:
            logger.info("%s: STL stores no vertex colours or texture coordinates; they are not written", tmp)
        write_stl(tmp, V, F, np.asarray(mesh.face_normals), binary=binary, comment=comment)
    elif fmt == "vtk":
        from ._vtk import write_vtk

        write_vtk(tmp, V, F, C, UV, binary=binary, comment=comment)
    else:
        from ._vtkxml import write_vtk_xml

        write_vtk_xml(tmp, fmt, V, F, C, UV, binary=binary, comment=comment)
