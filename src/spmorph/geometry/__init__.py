"""What a shape is: meshes, point clouds, measures, topology, validation, analytic shapes."""

from . import curvature, edits, measures, sampling, shapes, topology
from .curvature import (
    Curvatures,
    curvatures,
    gaussian_curvature,
    mean_curvature,
    mixed_areas,
    principal_curvatures,
    vertex_normals,
)
from .edits import decimate, random_edge_flips
from .mesh import MeshQuality, PointCloud, TriMesh
from .point_measures import local_voronoi_areas, point_measure
from .report import MeshSummary, summarize
from .sampling import EpsilonNet, epsilon_net, sample_mesh, sample_surface
from .spheres import DeformedSphere, sphere_points
from .symmetry import (
    MirrorMap,
    Parameterization,
    Plane,
    controlled_asymmetry,
    face_variants,
    lscm,
    midsagittal_plane,
    mirror_correspondence,
    symmetric_resample,
    symmetric_template,
    synthetic_face,
)
from .validation import CHECKS, CleanReport, Finding, clean, inspect, validate

__all__ = [
    "TriMesh",
    "PointCloud",
    "MeshQuality",
    "measures",
    "topology",
    "shapes",
    "CHECKS",
    "Finding",
    "CleanReport",
    "inspect",
    "validate",
    "clean",
    "MeshSummary",
    "summarize",
    "curvature",
    "Curvatures",
    "curvatures",
    "mean_curvature",
    "gaussian_curvature",
    "principal_curvatures",
    "vertex_normals",
    "mixed_areas",
    "edits",
    "random_edge_flips",
    "decimate",
    "Plane",
    "MirrorMap",
    "Parameterization",
    "midsagittal_plane",
    "mirror_correspondence",
    "lscm",
    "symmetric_template",
    "symmetric_resample",
    "controlled_asymmetry",
    "face_variants",
    "synthetic_face",
    "sampling",
    "DeformedSphere",
    "sample_surface",
    "sample_mesh",
    "sphere_points",
    "EpsilonNet",
    "epsilon_net",
    "point_measure",
    "local_voronoi_areas",
]
