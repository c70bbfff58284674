"""CSV text of a whole 2-D float64 array, the same as Python's ``repr`` row by row:
a number as ``repr`` spells it (the shortest text that reads back to the same double:
``0.1``, ``1.0``, ``1e-05``), commas, CRLF line ends. ``format_csv_rows`` gives that text
several times faster: pyarrow's C formatter finds the shortest digits (columns side by
side in FORMAT_THREADS threads), and a few anchored regular expressions (also run in C)
move them into ``repr``'s layout where the two differ (``1`` -> ``1.0``, ``0.00005`` ->
``5e-05``, ``3e-7`` -> ``3e-07``); the few numbers whose
layout no expression fixes (non-finite, 1e10 <= |x| < 1e16) are spelled by ``repr``
itself. A probe set checks the pyarrow at hand once, and a pure Python path takes over if
pyarrow is missing or spells a probe differently. Imports nothing of heli_fmu, so that
``atomic`` and ``results_io`` can both use it.
"""

from __future__ import annotations

import functools
import os
from concurrent.futures import ThreadPoolExecutor

import numpy as np


#: rows formatted per pass (bounds the text held in memory: about 15 MB for 29 columns)
CHUNK_ROWS = 20_000
#: threads that format columns side by side (pyarrow's kernels run without the GIL), at
#: most the processors this process may use, and only for arrays of this many rows or more
FORMAT_THREADS = 2
THREADED_ROWS = 2_000

#: pyarrow spelling -> repr spelling (RE2 rewrites, anchored to the whole number) for each
#: range of numbers that the two lay out differently, by the range's lower bound
_REWRITES = {
    1: ((r"^(-?\d+)$", r"\1.0"),),                             # integral, |x| < 1e10
    2: ((r"^(-?)0\.0000([1-9])$", r"\1\2e-05"),                # 1e-5 <= |x| < 1e-4
        (r"^(-?)0\.0000([1-9])(\d+)$", r"\1\2.\3e-05")),
    3: ((r"^(-?)0\.00000([1-9])$", r"\1\2e-06"),               # 1e-6 <= |x| < 1e-5
        (r"^(-?)0\.00000([1-9])(\d+)$", r"\1\2.\3e-06")),
    4: ((r"e-(\d)$", r"e-0\1"),),                              # 1e-9 <= |x| < 1e-6
}
#: the range whose numbers repr spells itself: non-finite, 1e10 <= |x| < 1e16
_OWN = 5
#: numbers on every side of each boundary of the two layouts (the self-check)
_PROBES = (0.0, -0.0, 1.0, -7.0, 123.0, 9999999999.0, 1e10, 12345678901.5, 1e15,
           9.999999999999998e15, 1e16, 1.5e300, 0.1, 0.0001, 9.99e-05, 5e-05, -1.25e-05,
           1e-05, 7e-06, 1.0000000000000002e-06, 1e-06, 3.3e-07, 1e-09, 1.2e-10, 5e-324,
           float("inf"), -float("inf"), float("nan"), 2.0 ** 0.5, -np.pi * 1e-3)


def _repr_rows(data: np.ndarray) -> str:
    """The rows as repr text, in pure Python (the reference, and the fallback)."""
    if data.shape[0] == 0:
        return ""
    text = str(data.tolist())                 # repr of every float, C loops of CPython
    return text[2:-2].replace("], [", "\r\n").replace(", ", ",") + "\r\n"


def _layout_class(col: np.ndarray) -> np.ndarray:
    """0 where pyarrow spells a number as repr does, else the key of its _REWRITES (or
    _OWN)."""
    a = np.abs(col)
    cls = np.zeros(col.shape, dtype=np.int8)
    cls[(a < 1e10) & (col == np.trunc(col))] = 1
    cls[(a >= 1e-5) & (a < 1e-4)] = 2
    cls[(a >= 1e-6) & (a < 1e-5)] = 3
    cls[(a >= 1e-9) & (a < 1e-6)] = 4
    cls[~np.isfinite(col) | (a >= 1e10) & (a < 1e16)] = _OWN
    return cls


