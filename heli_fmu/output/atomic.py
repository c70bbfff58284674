"""Files written whole or not at all: the ``--output`` of simulate, fmu-run, ssp-run,
reproduce and hq (not the benchmark's JSON, a sweep's folder or a cross-check folder;
see docs/errors.md).

``atomic_path`` writes to a temporary file beside the target, then renames it over the
target. ``open_output`` is what the commands write their CSV through (simulate, fmu-run,
ssp-run): a regular file (or a new one) is written atomically, a symlink is followed and
its target replaced, an existing device or FIFO is written in place as a stream, and
``-`` is standard output. It is opened before the work starts, so an unwritable path is
reported before a long run, and rows are streamed to it.
"""

from __future__ import annotations

import contextlib
import csv
import fcntl
import os
import re
import stat
import sys
import tempfile
import time
import zipfile
from pathlib import Path

import numpy as np

from .csv_format import CHUNK_ROWS, format_csv_bytes, format_csv_rows

STDOUT = "-"
#: bytes of the target's name kept in a temporary name (NAME_MAX is 255 bytes on Linux:
#: "." + this + "." + 8 random characters + ".tmp" stays well below it)
TEMP_NAME_BYTES = 100


class OutputError(Exception):
    """An output path that cannot be written; the message names it and why."""


def _temp_prefix(name: str) -> str:
    """'.' + at most TEMP_NAME_BYTES bytes of the name + '.' (bytes kept as they are)."""
    return "." + os.fsdecode(os.fsencode(name)[:TEMP_NAME_BYTES]) + "."


#: a temporary file of ours that nobody holds and that is older than this (s) is a dead
#: run's (SIGKILL, a crash, a power cut): the next run writing beside it removes it
STALE_TEMP_S = 60.0
#: characters tempfile.mkstemp puts between the prefix and the suffix
_RANDOM_CHARS = 8


def _locked_temp(target: Path) -> tuple[int, str]:
    """(descriptor, path) of a new temporary file beside target, named as _temp_prefix
    says, with an exclusive flock on it that is held while the descriptor (or a dup of it)
    is open: a run that is killed releases it, and so its file is seen to be stale. First
    removes the stale temporary files of the same prefix (remove_stale_temps)."""
    remove_stale_temps(target)
    fd, tmp = tempfile.mkstemp(prefix=_temp_prefix(target.name), suffix=".tmp",
                               dir=target.parent)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:
        pass                                     # a file system without locks: no cleaning
    return fd, tmp


def remove_stale_temps(target: Path) -> list[str]:
    """Remove the temporary files beside target that a killed run left (a name of
    _temp_prefix + 8 characters + .tmp, a regular file older than STALE_TEMP_S that no
    process holds a lock on); the names removed. A live run holds its lock until its file
    is renamed, so only a dead run's file is removed."""
    prefix = _temp_prefix(target.name)
    try:
        names = os.listdir(target.parent)
    except OSError:
        return []
    removed, now = [], time.time()
    for name in names:
        if not (name.startswith(prefix) and name.endswith(".tmp")
                and len(name) == len(prefix) + _RANDOM_CHARS + len(".tmp")):
            continue
        path = os.path.join(target.parent, name)
        try:
            fd = os.open(path, os.O_RDONLY | os.O_NOFOLLOW | os.O_NONBLOCK)
        except OSError:
            continue
        try:
            st = os.fstat(fd)
            if not stat.S_ISREG(st.st_mode) or now - st.st_mtime < STALE_TEMP_S:
                continue
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)    # OSError: a live run's
            os.unlink(path)
            removed.append(name)
        except OSError:
            continue
        finally:
            os.close(fd)
    return removed


def _default_mode() -> int:
    umask = os.umask(0)
    os.umask(umask)
    return 0o666 & ~umask


