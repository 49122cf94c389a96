"""The sample meshes of ``../shared/data``: where they are, what they are, and loading them.

The meshes are not part of the repository.  :func:`data_dir` finds their
folder from the environment variable ``SPMORPH_DATA``, else
``<repository>/../shared/data``, else ``<cwd>/../shared/data``.  The
:data:`REGISTRY` records each mesh's file, licence and documented counts and
topology (from the folder's ``README.md``), so tests can check a loaded mesh
against them.

Examples
--------
>>> "spot" in names()
True
>>> REGISTRY["ict_face"].n_vertices, REGISTRY["ict_face"].euler_characteristic
(9409, -2)
"""

from __future__ import annotations

import os as _os
import types as _types
from collections.abc import Mapping as _Mapping
from dataclasses import dataclass as _dataclass
from pathlib import Path as _Path
from typing import TYPE_CHECKING as _TYPE_CHECKING
from typing import Any as _Any

from ..errors import DataNotFoundError
from ..errors import OptionError as _OptionError

if _TYPE_CHECKING:
    from ..geometry.mesh import TriMesh

__all__ = [
    "DataNotFoundError",
    "Dataset",
    "REGISTRY",
    "ENV_VAR",
    "data_dir",
    "names",
    "available",
    "info",
    "path",
    "load",
]

#: The environment variable naming the sample data folder.
ENV_VAR = "SPMORPH_DATA"


@_dataclass(frozen=True)
class Dataset:
    """A sample mesh and what its README documents about it.

    Counts are of the mesh as :func:`spmorph.io.read` returns it (polygons
    fan-triangulated); topology fields are None where the README does not
    state them.

    Attributes
    ----------
    name : str
        Registry key.
    filename : str
        File in the data folder.
    description : str
    licence : str
    source : str
        Where it comes from (and whom to credit).
    n_vertices, n_faces : int
        Vertices and triangles.
    n_polygons : int or None
        Faces in the file before triangulation, where that differs.
    genus, n_boundary_loops, euler_characteristic : int or None
    closed : bool or None
    texture : str or None
        Texture image in the data folder, for ``texture_colors=True``.
    color : {"uv", "uv+texture", "rgb"} or None
        What colour information the file carries.
    sha256_prefix : str
    """

    name: str
    filename: str
    description: str
    licence: str
    source: str
    n_vertices: int
    n_faces: int
    n_polygons: int | None = None
    genus: int | None = None
    n_boundary_loops: int | None = None
    euler_characteristic: int | None = None
    closed: bool | None = None
    texture: str | None = None
    color: str | None = None
    sha256_prefix: str = ""


_CRANE = "Keenan Crane's 3D model repository (cs.cmu.edu/~kmcrane/Projects/ModelRepository)"
_LAPY = "Deep-MI/LaPy data/"

_ENTRIES = (
    Dataset(
        "mediapipe_face",
        "mediapipe_canonical_face_model.obj",
        "MediaPipe canonical face model (about cm)",
        "Apache-2.0",
        "google-ai-edge/mediapipe mediapipe/modules/face_geometry/data/",
        468,
        898,
        genus=0,
        n_boundary_loops=1,
        euler_characteristic=1,
        closed=False,
        color="uv",
        sha256_prefix="8bac8044",
    ),
    Dataset(
        "ict_head",
        "ict_generic_neutral_mesh.obj",
        "ICT-FaceKit neutral head rig, 56 parts; the face is vertices 0..9408, polygons 0..9229",
        "MIT, (c) 2020 USC ICT",
        "ICT-VGL/ICT-FaceKit FaceXModel/",
        26719,
        52220,
        n_polygons=26384,
        color="uv",
        sha256_prefix="eedbc257",
    ),
    Dataset(
        "ict_face",
        "ict_face_generic_neutral_mesh.ply",
        "face region of the ICT neutral mesh, quads split (0,1,2),(0,2,3); disk with 3 holes "
        "(eyes, mouth); area 836.8",
        "MIT, (c) 2020 USC ICT",
        "ICT-VGL/ICT-FaceKit FaceXModel/",
        9409,
        18460,
        genus=0,
        n_boundary_loops=4,
        euler_characteristic=-2,
        closed=False,
        sha256_prefix="2c255563",
    ),
    Dataset(
        "ogre",
        "ogre_bs_rest.obj",
        "Jerry the Ogre head, rest pose (ogre_README.txt)",
        "public domain",
        _CRANE,
        19985,
        39856,
        genus=0,
        n_boundary_loops=1,
        euler_characteristic=1,
        closed=False,
        texture="ogre_diffuse.png",
        color="uv+texture",
        sha256_prefix="856b7146",
    ),
    Dataset(
        "ogre_colors",
        "ogre_rest_vertex_colors.ply",
        "the ogre with its texture baked to per-vertex RGB (smooth skin tones)",
        "public domain",
        _CRANE,
        19985,
        39856,
        color="rgb",
        sha256_prefix="4e07950a",
    ),
    Dataset(
        "spot",
        "spot_triangulated.obj",
        "Spot the cow (spot_README.txt)",
        "public domain (CC0)",
        _CRANE,
        2930,
        5856,
        genus=0,
        n_boundary_loops=0,
        euler_characteristic=2,
        closed=True,
        texture="spot_texture.png",
        color="uv+texture",
        sha256_prefix="0738b5e8",
    ),
    Dataset(
        "spot_colors",
        "spot_vertex_colors.ply",
        "Spot with the texture baked to per-vertex RGB (piecewise-constant patches, sharp borders)",
        "public domain (CC0)",
        _CRANE,
        2930,
        5856,
        color="rgb",
        sha256_prefix="9b8e0d44",
    ),
    Dataset(
        "bob",
        "bob_tri.obj",
        "Bob (bob_README.txt)",
        "CC0 1.0",
        _CRANE,
        5344,
        10688,
        genus=1,
        n_boundary_loops=0,
        euler_characteristic=0,
        closed=True,
        texture="bob_diffuse.png",
        color="uv+texture",
        sha256_prefix="2b15031b",
    ),
    Dataset(
        "bob_colors",
        "bob_vertex_colors.ply",
        "Bob with the texture baked to per-vertex RGB",
        "CC0 1.0",
        _CRANE,
        5344,
        10688,
        color="rgb",
        sha256_prefix="56f223c8",
    ),
    Dataset(
        "lapy_torus",
        "lapy_torus.off",
        "torus",
        "MIT",
        _LAPY,
        576,
        1152,
        euler_characteristic=0,
        sha256_prefix="384d121c",
    ),
    Dataset(
        "lapy_square",
        "lapy_square-mesh.off",
        "unit square [0,1]^2",
        "MIT",
        _LAPY,
        415,
        768,
        n_boundary_loops=1,
        sha256_prefix="4f5c4d1a",
    ),
    Dataset(
        "lapy_icosahedron",
        "lapy_icosahedron.off",
        "icosahedron",
        "MIT",
        _LAPY,
        12,
        20,
        sha256_prefix="f22eab7c",
    ),
)

#: Every known sample mesh by name (read-only).
REGISTRY: _Mapping[str, Dataset] = _types.MappingProxyType({d.name: d for d in _ENTRIES})
_BY_FILENAME = {d.filename: d for d in _ENTRIES}


def _candidates() -> list[tuple[str, _Path]]:
    repo = _Path(__file__).resolve().parents[3]  # src/spmorph/io/datasets.py -> the repository root
    return [
        ("<repository>/../shared/data", repo.parent / "shared" / "data"),
        ("<cwd>/../shared/data", _Path.cwd().parent / "shared" / "data"),
    ]


