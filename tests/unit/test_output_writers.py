"""The result writers: the fast CSV text is byte for byte what csv.writer wrote with repr,
Parquet holds the same doubles to the last bit, and both are written atomically."""

import csv
import io
import os
import stat
import threading

import numpy as np
import pyarrow.parquet as pq
import pytest

from heli_fmu.output import csv_format, results_io
from heli_fmu.output.atomic import CSVWriter, OutputError, write_csv
from heli_fmu.physics.conventions import OUTPUT_NAMES
from heli_fmu.solvers.simulate import COLUMNS


def _numbers(n_rows, n_cols, seed=0):
    """Doubles of every magnitude (1e-12 to 1e18) and length (1 to 17 digits), with
    zeros of both signs, integers, infinities and NaN among them."""
    rng = np.random.default_rng(seed)
    n = n_rows * n_cols
    x = 10.0 ** rng.uniform(-12, 18, n) * rng.choice([-1.0, 1.0], n)
    digits = rng.integers(1, 18, n)
    x = np.array([float(f"{v:.{int(d)}g}") for v, d in zip(x, digits)])
    x[::37] = 0.0
    x[5::41] = -0.0
    x[7::23] = np.round(x[7::23])
    x[11::301] = np.inf
    x[13::307] = -np.inf
    x[17::311] = np.nan
    return x.reshape(n_rows, n_cols)


def _row_by_row(columns, data) -> str:
    """What CSVWriter wrote before: csv.writer, repr of each float, one row at a time."""
    f = io.StringIO(newline="")
    w = csv.writer(f)
    w.writerow(columns)
    for row in data:
        w.writerow([repr(float(v)) for v in row])
    return f.getvalue()


@pytest.mark.parametrize("threads", [1, 2])
def test_fast_csv_text_is_the_row_by_row_text(monkeypatch, threads):
    monkeypatch.setattr(csv_format, "FORMAT_THREADS", threads)
    data = _numbers(4000, 29)                  # over THREADED_ROWS: threads when given
    assert data.shape[0] >= csv_format.THREADED_ROWS
    columns = [f"c{j}" for j in range(29)]
    f = io.StringIO(newline="")
    CSVWriter(f, columns).write_all(data)
    assert f.getvalue() == _row_by_row(columns, data)


def test_both_formatters_spell_like_repr_at_every_boundary():
    edges = np.array([10.0 ** k for k in range(-12, 19)])
    near = np.concatenate([edges, np.nextafter(edges, 0), np.nextafter(edges, np.inf),
                           3 * edges, -edges, [5e-324, 1.7976931348623157e308]])
    data = near.reshape(-1, 1)
    expected = "".join(repr(float(v)) + "\r\n" for v in near)
    assert csv_format._arrow_spells_like_repr()
    assert csv_format._arrow_rows(data) == expected
    assert csv_format._repr_rows(data) == expected


def test_held_values_keep_their_spelling():
    """Long runs of one number (formatted once per run), with zeros of both signs, NaN
    and numbers that need a layout fix among the runs."""
    runs = [0.0, -0.0, 0.0, np.nan, np.nan, 1e-05, 3.0, 0.017453292519943295, -2e-07]
    col = np.repeat(runs, 40)
    data = np.column_stack([col, col[::-1]])
    assert csv_format.format_csv_rows(data) == csv_format._repr_rows(data)


def test_pure_python_path_gives_the_same_text(monkeypatch):
    data = _numbers(300, 7, seed=1)
    fast = csv_format.format_csv_rows(data)
    monkeypatch.setattr(csv_format, "_arrow_spells_like_repr", lambda: False)
    assert csv_format.format_csv_rows(data) == fast


def test_row_by_row_and_array_writes_agree():
    data = _numbers(50, 3, seed=2)
    a, b = io.StringIO(newline=""), io.StringIO(newline="")
    wa, wb = CSVWriter(a, "xyz"), CSVWriter(b, "xyz")
    for row in data:
        wa.write(row)
    wb.write_all(data[:20])
    wb.write_all(list(map(list, data[20:])))
    assert a.getvalue() == b.getvalue()
    assert wa.rows == wb.rows == 50


