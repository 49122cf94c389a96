"""``spmorph study NAME --out DIR``: run a reproducible study and write its tables, figures and report.

Each study has a module here with ``NAME``, ``HELP``, ``EXAMPLE``, a
docstring (its ``--help`` text), ``configure(parser)`` (its own options)
and ``run(args, progress) -> StudyResult``; this command adds ``--out``,
``--force`` and ``--quick``, checks the pictures extra before any work, and
writes every table as CSV, every figure as PNG (viewers as HTML), the
report as ``report.md``, the parameters as ``parameters.json`` and the
provenance as ``provenance.json`` into a new folder that replaces ``--out``
as a whole.
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence
from functools import partial
from pathlib import Path
from types import ModuleType

from .._files import atomic_folder
from .._optional import check_available
from .._typing import ProgressCallback
from ..studies import StudyResult, ViewerSpec
from . import _study_accuracy, _study_eigenspaces, _study_robustness, _study_sharpening, _study_symmetry
from ._common import (
    ProgressBar,
    check_folder_output,
    help_formatter,
    make_parents,
    provenance,
    write_csv,
    write_json,
)

HELP = "run a reproducible study (tables as CSV, figures as PNG/HTML, a Markdown report)"

#: The study modules, in the order ``spmorph study --help`` lists them.
STUDIES: tuple[ModuleType, ...] = (_study_accuracy, _study_robustness, _study_sharpening, _study_symmetry,
                                   _study_eigenspaces)


def register(sub) -> None:  # noqa: ANN001
    """Add the ``spmorph study`` parser and one sub-parser per study to the subparsers ``sub``."""
    p = sub.add_parser("study", help=HELP, description=HELP + ".", formatter_class=help_formatter,
                       epilog="\n".join(["examples:"] + [f"  spmorph study {m.NAME} --out {m.NAME}-study"
                                                         for m in STUDIES]))
    studies = p.add_subparsers(dest="study", metavar="STUDY", required=True)
    for module in STUDIES:
        q = studies.add_parser(module.NAME, help=module.HELP, description=module.__doc__,
                               epilog=module.EXAMPLE, formatter_class=help_formatter)
        q.add_argument("--out", type=Path, required=True,
                       help="output folder (created; refused if not empty)")
        q.add_argument("--force", action="store_true", help="replace a non-empty output folder as a whole")
        q.add_argument("--quick", action="store_true",
                       help="a small configuration that runs in seconds, for trying it out")
        module.configure(q)
        q.set_defaults(run=partial(_run, module))


def write_study(result: StudyResult, out: Path, progress: ProgressCallback | None = None, *,
                pictures: bool = True, others: Sequence[Path] = ()) -> list[Path]:
    """Write a study's tables, figures, report (``report.md``, ``report.html``) and parameters into ``out``.

    Parameters
    ----------
    result : StudyResult
        What the study computed.
    out : pathlib.Path
        The (staging) folder; created if missing.
    progress : callable, optional
        ``progress(done, total, file name)`` after each figure.
    pictures : bool, optional
        False where the ``viz`` extra is missing: the figures that need it (PNGs) and
        ``report.html`` are left out; the HTML viewers, which need nothing, are written.
    others : sequence of pathlib.Path, optional
        Files the caller wrote into ``out`` besides, for the list in ``report.html``.

    Returns
    -------
    list of pathlib.Path
        The files written, ``report.md`` last.
    """
    from .._files import atomic_output
    from ..viz import draw_figures

    out.mkdir(parents=True, exist_ok=True)
    written = [write_csv(out / f"{t.name}.csv", t.header, t.rows()) for t in result.output_tables()]
    figures = result.figures if pictures else tuple(f for f in result.figures if isinstance(f, ViewerSpec))
    written += draw_figures(figures, out, progress=progress)
    written.append(write_json(out / "parameters.json", {"study": result.name, **dict(result.parameters)}))
    report = out / "report.md"
    if pictures:
        from ..viz import write_report_html

        # before report.md, which comes last
        written.append(write_report_html(result, out, [*written, *others, report]))
    with atomic_output(report, overwrite=True) as tmp:
        report_text = result.full_report()
        tmp.write_text(report_text if report_text.endswith("\n") else report_text + "\n", encoding="utf-8")
    written.append(report)
    return written


def _run(module: ModuleType, args: argparse.Namespace) -> int:
    out: Path = args.out
    check_folder_output(out, inputs=getattr(module, "inputs", lambda a: [])(args), force=args.force)
    for name in ("matplotlib", "pyvista"):
        check_available(name, "viz", purpose=f"the figures of the {module.NAME} study")
    if hasattr(module, "check"):
        module.check(args)
    result: StudyResult = module.run(args, ProgressBar(f"study {module.NAME}"))
    with atomic_folder(make_parents(out), overwrite=args.force) as staging:
        written = write_study(result, staging, ProgressBar("figures"))
        written.append(write_json(staging / "provenance.json", provenance(
            args, study=result.name, parameters=dict(result.parameters),
            tables={t.name + ".csv": t.description for t in result.output_tables()})))
    print(f"spmorph study {module.NAME}: wrote {len(written)} files to {out}/ "
          f"(start with {out / 'report.html'} or {out / 'report.md'})")
    return 0