def _arrow_column(col: np.ndarray):
    """One column as a pyarrow string array spelled like repr; a column of long runs of
    one number (a control held between its changes) formats each run once."""
    pa, pc = _arrow()
    bits = col.view(np.uint64)                # -0.0 is not 0.0, each NaN its own run
    starts = np.flatnonzero(np.r_[True, bits[1:] != bits[:-1]])
    if 4 * starts.size < col.size:
        run_text = _arrow_column(col[starts])
        return pc.take(run_text, np.repeat(np.arange(starts.size),
                                           np.diff(np.r_[starts, col.size])))
    text = pc.cast(pa.array(col), pa.string())
    cls = _layout_class(col)
    differs = cls != 0
    if not differs.any():
        return text
    sub, sub_cls = pc.filter(text, pa.array(differs)), cls[differs]
    for key in np.unique(sub_cls).tolist():
        mask = sub_cls == key
        if key == _OWN:
            fixed = pa.array([repr(v) for v in col[differs][mask].tolist()], pa.string())
        else:
            fixed = pc.filter(sub, pa.array(mask))
            for pattern, rewrite in _REWRITES[key]:
                fixed = pc.replace_substring_regex(fixed, pattern=pattern,
                                                   replacement=rewrite)
        sub = pc.replace_with_mask(sub, pa.array(mask), fixed)
    return pc.replace_with_mask(text, pa.array(differs), sub)


def _usable_processors() -> int:
    """Processors this process may run on (its affinity where the system says it)."""
    affinity = getattr(os, "sched_getaffinity", None)
    return len(affinity(0)) if affinity is not None else os.cpu_count() or 1


def _arrow_bytes(data: np.ndarray):
    """The CSV rows as one pyarrow buffer (ASCII), formatted column by column in C."""
    pa, pc = _arrow()
    if data.shape[0] == 0:
        return pa.py_buffer(b"")
    columns = [np.ascontiguousarray(data[:, j]) for j in range(data.shape[1])]
    threads = min(FORMAT_THREADS, _usable_processors(), len(columns))
    if threads > 1 and data.shape[0] >= THREADED_ROWS:
        with ThreadPoolExecutor(threads, thread_name_prefix="heli_fmu csv") as pool:
            cols = list(pool.map(_arrow_column, columns))
    else:
        cols = [_arrow_column(c) for c in columns]
    rows = pc.binary_join_element_wise(*cols, ",")
    lines = pc.binary_join_element_wise(rows, pa.scalar("", pa.string()), "\r\n")
    offsets = np.frombuffer(lines.buffers()[1], dtype=np.int32)[lines.offset:]
    start, stop = int(offsets[0]), int(offsets[len(lines)])
    return lines.buffers()[2].slice(start, stop - start)


def _arrow_rows(data: np.ndarray) -> str:
    return _arrow_bytes(data).to_pybytes().decode("ascii")


@functools.cache
def _arrow():
    """(pyarrow, pyarrow.compute), or None without pyarrow (the [parquet] extra); imported
    when the first CSV is formatted, not when heli_fmu is (the FMU's start-up)."""
    try:
        import pyarrow
        import pyarrow.compute
    except ImportError:
        return None
    return pyarrow, pyarrow.compute


@functools.cache
def _arrow_spells_like_repr() -> bool:
    if _arrow() is None:
        return False
    probes = np.array(_PROBES).reshape(-1, 1)
    return _arrow_rows(probes) == _repr_rows(probes)


def format_csv_bytes(data):
    """The CSV rows of a 2-D float array as ASCII bytes (an object with the buffer
    protocol): numbers as repr spells them, comma separated, each row ended by CRLF (what
    csv.writer writes for repr strings)."""
    data = np.asarray(data, dtype=np.float64)
    if data.ndim != 2:
        raise ValueError(f"rows must be a 2-D array, got shape {data.shape}")
    if _arrow_spells_like_repr():
        return _arrow_bytes(data)
    return _repr_rows(data).encode("ascii")


def format_csv_rows(data) -> str:
    """format_csv_bytes as text."""
    return bytes(format_csv_bytes(data)).decode("ascii")
