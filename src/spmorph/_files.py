"""Atomic file and folder output, shared by every layer that writes files."""

from __future__ import annotations

import os
import secrets
import shutil
import stat
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

from .errors import OutputExistsError

__all__ = ["atomic_output", "atomic_folder", "temporary_name", "is_temporary"]

_TMP = ".tmp"


def temporary_name(path: Path, kind: str = _TMP) -> Path:
    """``.NAME.<12 hex digits>.tmp`` beside ``path``: hidden, and recognisably spmorph's."""
    return path.parent / f".{path.name}.{secrets.token_hex(6)}{kind}"


def is_temporary(name: str) -> bool:
    """Whether a file name is one of :func:`temporary_name`'s (a leftover of a killed writer)."""
    return name.startswith(".") and (name.endswith(_TMP) or name.endswith(".old"))


def _mode_of(path: Path) -> int | None:
    try:
        return stat.S_IMODE(os.stat(path).st_mode)
    except OSError:
        return None


@contextmanager
def atomic_output(path: Path, *, overwrite: bool) -> Iterator[Path]:
    """Write to a temporary file beside ``path``, then move it into place.

    Yields the path of an empty temporary file in the same directory, which
    the caller fills.  On success the file is synced to disk and renamed over
    ``path`` (``os.replace``; with ``overwrite=False`` a hard link, which
    fails if ``path`` appeared meanwhile).  A replaced file's permission bits
    carry over to the new one (a 0600 file stays 0600).  On any error,
    including an interrupt, the temporary file is removed and ``path`` is
    left as it was.
    """
    parent = path.parent
    if not parent.is_dir():
        raise FileNotFoundError(f"{path}: cannot write, the directory {parent} does not exist")
    if path.is_dir():
        raise IsADirectoryError(f"{path}: is a directory")
    if not overwrite and path.exists():
        raise OutputExistsError(f"{path}: exists already; pass overwrite=True to replace it")
    tmp: Path | None = None
    try:  # from before the temporary file exists: an interrupt at any point removes it
        for _ in range(100):
            candidate = temporary_name(path)
            try:
                tmp = candidate
                # 0o666 and the process umask give the file the usual permissions (mkstemp would give 0600)
                os.close(os.open(candidate, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666))
                break
            except FileExistsError:  # pragma: no cover - a 48-bit random collision
                tmp = None
                continue
        else:  # pragma: no cover
            raise FileExistsError(f"{path}: could not create a temporary file in {parent}")
        try:
            yield tmp
        except OSError as exc:
            if exc.filename is None and exc.errno is not None:  # name the output, not the temporary file
                raise OSError(exc.errno, exc.strerror, str(path)) from exc
            raise
        fd = os.open(tmp, os.O_RDONLY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)
        if overwrite:
            mode = _mode_of(path)
            if mode is not None:
                os.chmod(tmp, mode)
            os.replace(tmp, path)
        else:
            try:
                os.link(tmp, path)
            except FileExistsError:
                raise OutputExistsError(
                    f"{path}: exists already; pass overwrite=True to replace it"
                ) from None
            except OSError:  # no hard links on this file system: a rename after a check
                if path.exists():
                    raise OutputExistsError(
                        f"{path}: exists already; pass overwrite=True to replace it"
                    ) from None
                os.replace(tmp, path)
            else:
                os.unlink(tmp)
    except BaseException:
        if tmp is not None:
            try:
                os.unlink(tmp)
            except FileNotFoundError:
                pass
        raise


@contextmanager
def atomic_folder(path: Path, *, overwrite: bool) -> Iterator[Path]:
    """Fill a new folder beside ``path``, then swap it in as a whole.

    Yields an empty staging folder (``.NAME.<hex>.tmp`` in the same parent);
    on success it takes the place of ``path``: an existing ``path`` (only
    with ``overwrite``, unless it is empty) is moved aside, the staging
    folder renamed into place and the old folder deleted, so the result is
    never a mixture of an earlier run's files and this one's.  The old
    folder's permission bits carry over.  On any error, including an
    interrupt, the staging folder is deleted and ``path`` is left as it was.
    """
    parent = path.parent
    if not parent.is_dir():
        raise FileNotFoundError(f"{path}: cannot write, the directory {parent} does not exist")
    if path.exists() and not path.is_dir():
        raise NotADirectoryError(f"{path}: is a file, not a folder")
    staging = temporary_name(path)
    try:  # from before the staging folder exists: an interrupt at any point removes it
        os.mkdir(staging)
        try:
            yield staging
        except OSError as exc:  # name the output, not the staging folder
            where = str(exc.filename or "")
            if where.startswith(str(staging)) and exc.errno is not None:
                raise OSError(exc.errno, exc.strerror, str(path) + where[len(str(staging)):]) from exc
            raise
        if path.is_dir() and any(path.iterdir()):
            if not overwrite:
                raise OutputExistsError(f"{path}: is not empty; pass overwrite=True to replace it")
            mode = _mode_of(path)
            if mode is not None:
                os.chmod(staging, mode)
            old = temporary_name(path, ".old")
            os.rename(path, old)
            try:
                os.rename(staging, path)
            except BaseException:
                os.rename(old, path)
                raise
            shutil.rmtree(old, ignore_errors=True)
        else:
            if path.is_dir():
                mode = _mode_of(path)
                if mode is not None:
                    os.chmod(staging, mode)
            os.replace(staging, path)  # onto a missing or empty folder
    except BaseException:
        shutil.rmtree(staging, ignore_errors=True)
        raise
