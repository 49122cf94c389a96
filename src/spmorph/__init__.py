"""spmorph: discrete Laplace–Beltrami operators on meshes and point clouds, and their spectra."""

import logging as _logging
from importlib.metadata import PackageNotFoundError as _PackageNotFoundError
from importlib.metadata import version as _installed_version

from . import descriptors, errors, geometry, viz
from .applications import sharpen
from .errors import SpmorphError
from .geometry import PointCloud, TriMesh, shapes
from .io import as_mesh, as_point_cloud, datasets, read, write
from .operators import LaplaceOperator, laplacian
from .spectral import Spectrum, eigs

# library logging stays silent unless the application configures it
_logging.getLogger(__name__).addHandler(_logging.NullHandler())

try:
    __version__ = _installed_version("spmorph")
except _PackageNotFoundError:  # running from a source tree without installation
    __version__ = "0+unknown"

__all__ = [
    "__version__",
    "SpmorphError",
    "TriMesh",
    "PointCloud",
    "errors",
    "descriptors",
    "viz",
    "geometry",
    "shapes",
    "datasets",
    "read",
    "write",
    "as_mesh",
    "as_point_cloud",
    "LaplaceOperator",
    "laplacian",
    "Spectrum",
    "eigs",
    "sharpen",
]
