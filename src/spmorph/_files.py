"""Atomic file output, shared by every layer that writes files."""

from __future__ import annotations

import os
import secrets
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

from .errors import OutputExistsError

__all__ = ["atomic_output"]


@contextmanager
def atomic_output(path: Path, *, overwrite: bool) -> Iterator[Path]:
    """Write to a temporary file beside ``path``, then move it into place.

    Yields the path of an empty temporary file in the same directory, which
    the caller fills.  On success the file is synced to disk and renamed over
    ``path`` (``os.replace``; with ``overwrite=False`` a hard link, which
    fails if ``path`` appeared meanwhile).  On any error the temporary file
    is removed and ``path`` is left as it was.
    """
    parent = path.parent
    if not parent.is_dir():
        raise FileNotFoundError(f"{path}: cannot write, the directory {parent} does not exist")
    if path.is_dir():
        raise IsADirectoryError(f"{path}: is a directory")
    if not overwrite and path.exists():
        raise OutputExistsError(f"{path}: exists already; pass overwrite=True to replace it")
    for _ in range(100):
        tmp = parent / f".{path.name}.{secrets.token_hex(6)}.tmp"
        try:
            # 0o666 and the process umask give the file the usual permissions (mkstemp would give 0600)
            os.close(os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666))
            break
        except FileExistsError:  # pragma: no cover - a 48-bit random collision
            continue
    else:  # pragma: no cover
        raise FileExistsError(f"{path}: could not create a temporary file in {parent}")
    try:
        yield tmp
        fd = os.open(tmp, os.O_RDONLY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)
        if overwrite:
            os.replace(tmp, path)
        else:
            try:
                os.link(tmp, path)
            except FileExistsError:
                raise OutputExistsError(f"{path}: exists already; pass overwrite=True to replace it") from None
            except OSError:  # no hard links on this file system: a rename after a check
                if path.exists():
                    raise OutputExistsError(f"{path}: exists already; pass overwrite=True to replace it") from None
                os.replace(tmp, path)
            else:
                os.unlink(tmp)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise
