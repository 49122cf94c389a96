"""Doctests of code that needs an optional extra skip, with the install line, where it is not installed.

A docstring example that runs a whole study (``*_study``) takes seconds: it is a slow test, left out of
the fast lane (``pytest -m "not slow"``) like the study tests themselves.

The docstring examples of src/spmorph run with ``--doctest-modules`` (pyproject.toml).  An example of
a function that needs PyVista, matplotlib or robust-laplacian raises
:class:`~spmorph.errors.MissingDependencyError` in the core install (``pip install -e .``); that one
error becomes a skip naming the extra, any other failure stays a failure.
"""

from __future__ import annotations

import doctest

import pytest
from _pytest.doctest import DoctestItem

from spmorph.errors import MissingDependencyError


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item: pytest.Item, call: pytest.CallInfo[None]):  # noqa: ANN201
    """Turn a doctest that stopped at a MissingDependencyError into a skip that names the extra."""
    outcome = yield
    report = outcome.get_result()
    if not (isinstance(item, DoctestItem) and call.when == "call" and call.excinfo is not None):
        return
    failure = call.excinfo.value
    if isinstance(failure, doctest.UnexpectedException):
        exc = failure.exc_info[1]
        if isinstance(exc, MissingDependencyError):
            report.outcome = "skipped"
            report.longrepr = (str(item.path), item.reportinfo()[1] or 0, f"Skipped: {exc}")


def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    """Mark the docstring examples of the study functions slow (see the module docstring)."""
    for item in items:
        if isinstance(item, DoctestItem) and item.name.endswith("_study"):
            item.add_marker(pytest.mark.slow)
