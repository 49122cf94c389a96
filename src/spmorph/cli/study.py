"""``spmorph study NAME --out DIR``: run a reproducible study and write its tables, figures and report.

Each study has a module here with ``NAME``, ``HELP``, ``EXAMPLE``,
``configure(parser)`` (its own options) and ``run(args, progress) ->
StudyResult``; this command adds ``--out``, ``--force`` and ``--quick``,
and writes every table as CSV, every figure as PNG (viewers as HTML), the
report as ``report.md`` and the parameters as ``parameters.json``.
"""

from __future__ import annotations

import argparse
import sys
from functools import partial
from pathlib import Path
from types import ModuleType

from ..studies import StudyResult
from . import _study_accuracy, _study_eigenspaces, _study_robustness, _study_sharpening, _study_symmetry
from ._common import ProgressBar, check_outputs, help_formatter, write_csv, write_json

HELP = "run a reproducible study (tables as CSV, figures as PNG/HTML, a Markdown report)"

#: The study modules, in the order ``spmorph study --help`` lists them.
STUDIES: tuple[ModuleType, ...] = (_study_accuracy, _study_robustness, _study_sharpening, _study_symmetry, _study_eigenspaces)


def register(sub) -> None:  # noqa: ANN001
    p = sub.add_parser("study", help=HELP, description=HELP + ".", formatter_class=help_formatter,
                       epilog="\n".join(["examples:"] + [f"  spmorph study {m.NAME} --out {m.NAME}-study" for m in STUDIES]))
    studies = p.add_subparsers(dest="study", metavar="STUDY", required=True)
    for module in STUDIES:
        q = studies.add_parser(module.NAME, help=module.HELP, description=module.HELP + ".\n\n" + (module.__doc__ or ""),
                               epilog=module.EXAMPLE, formatter_class=help_formatter)
        q.add_argument("--out", type=Path, required=True, help="output folder (created if missing)")
        q.add_argument("--force", action="store_true", help="overwrite the results of an earlier run in --out")
        q.add_argument("--quick", action="store_true", help="a small configuration that runs in seconds, for trying it out")
        module.configure(q)
        q.set_defaults(run=partial(_run, module))


def write_study(result: StudyResult, out: Path, progress=None) -> list[Path]:  # noqa: ANN001
    """Write a study's tables, figures, report (``report.md``, ``report.html``) and parameters into ``out``."""
    from ..viz import draw_figures, write_report_html

    out.mkdir(parents=True, exist_ok=True)
    written = [write_csv(out / f"{t.name}.csv", t.header, t.rows()) for t in result.output_tables()]
    written += draw_figures(result.figures, out, progress=progress)
    written.append(write_json(out / "parameters.json", {"study": result.name, **dict(result.parameters)}))
    report = out / "report.md"
    written.append(write_report_html(result, out, [*written, report]))  # before report.md, which comes last
    from .._files import atomic_output

    with atomic_output(report, overwrite=True) as tmp:
        report_text = result.full_report()
        tmp.write_text(report_text if report_text.endswith("\n") else report_text + "\n")
    written.append(report)
    return written


def _run(module: ModuleType, args: argparse.Namespace) -> int:
    out: Path = args.out
    check_outputs([out / "report.md"], force=args.force)
    result: StudyResult = module.run(args, ProgressBar(f"study {module.NAME}"))
    written = write_study(result, out, ProgressBar("figures"))
    print(f"spmorph study {module.NAME}: wrote {len(written)} files to {out}/ (start with {out / 'report.md'})",
          file=sys.stderr)
    return 0