def test_empty_and_misshapen_rows(tmp_path):
    out = tmp_path / "e.csv"
    write_csv(out, ("a", "b"), [])
    assert out.read_bytes() == b"a,b\r\n"
    with pytest.raises(ValueError, match="2-D"):
        csv_format.format_csv_rows(np.zeros(3))
    with pytest.raises(ValueError):
        write_csv(tmp_path / "bad.csv", ("a", "b"), np.zeros((4, 3)))
    assert not (tmp_path / "bad.csv").exists()


def test_parquet_holds_the_csv_doubles_to_the_last_bit(tmp_path):
    data = _numbers(1200, len(COLUMNS), seed=3)
    assert results_io.write_table(tmp_path / "run.csv", COLUMNS, data) == 1200
    assert results_io.write_table(tmp_path / "run.parquet", COLUMNS, data) == 1200
    table = pq.read_table(tmp_path / "run.parquet")
    assert tuple(table.column_names) == COLUMNS
    assert all(str(t) == "double" for t in table.schema.types)
    from_parquet = np.column_stack([c.to_numpy() for c in table.columns])
    with open(tmp_path / "run.csv", newline="") as f:
        rows = list(csv.reader(f))
    assert tuple(rows[0]) == COLUMNS
    from_csv = np.array(rows[1:], dtype=float)
    assert from_parquet.view(np.uint64).tolist() == from_csv.view(np.uint64).tolist()
    assert from_parquet.view(np.uint64).tolist() == data.view(np.uint64).tolist()
    columns, back = results_io.read_parquet(tmp_path / "run.parquet")
    assert columns == COLUMNS and back.view(np.uint64).tolist() == data.view(np.uint64).tolist()


def test_parquet_is_atomic_and_keeps_the_mode(tmp_path):
    out = tmp_path / "r.pq"
    data = _numbers(10, 2, seed=4)
    results_io.write_table(out, ("a", "b"), data)
    os.chmod(out, 0o640)
    before = out.read_bytes()
    with pytest.raises(RuntimeError), results_io.open_table(out, ("a", "b")) as w:
        w.write(data[:5])
        raise RuntimeError("a failure in the middle of the run")
    assert out.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["r.pq"]
    results_io.write_table(out, ("a", "b"), data[:3])
    assert stat.S_IMODE(os.stat(out).st_mode) == 0o640
    assert pq.read_table(out).num_rows == 3


def test_table_to_stdout_is_csv(capsys):
    data = np.array([[0.0, 0.1], [1e-05, 2.5]])
    results_io.write_table("-", ("t", "x"), data)
    assert capsys.readouterr().out == "t,x\r\n0.0,0.1\r\n1e-05,2.5\r\n"


def test_unwritable_table_path_fails_before_the_work(tmp_path):
    with pytest.raises(OutputError, match="no such directory"):
        with results_io.open_table(tmp_path / "missing" / "r.parquet", ("a",)):
            pytest.fail("the block must not run")


def test_result_array_is_the_columns_of_a_result():
    from heli_fmu.solvers.simulate import SimulationResult
    t = np.array([0.0, 0.5])
    n = len(OUTPUT_NAMES)
    y = np.arange(2.0 * n).reshape(2, n)
    c = np.full((2, 4), 0.25)
    a = results_io.result_array(SimulationResult(t, y, c))
    assert a.shape == (2, len(COLUMNS)) and a.dtype == np.float64
    np.testing.assert_array_equal(a[:, 0], t)
    np.testing.assert_array_equal(a[:, 1:n + 1], y)
    np.testing.assert_array_equal(a[:, n + 1:], c)


def test_parquet_into_a_fifo_is_written_in_place(tmp_path):
    fifo = tmp_path / "stream.parquet"
    os.mkfifo(fifo)
    data = _numbers(20, 3, seed=5)
    got = {}
    reader = threading.Thread(target=lambda: got.setdefault("bytes", fifo.read_bytes()))
    reader.start()
    results_io.write_table(fifo, ("a", "b", "c"), data)
    reader.join(30)
    back = pq.read_table(io.BytesIO(got["bytes"]))
    assert np.column_stack([c.to_numpy() for c in back.columns]).view(np.uint64).tolist() \
        == data.view(np.uint64).tolist()
    assert stat.S_ISFIFO(os.stat(fifo).st_mode)