def data_dir() -> _Path:
    """The sample data folder.

    ``$SPMORPH_DATA`` if set, else the first existing of
    ``<repository root>/../shared/data`` and ``<cwd>/../shared/data``.  The
    first default only exists for a source checkout (an editable install):
    after ``pip install spmorph`` the package lives in ``site-packages``,
    beside no data folder, so set ``SPMORPH_DATA``.

    Returns
    -------
    pathlib.Path

    Raises
    ------
    DataNotFoundError
        If ``$SPMORPH_DATA`` names no folder, or neither default exists.
        The message lists the places looked at.

    Examples
    --------
    >>> import tempfile
    >>> from unittest import mock
    >>> import os
    >>> from pathlib import Path
    >>> with tempfile.TemporaryDirectory() as tmp, mock.patch.dict(os.environ, {"SPMORPH_DATA": tmp}):
    ...     print(data_dir() == Path(tmp), available())
    True []
    """
    env = _os.environ.get(ENV_VAR)
    if env:
        d = _Path(env).expanduser()
        if not d.is_dir():
            raise DataNotFoundError(
                f"the sample data folder {d} (from ${ENV_VAR}) does not exist; "
                f"set {ENV_VAR} to the folder holding the sample meshes"
            )
        return d
    looked = []
    for label, d in _candidates():
        if d.is_dir():
            return d
        looked.append(f"{d} ({label})")
    checkout = "" if (_Path(__file__).resolve().parents[3] / "pyproject.toml").is_file() else (
        " (the default location only works from a source checkout; this spmorph is installed without one)")
    raise DataNotFoundError(
        "the sample data folder was not found; looked in " + " and ".join(looked) + checkout
        + f"; set {ENV_VAR}=/path/to/data (the folder with the sample meshes and their README.md)"
    )


def names() -> list[str]:
    """All registered sample mesh names, present or not.

    Returns
    -------
    list of str

    Examples
    --------
    >>> names()[:3]
    ['mediapipe_face', 'ict_head', 'ict_face']
    """
    return list(REGISTRY)


def available() -> list[str]:
    """The registered names whose files are present (empty when the data folder is absent).

    Returns
    -------
    list of str

    Examples
    --------
    >>> set(available()) <= set(names())
    True
    """
    try:
        d = data_dir()
    except DataNotFoundError:
        return []
    return [n for n, ds in REGISTRY.items() if (d / ds.filename).is_file()]


def info(name: str) -> Dataset:
    """The registry record of ``name`` (a registered name or its file name).

    Parameters
    ----------
    name : str

    Returns
    -------
    Dataset

    Raises
    ------
    OptionError
        Unknown name; the message lists the known ones.

    Examples
    --------
    >>> rec = info("bob")
    >>> rec.filename, rec.genus, rec.licence
    ('bob_tri.obj', 1, 'CC0 1.0')
    """
    if name in REGISTRY:
        return REGISTRY[name]
    if name in _BY_FILENAME:
        return _BY_FILENAME[name]
    listed = ", ".join(repr(n) for n in REGISTRY)
    raise _OptionError(f"unknown sample mesh {name!r}; known ones are {listed}")


def path(name: str) -> _Path:
    """The file of sample mesh ``name``.

    Parameters
    ----------
    name : str
        A registered name (:func:`names`) or its file name.

    Returns
    -------
    pathlib.Path

    Raises
    ------
    OptionError
        Unknown name.
    DataNotFoundError
        The folder or the file is absent.

    Examples
    --------
    >>> p = path("spot") if "spot" in available() else None
    >>> p is None or p.name == "spot_triangulated.obj"
    True
    """
    ds = info(name)
    p = data_dir() / ds.filename
    if not p.is_file():
        raise DataNotFoundError(f"{p}: sample mesh {ds.name!r} is not in the data folder")
    return p


def load(name: str, **read_kwargs: _Any) -> TriMesh:
    """Read sample mesh ``name`` with :func:`spmorph.io.read`.

    With ``texture_colors=True`` and no ``texture=``, the registered texture
    image is used (the ogre's ``.mtl`` is not shipped, and Spot has none).

    Parameters
    ----------
    name : str
        A registered name (see :func:`names`) or its file name.
    **read_kwargs
        Passed to :func:`spmorph.io.read`.

    Returns
    -------
    TriMesh

    Raises
    ------
    OptionError, DataNotFoundError
        As for :func:`path`; and whatever :func:`spmorph.io.read` raises.

    Examples
    --------
    >>> spot = load("spot", texture_colors=True) if "spot" in available() else None
    >>> spot is None or (spot.n_vertices, spot.genus, spot.colors.shape) == (2930, 0, (2930, 3))
    True
    """
    from ._api import read

    ds = info(name)
    p = path(ds.name)
    if read_kwargs.get("texture_colors") and read_kwargs.get("texture") is None and ds.texture:
        read_kwargs["texture"] = p.parent / ds.texture
    return read(p, **read_kwargs)