@contextlib.contextmanager
def atomic_path(path):
    """Yield a temporary path beside ``path``; on success it replaces ``path`` (with the
    usual permissions from the umask), on any error or signal it is removed."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = _locked_temp(path)          # the descriptor holds the lock until the end
    try:
        yield Path(tmp)
        os.chmod(tmp, _default_mode())
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)
        os.close(fd)


def is_stdout(path) -> bool:
    return str(path) == STDOUT


#: a path that names one of this process's open descriptors (/dev/stdout and /dev/fd/N
#: lead there): /proc/self/fd/N, /proc/PID/fd/N, /proc/PID/task/TID/fd/N
_FD_PATH = re.compile(r"/proc/(?:self|thread-self|(\d+))(?:/task/\d+)?/fd/(\d+)")


def own_descriptor(path) -> int | None:
    """The descriptor of this process that ``path`` names (``/dev/stdout``, ``/dev/stderr``,
    ``/dev/fd/N``, ``/proc/self/fd/N``, or a symlink to one of them), else None. Such a
    path is the stream already open (a pipe, a terminal, a file opened with ``>>``), which
    is written in place: opening the path anew would fail for a pipe (its target is no
    file) and truncate or replace a file the shell opened for appending."""
    text = os.fspath(path)
    if text == STDOUT or text == "":
        return None
    p = os.path.abspath(text)
    for _ in range(40):                          # the kernel's limit on a symlink chain
        p = os.path.join(os.path.realpath(os.path.dirname(p)), os.path.basename(p))
        m = _FD_PATH.fullmatch(p)
        if m and (m.group(1) is None or int(m.group(1)) == os.getpid()):
            return int(m.group(2))
        if not os.path.islink(p):
            return None
        p = os.path.join(os.path.dirname(p), os.readlink(p))
    return None


def names_standard_output(path) -> bool:
    """Whether writing ``path`` writes this process's standard output (``-``,
    ``/dev/stdout``): the summary line then goes to stderr."""
    return path is not None and (is_stdout(path) or own_descriptor(path) == 1)


def _check_descriptor(text: str, fd: int) -> None:
    try:
        flags = fcntl.fcntl(fd, fcntl.F_GETFL)
    except OSError:
        raise OutputError(f"cannot write {text}: descriptor {fd} is not open") from None
    if flags & os.O_ACCMODE == os.O_RDONLY:
        raise OutputError(f"cannot write {text}: descriptor {fd} is open for reading only")


def check_output_path(path) -> Path | None:
    """The file that writing ``path`` changes (symlinks followed), or None for a stream
    already open: stdout (``-``) or a descriptor of this process (own_descriptor).
    OutputError when it cannot be written: empty, a directory, a missing directory
    (also a name ending in ``/`` that is not a directory), no permission, a closed
    descriptor."""
    text = os.fspath(path) if path is not None else ""
    if text == "":
        raise OutputError("--output is empty: give a file name, or - for standard output")
    if text == STDOUT:
        return None
    fd = own_descriptor(text)
    if fd is not None:
        _check_descriptor(text, fd)
        return None
    if text.endswith(os.sep) and not os.path.isdir(text):
        raise OutputError(f"cannot write {text}: no such directory {text} (a name ending "
                          f"in {os.sep} is a folder; give a file name)")
    target = Path(os.path.realpath(text))      # follows every symlink (even a dangling one)
    try:
        st = os.stat(target)
    except FileNotFoundError:
        st = None
    except OSError as exc:
        raise OutputError(f"cannot write {text}: {exc.strerror}") from None
    if st is not None and stat.S_ISDIR(st.st_mode):
        raise OutputError(f"cannot write {text}: it is a directory")
    if st is not None and not stat.S_ISREG(st.st_mode):
        if not os.access(target, os.W_OK):
            raise OutputError(f"cannot write {text}: permission denied")
        return target
    parent = target.parent
    if not parent.is_dir():
        raise OutputError(f"cannot write {text}: no such directory {parent}")
    if not os.access(parent, os.W_OK | os.X_OK):
        raise OutputError(f"cannot write {text}: permission denied in {parent}")
    return target


@contextlib.contextmanager
def open_output(path, binary: bool = False):
    """A text file (a binary one with ``binary``) to write ``path`` through (see the
    module doc). The file appears only when the block ends without an error; on an error
    (or a signal that raises) the temporary file is removed. A stream (device, FIFO,
    stdout) is written in place."""
    target = check_output_path(path)
    mode, newline = ("wb", None) if binary else ("w", "")
    fd = 1 if is_stdout(path) else own_descriptor(path)
    if target is None and fd in (1, 2):         # Python's own stream: prints stay in order
        out = sys.stdout if fd == 1 else sys.stderr
        if out is None:
            raise OutputError(f"cannot write {path}: descriptor {fd} is not open")
        out.flush()
        out = out.buffer if binary else out
        try:
            yield out
        finally:
            out.flush()
        return
    if target is None:                          # another open descriptor: a copy of it
        with os.fdopen(os.dup(fd), mode, newline=newline) as f:
            yield f
        return
    try:
        st = os.stat(target)
    except FileNotFoundError:
        st = None
    if st is not None and not stat.S_ISREG(st.st_mode):
        try:
            f = open(target, mode, newline=newline)
        except OSError as exc:
            raise OutputError(f"cannot write {path}: {exc.strerror}") from None
        with f:
            yield f
        return
    try:
        fd, tmp = _locked_temp(target)
    except OSError as exc:
        raise OutputError(f"cannot write {path}: {exc.strerror}") from None
    lock = os.dup(fd)                     # holds the lock until the file is renamed
    try:
        with os.fdopen(fd, mode, newline=newline) as f:
            yield f
        os.chmod(tmp, stat.S_IMODE(st.st_mode) if st is not None else _default_mode())
        os.replace(tmp, target)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)
        os.close(lock)


class CSVWriter:
    """Rows written as they come: a header row and floats written exactly (repr), comma
    separated, CRLF line ends."""

    def __init__(self, f, columns):
        self._f = f
        self._w = csv.writer(f)
        self._w.writerow(columns)
        self.width = len(columns)
        self.rows = 0

    def write(self, row) -> None:
        self._w.writerow([repr(float(v)) for v in row])
        self.rows += 1

    def write_all(self, rows) -> None:
        """Many rows at once (a 2-D array, or anything np.asarray makes one of), formatted
        in chunks by csv_format.format_csv_bytes: the same text as ``write`` row by row."""
        data = np.asarray(rows, dtype=np.float64)
        if data.size == 0:
            data = data.reshape(0, self.width)
        if data.ndim != 2 or data.shape[1] != self.width:
            raise ValueError(f"rows of {self.width} numbers expected, got shape {data.shape}")
        raw = getattr(self._f, "buffer", None)     # a text file's bytes: no re-encoding
        if raw is not None:
            self._f.flush()
        for start in range(0, data.shape[0], CHUNK_ROWS):
            chunk = data[start:start + CHUNK_ROWS]
            if raw is not None:
                raw.write(format_csv_bytes(chunk))
            else:
                self._f.write(format_csv_rows(chunk))
        self.rows += data.shape[0]


def write_csv(path, columns, rows) -> None:
    """A whole CSV through open_output: header row, floats written exactly (repr)."""
    with open_output(path) as f:
        CSVWriter(f, columns).write_all(rows)


def rewrite_zip(path, replace: dict, drop: tuple = ()) -> None:
    """Rewrite a zip archive with some members replaced (name -> bytes) or added, and
    those whose names start with one of ``drop`` left out."""
    path = Path(path)
    with atomic_path(path) as tmp, zipfile.ZipFile(path) as zin, \
            zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as zout:
        for info in zin.infolist():
            if info.filename not in replace and not info.filename.startswith(tuple(drop)):
                zout.writestr(info, zin.read(info.filename))
        for name, data in replace.items():
            zout.writestr(name, data)
