"""What a default study's figures cost against its computation (the target: figures within 30 % of it).

Runs one study as ``spmorph study NAME`` does, in this process: the
computation, then ``write_study`` (figures, report.html, tables), and prints
the wall and CPU seconds of each (CPU includes the renderer's threads), their
ratio, the figures' share of the whole process and the load average.  Set
``SPMORPH_DATA`` to the sample data folder to time what users get.

    python benchmarks/bench_study_figures.py sharpening [--quick] [study options]
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from pathlib import Path

START = time.perf_counter()


def main(argv: list[str]) -> None:
    from spmorph.cli import study

    parser = argparse.ArgumentParser()
    study.register(parser.add_subparsers(dest="command"))
    with tempfile.TemporaryDirectory() as folder:
        _time(parser, argv, Path(folder) / "study")


def _time(parser: argparse.ArgumentParser, argv: list[str], out: Path) -> None:
    from spmorph.cli import study
    from spmorph.cli._common import ProgressBar

    args = parser.parse_args(["study", argv[0], "--out", str(out), *argv[1:]])
    module = next(m for m in study.STUDIES if m.NAME == argv[0])
    wall0, cpu0 = time.perf_counter(), time.process_time()
    result = module.run(args, ProgressBar(f"study {module.NAME}", quiet=True))
    wall1, cpu1 = time.perf_counter(), time.process_time()
    study.write_study(result, out, ProgressBar("figures"))
    wall2, cpu2 = time.perf_counter(), time.process_time()
    compute, figures = (wall1 - wall0, cpu1 - cpu0), (wall2 - wall1, cpu2 - cpu1)
    print(f"{module.NAME}: computation {compute[0]:.1f} s wall / {compute[1]:.1f} s CPU, "
          f"{len(result.figures)} figures {figures[0]:.1f} s / {figures[1]:.1f} s: "
          f"{100 * figures[0] / compute[0]:.0f} % / {100 * figures[1] / compute[1]:.0f} % "
          "of the computation, "
          f"{100 * figures[0] / (wall2 - START):.0f} % of the run; load average {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main(sys.argv[1:] or ["sharpening", "--quick"])
