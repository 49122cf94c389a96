"""A typed summary of a mesh: counts, topology, quality and validation findings."""

from __future__ import annotations

from dataclasses import asdict, dataclass

from .mesh import MeshQuality, TriMesh
from .validation import inspect

__all__ = ["MeshSummary", "summarize"]


@dataclass(frozen=True)
class MeshSummary:
    """What ``spmorph info`` reports about a mesh."""

    n_vertices: int
    n_faces: int
    n_edges: int
    area: float
    bounding_box: tuple[tuple[float, float, float], tuple[float, float, float]]
    n_components: int
    n_boundary_loops: int
    euler_characteristic: int
    genus: int
    closed: bool
    has_colors: bool
    has_uvs: bool
    quality: MeshQuality
    findings: tuple[tuple[str, str], ...]
    """(check, message) for every failed validation check."""

    @property
    def valid(self) -> bool:
        """True when no check found anything."""
        return not self.findings

    def to_dict(self) -> dict[str, object]:
        """A JSON-ready dictionary (floats that are not finite become ``None``).

        Returns
        -------
        dict
            Field names to numbers, strings and lists of findings.
        """

        def clean(value: object) -> object:
            if isinstance(value, float) and not (value == value and abs(value) != float("inf")):
                return None
            if isinstance(value, dict):
                return {k: clean(v) for k, v in value.items()}
            if isinstance(value, list | tuple):
                return [clean(v) for v in value]
            return value

        d = asdict(self)
        d["findings"] = [{"check": c, "message": m} for c, m in self.findings]
        d["valid"] = self.valid
        return clean(d)  # type: ignore[return-value]


def summarize(mesh: TriMesh) -> MeshSummary:
    """Counts, topology, quality statistics and validation findings of ``mesh``.

    Parameters
    ----------
    mesh : TriMesh

    Returns
    -------
    MeshSummary

    Examples
    --------
    >>> from spmorph.geometry import TriMesh
    >>> s = summarize(TriMesh([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]]))
    >>> s.n_boundary_loops, s.euler_characteristic, s.genus, s.valid
    (1, 1, 0, True)
    """
    lo, hi = mesh.bounding_box
    return MeshSummary(
        n_vertices=mesh.n_vertices,
        n_faces=mesh.n_faces,
        n_edges=mesh.n_edges,
        area=mesh.area,
        bounding_box=(tuple(map(float, lo)), tuple(map(float, hi))),  # type: ignore[arg-type]
        n_components=mesh.n_components,
        n_boundary_loops=mesh.n_boundary_loops,
        euler_characteristic=mesh.euler_characteristic,
        genus=mesh.genus,
        closed=mesh.is_closed,
        has_colors=mesh.colors is not None,
        has_uvs=mesh.uvs is not None,
        quality=mesh.quality,
        findings=tuple((f.check, f.message) for f in inspect(mesh)),
    )