@pytest.mark.parametrize("name", ["bg.csv", "bg.parquet"])
def test_background_writes_give_the_same_file(tmp_path, name):
    data = _numbers(3000, 4, seed=5)
    results_io.write_table(tmp_path / ("ref" + name[2:]), ("a", "b", "c", "d"), data)
    with results_io.open_table(tmp_path / name, ("a", "b", "c", "d"), background=True) as w:
        for start in range(0, 3000, 700):          # more blocks than the queue holds
            w.write(data[start:start + 700])
    assert w.rows == 3000
    ref = (tmp_path / ("ref" + name[2:])).read_bytes()
    if name.endswith(".csv"):
        assert (tmp_path / name).read_bytes() == ref
    else:
        assert results_io.read_parquet(tmp_path / name)[1].view(np.uint64).tolist() == \
            data.view(np.uint64).tolist()
    assert not [t for t in threading.enumerate() if t.name == "heli_fmu table writer"]


def test_background_write_error_reaches_the_caller_and_leaves_no_file(tmp_path):
    out = tmp_path / "bad.csv"
    with pytest.raises(ValueError, match="rows of 2 numbers"):
        with results_io.open_table(out, ("a", "b"), background=True) as w:
            w.write(np.zeros((5, 2)))
            w.write(np.zeros((5, 3)))                 # refused in the writing thread
            for _ in range(20):                       # raised by a later write or close
                w.write(np.zeros((5, 2)))
    assert list(tmp_path.iterdir()) == []
    assert not [t for t in threading.enumerate() if t.name == "heli_fmu table writer"]


def test_failed_run_abandons_background_writes(tmp_path):
    out = tmp_path / "r.csv"
    with pytest.raises(RuntimeError):
        with results_io.open_table(out, ("a",), background=True) as w:
            w.write(np.zeros((10, 1)))
            raise RuntimeError("the run failed")
    assert list(tmp_path.iterdir()) == []
    assert not [t for t in threading.enumerate() if t.name == "heli_fmu table writer"]


def test_a_stream_is_written_by_the_callers_thread(tmp_path):
    """Into a FIFO (or standard output) a write waits for the reader, so background
    writes are not used there: a signal in the run must still end it."""
    fifo = tmp_path / "stream.csv"
    os.mkfifo(fifo)
    read_end, write_end = os.pipe()
    with open(tmp_path / "file.csv", "w") as regular, open(os.devnull, "w") as device, \
            os.fdopen(write_end, "w") as pipe, os.fdopen(read_end):
        assert results_io.writes_regular_file(regular)
        assert not results_io.writes_regular_file(device)
        assert not results_io.writes_regular_file(pipe)
    assert not results_io.writes_regular_file(io.StringIO())      # no descriptor
    got = {}
    reader = threading.Thread(target=lambda: got.setdefault("bytes", fifo.read_bytes()))
    reader.start()
    with results_io.open_table(fifo, ("a",), background=True) as w:
        assert type(w) is results_io.TableWriter
        w.write(np.ones((3, 1)))
    reader.join(30)
    assert got["bytes"] == b"a\r\n1.0\r\n1.0\r\n1.0\r\n"


def test_a_failed_run_drops_the_blocks_that_wait(tmp_path, monkeypatch):
    """A run that fails while the writing thread is busy and the queue is full: the
    waiting blocks are dropped, not written, and the block being written ends first."""
    release = threading.Event()
    real_write = results_io.TableWriter.write
    written = []

    def slow_write(self, data):
        release.wait(30)
        written.append(len(data))
        real_write(self, data)
    monkeypatch.setattr(results_io.TableWriter, "write", slow_write)
    out = tmp_path / "r.csv"
    with pytest.raises(RuntimeError):
        with results_io.open_table(out, ("a",), background=True) as w:
            for _ in range(1 + results_io.QUEUE_BLOCKS):   # one written, the rest wait
                w.write(np.zeros((2, 1)))
            threading.Timer(0.5, release.set).start()      # the written block ends later
            raise RuntimeError("the run failed")
    assert written == [2]
    assert list(tmp_path.iterdir()) == []
    assert not [t for t in threading.enumerate() if t.name == "heli_fmu table writer"]
