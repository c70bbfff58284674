"""Result files of a run: a whole 2-D float64 array (one row per output time, columns in
``simulate.COLUMNS`` order) written at once as CSV or, by its suffix, as Parquet.

The CSV is the one ``atomic.CSVWriter`` has always written: a header row, then every
number as Python's ``repr`` spells it, formatted a whole array at a time by
``csv_format``.

Parquet (``.parquet``, ``.pq``): the same columns, float64, one file written with
pyarrow, atomically through the same ``atomic.open_output`` as the CSV.
"""

from __future__ import annotations

import contextlib
import os
import queue
import stat
import threading
from pathlib import Path

import numpy as np

from .atomic import CSVWriter, is_stdout, open_output

PARQUET_SUFFIXES = (".parquet", ".pq")
#: blocks handed to a BackgroundWrites and not yet written, at most (the run waits there)
QUEUE_BLOCKS = 2


def is_parquet(path) -> bool:
    return not is_stdout(path) and Path(str(path)).suffix.lower() in PARQUET_SUFFIXES


def write_parquet(f, columns, data) -> None:
    """A float64 Parquet table with these column names into a binary file object (no
    dictionary encoding: time histories hardly repeat, and trying costs ten times the
    write)."""
    from ..extras import require
    pa = require("pyarrow", "Parquet output")
    pq = require("pyarrow.parquet", "Parquet output")
    table = pa.table({name: pa.array(data[:, j]) for j, name in enumerate(columns)})
    pq.write_table(table, f, use_dictionary=False)


class TableWriter:
    """Arrays of rows into an open output: CSV text appended as it comes, or Parquet
    collected and written once at ``close`` (a Parquet file ends with its index)."""

    def __init__(self, f, columns, parquet: bool):
        self.columns = tuple(columns)
        self.parquet = parquet
        self.rows = 0
        self._f = f
        self._parts = []
        self._csv = None if parquet else CSVWriter(f, self.columns)

    def write(self, data) -> None:
        if not self.parquet:
            self._csv.write_all(data)
            self.rows = self._csv.rows
            return
        data = np.asarray(data, dtype=np.float64)
        if data.ndim != 2 or data.shape[1] != len(self.columns):
            raise ValueError(f"rows of {len(self.columns)} numbers expected, got shape "
                             f"{data.shape}")
        self._parts.append(data)
        self.rows += data.shape[0]

    def close(self) -> None:
        if self.parquet:
            parts = self._parts or [np.empty((0, len(self.columns)))]
            write_parquet(self._f, self.columns, np.concatenate(parts))


class BackgroundWrites:
    """A TableWriter fed through a queue to a thread of its own: ``write`` hands a block
    over and returns, so the caller computes the next block while this one is formatted
    and written (the compiled march and pyarrow's formatter both run without the GIL).
    At most QUEUE_BLOCKS blocks wait. A block must not be changed after it is handed
    over. An error of the writing thread is raised by the next ``write`` or by ``close``;
    ``abandon`` drops what waits and stops the thread (the run failed)."""

    def __init__(self, writer: TableWriter):
        self._writer = writer
        self._queue = queue.Queue(maxsize=QUEUE_BLOCKS)
        self._error = None
        self._dropping = False
        self._thread = threading.Thread(target=self._run, name="heli_fmu table writer",
                                        daemon=True)
        self._thread.start()

    @property
    def rows(self) -> int:
        return self._writer.rows

    def _run(self) -> None:
        while (data := self._queue.get()) is not None:
            if self._error is None and not self._dropping:
                try:
                    self._writer.write(data)
                except BaseException as exc:       # handed to the caller's thread
                    self._error = exc

    def _raise(self) -> None:
        if self._error is not None:
            raise self._error

    def write(self, data) -> None:
        self._raise()
        self._queue.put(data)

    def _stop(self) -> None:
        if self._thread.is_alive():
            self._queue.put(None)
            self._thread.join()

    def abandon(self) -> None:
        """Drop the blocks that wait (without waiting for room in the queue) and stop the
        thread once the block it writes, if any, is written."""
        self._dropping = True
        while True:
            try:
                self._queue.get_nowait()
            except queue.Empty:
                break
        self._stop()                              # room: the queue was just emptied

    def close(self) -> None:
        self._stop()
        self._raise()
        self._writer.close()


def writes_regular_file(f) -> bool:
    """Whether the open file f writes a regular file, where a write never waits for a
    reader (not a pipe, FIFO, terminal or device, nor an object without a descriptor)."""
    try:
        return stat.S_ISREG(os.fstat(f.fileno()).st_mode)
    except (AttributeError, OSError, ValueError):
        return False


@contextlib.contextmanager
def open_table(path, columns, background: bool = False):
    """A TableWriter into ``path`` (``-`` is standard output, CSV): Parquet when the name
    ends in .parquet or .pq, CSV otherwise; with ``background`` a BackgroundWrites over
    it when the output is a regular file (writes_regular_file: a stream, a pipe or a
    FIFO, is written by the caller's thread, since a write there waits for the reader
    and a signal must still end the run). Opened through atomic.open_output, so the path
    is checked now, before the work, and the file appears only when the block ends
    without an error."""
    parquet = is_parquet(path)
    with open_output(path, binary=parquet) as f:
        writer = TableWriter(f, columns, parquet)
        background = background and writes_regular_file(f)
        if background:
            writer = BackgroundWrites(writer)
        try:
            yield writer
            writer.close()
        except BaseException:
            if background:
                writer.abandon()
            raise


def write_table(path, columns, data) -> int:
    """Write a whole 2-D float array (rows x len(columns)) to ``path`` as CSV or Parquet
    (by suffix), atomically; the number of rows written."""
    with open_table(path, columns) as writer:
        writer.write(data)
    return writer.rows


def result_array(result) -> np.ndarray:
    """A SimulationResult as one 2-D float64 array in its ``columns`` order (time,
    outputs, controls)."""
    return result.array()


def read_parquet(path) -> tuple[tuple, np.ndarray]:
    """(columns, 2-D float64 array) of a Parquet result file."""
    from ..extras import require
    pq = require("pyarrow.parquet", "reading Parquet")
    table = pq.read_table(path)
    data = np.column_stack([c.to_numpy() for c in table.columns]) if table.num_columns \
        else np.empty((table.num_rows, 0))
    return tuple(table.column_names), data.astype(np.float64, copy=False)
