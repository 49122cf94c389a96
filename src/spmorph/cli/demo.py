"""``spmorph demo``: the main job on built-in surfaces, no input files needed.

1. analytic surfaces: area and Euler characteristic of icospheres under
   refinement against the exact sphere (``sphere_refinement.csv``);
2. the cotangent Laplacian (mixed mass) of a 10,242-vertex icosphere: its 50
   smallest eigenvalues beside the exact l(l+1) (``sphere_spectrum.csv``,
   ``sphere_spectrum.npz``);
3. the same on a torus and an ellipsoid, written as meshes with their
   summaries (``meshes/*.ply``, ``summary.json``);
4. pictures: the sphere spectrum against l(l+1) (``sphere_spectrum.png``),
   eigenfunctions of the sphere (each eigenspace in the real spherical
   harmonics' basis) and of the torus with their nodal curves
   (``sphere_eigenfunctions.png``, ``torus_eigenfunctions.png``) and an
   interactive viewer of the torus's first 20 eigenfunctions (``viewer.html``);
5. ``report.md`` and ``report.html`` (one self-contained page with the
   pictures, their captions and tables).

Without the pictures extra (``pip install "spmorph[viz]"``: PyVista and
matplotlib) the demo says so at once and writes everything but the pictures
and ``report.html``.  ``provenance.json`` records the version and the settings,
``parameters.json`` the demo's configuration.  The computation is
``spmorph.studies.demo.demo_study()``; this command writes what it returns.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from .. import io
from .._files import atomic_folder
from .._optional import available
from ..studies.demo import DemoConfig, demo_study
from ._common import (
    Progress,
    check_folder_output,
    describe_spectrum,
    help_formatter,
    make_parents,
    provenance,
    solver_summary,
    write_json,
)
from .study import write_study

HELP = "run spmorph's main job on built-in surfaces and write tables, spectra, meshes, pictures and a report"
EXAMPLE = """examples:
  spmorph demo --out spmorph-demo
  spmorph demo --quick --out demo-quick
"""


def register(sub) -> None:  # noqa: ANN001
    """Add the ``spmorph demo`` parser (its options and help) to the subparsers ``sub``."""
    p = sub.add_parser("demo", help=HELP, description=HELP + ".\n\n" + (__doc__ or "").split("\n\n", 1)[1],
                       epilog=EXAMPLE, formatter_class=help_formatter)
    p.add_argument(
        "--out", type=Path, default=Path("spmorph-demo"), help="output folder (default spmorph-demo)"
    )
    p.add_argument(
        "--quick",
        action="store_true",
        help="smaller surfaces (a 642-vertex icosphere, 16 eigenpairs): seconds, for trying it out",
    )
    p.add_argument("--force", action="store_true", help="replace the folder of an earlier demo as a whole")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Run ``spmorph demo`` with the parsed ``args``; return the exit status (0 on success)."""
    out: Path = args.out
    check_folder_output(out, force=args.force)
    pictures = available("pyvista") and available("matplotlib") and available("markdown_it")
    if not pictures:
        print('spmorph demo: the pictures and report.html are skipped: they need PyVista, matplotlib and '
              'markdown-it-py; install them with: pip install "spmorph[viz]"', file=sys.stderr)
    config = DemoConfig.quick_config(pictures=pictures) if args.quick else DemoConfig(pictures=pictures)
    progress = Progress(6)
    demo = demo_study(config, progress=lambda done, total, message: progress(message))
    spec, result = demo.spectrum, demo.result
    with atomic_folder(make_parents(out), overwrite=args.force) as staging:
        progress("writing the spectrum, the meshes and their summaries")
        spec.save(staging / "sphere_spectrum.npz")
        meshes = staging / "meshes"
        meshes.mkdir()
        for name, mesh in demo.surfaces.items():
            io.write(meshes / f"{name}.ply", mesh)
        write_json(staging / "summary.json", dict(demo.summary))
        progress(("pictures: spectrum plot and eigenfunction renders; " if pictures else "")
                 + "interactive viewer of the torus's eigenfunctions; the report")
        write_study(result, staging, pictures=pictures,
                    others=[staging / "sphere_spectrum.npz", staging / "summary.json", meshes])
        write_json(
            staging / "provenance.json",
            provenance(
                args,
                operator=spec.operator,
                options=dict(spec.parameters),
                k=spec.k,
                quick=bool(args.quick),
                pictures=pictures,
                tables={t.name + ".csv": t.description for t in result.output_tables()},
            ),
        )
    progress(f"done: results in {out}")
    refinement = result.table("sphere_refinement").columns
    print(
        f"spmorph demo: icosphere area error {refinement['relative_area_error'][-1]:.2e} at level "
        f"{refinement['level'][-1]} (Euler characteristic {refinement['euler_characteristic'][-1]}); sphere "
        f"eigenvalues 1..{spec.k - 1} of {describe_spectrum(spec)} within {demo.max_relative_error:.2%} "
        f"of l(l+1) ({solver_summary(spec)}); wrote {out}/" + ("" if pictures else " (no pictures)")
    )
    return 0
