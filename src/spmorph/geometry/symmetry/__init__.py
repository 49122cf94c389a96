"""Bilateral symmetry of surfaces: mid-sagittal planes, left–right correspondence, LSCM, templates.

Geometry only (no operators, no spectra): :mod:`spmorph.applications.symmetry`
builds the spectral measures on top of these.  One module per concept, all
names re-exported here:

* :mod:`~spmorph.geometry.symmetry.planes`: :class:`Plane`,
  :func:`fit_reflection` and :func:`midsagittal_plane` (PCA initialisation
  refined by mirrored ICP against itself, or from landmarks).
* :mod:`~spmorph.geometry.symmetry.correspondence`: :class:`MirrorMap`,
  :func:`mirror_correspondence` (a given dense correspondence, mirrored
  closest points, or barycentric resampling through a least-squares
  conformal map) and :func:`symmetric_resample`.
* :mod:`~spmorph.geometry.symmetry.parameterization`: :func:`lscm`
  (Lévy et al. 2002; the spectral variant of Mullen et al. 2008), its
  :class:`Parameterization` and :func:`midline_pins`.
* :mod:`~spmorph.geometry.symmetry.templates`: :func:`symmetric_template`
  averages a face (or a set in correspondence) with its mirror image;
  :func:`controlled_asymmetry` enlarges one side by ``p`` %.
* :mod:`~spmorph.geometry.symmetry.synthetic`: :func:`synthetic_face`, a
  generated, exactly symmetric face-like surface for tests and for studies
  without the sample data, and :func:`face_variants`, a family of individual
  faces in correspondence.
"""

from . import correspondence, parameterization, planes, synthetic, templates
from .correspondence import CORRESPONDENCES, MirrorMap, mirror_correspondence, symmetric_resample
from .parameterization import Parameterization, lscm, midline_pins
from .planes import Plane, fit_reflection, midsagittal_plane
from .synthetic import face_variants, synthetic_face
from .templates import asymmetry_profile, controlled_asymmetry, symmetric_template, symmetrize_faces

__all__ = [
    "planes",
    "correspondence",
    "parameterization",
    "templates",
    "synthetic",
    "Plane",
    "MirrorMap",
    "Parameterization",
    "CORRESPONDENCES",
    "fit_reflection",
    "midsagittal_plane",
    "mirror_correspondence",
    "symmetric_resample",
    "lscm",
    "midline_pins",
    "symmetric_template",
    "symmetrize_faces",
    "controlled_asymmetry",
    "face_variants",
    "asymmetry_profile",
    "synthetic_face",
]
