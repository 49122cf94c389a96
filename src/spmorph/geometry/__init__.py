"""What a shape is: meshes, point clouds, measures, topology, validation, analytic shapes."""

from . import measures, shapes, topology
from .mesh import MeshQuality, PointCloud, TriMesh
from .report import MeshSummary, summarize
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
]
