"""The ``spmorph`` command line: each command parses, calls the public API and writes files.

Exit status: 0 on success; 2 on a usage error; 1 on any failure, reported
in one line on stderr whatever raised it (an spmorph error, the operating
system, memory; a closed output pipe quietly); 130 after Ctrl-C and
128 + the signal's number after SIGTERM or SIGHUP, quietly, with every
temporary file removed.  ``--debug`` shows tracebacks and debug logging.
"""

from ._main import COMMANDS, Terminated, build_parser, main

__all__ = ["main", "build_parser", "Terminated", "COMMANDS"]
