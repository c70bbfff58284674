"""The results store: an xarray Dataset saved as Zarr (``DIR/sweep.zarr``), written as
points finish, kept when a sweep is killed and resumed by running the same command.

Layout: one variable per output (``trim_theta_0``, ``eigenvalue_real``...), dimensions
``inflow`` then the spec's axes (then ``sample`` for an FMU sweep), coordinates in the
spec's units, ``units`` and ``description`` attributes on every variable, and ``status``
/ ``reason`` per point. The spec's text and digest are in the Dataset's attributes.

Writing: every finished point is appended at once to a journal (``DIR/points.jsonl``,
one JSON line, exact floats) and the Zarr arrays are rewritten from memory every
``FLUSH_SECONDS`` and at the end, ``status`` last, then the journal is emptied. The store
is created whole (a temporary folder, renamed) and Zarr writes each chunk atomically (temporary file and rename), so a kill at any time leaves
the arrays as of the last flush plus the journal; opening the store replays the journal
(the last, torn line of a killed run is ignored, and so is any line that is not a record
of this store: an index outside the grid, a status that is not a finished one, values of
the wrong type or shape, an ``ok`` point without its values). A point is done when its
status is not ``missing``: failed points are done too (their reason is the result).

One sweep at a time writes a folder: ``OutputLock`` holds ``DIR/sweep.lock`` (an flock,
with the writer's pid in the file) for the whole run; a second sweep on the folder is
refused with that pid. The kernel drops the flock when its holder dies, so a lock file
left by a killed sweep (its pid dead) is taken over. A store whose arrays are missing,
of the wrong shape or unreadable (a truncated chunk) is ``not a readable sweep store``.
"""

from __future__ import annotations

import json
import os
import shutil
import time
from pathlib import Path

import numpy as np

from .spec import SpecError, SweepSpec, axis_info
from .variables import MISSING, STATUS, extra_coords, fill_value, sample_only, variables

STORE_NAME = "sweep.zarr"
JOURNAL_NAME = "points.jsonl"
LOCK_NAME = "sweep.lock"
#: variables every point has, whatever its status (not results)
COMMON = ("reason", "run", "wall_time", "status")


class StoreError(SpecError):
    """An output folder that cannot be used: in use by another sweep, or holding a store
    that cannot be read (bad input: exit status 2)."""


class OutputLock:
    """``DIR/sweep.lock``, held (flock) while a sweep writes DIR; the file holds the pid."""

    def __init__(self, directory: str | Path):
        self.dir = Path(directory)
        self.path = self.dir / LOCK_NAME
        self.fd = None

    def __enter__(self) -> "OutputLock":
        import fcntl
        self.dir.mkdir(parents=True, exist_ok=True)
        while True:
            fd = os.open(self.path, os.O_RDWR | os.O_CREAT, 0o644)
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except OSError:
                pid = _read_pid(fd)
                os.close(fd)
                raise StoreError(f"--output: {self.dir} is in use by pid {pid or '?'} "
                                 f"(another sweep is writing it; wait for it or give "
                                 f"another folder)") from None
            try:            # the holder may have removed the file between open and flock
                same = os.stat(self.path).st_ino == os.fstat(fd).st_ino
            except FileNotFoundError:
                same = False
            if same:
                break
            os.close(fd)
        os.ftruncate(fd, 0)          # a stale pid (a killed sweep's) is replaced
        os.write(fd, f"{os.getpid()}\n".encode())
        self.fd = fd
        return self

    def __exit__(self, *exc) -> bool:
        if self.fd is not None:
            try:
                os.unlink(self.path)     # while still holding it (see __enter__)
            except FileNotFoundError:
                pass
            os.close(self.fd)
            self.fd = None
        return False


def _read_pid(fd: int) -> int | None:
    try:
        text = os.pread(fd, 32, 0).decode("ascii", "replace").strip()
    except OSError:
        return None
    return int(text) if text.isdigit() else None


def valid_record(rec, shape: tuple, arrays: dict):
    """``rec`` (a decoded journal line) if it is a finished point of a store of grid
    ``shape`` whose per-point arrays are ``arrays`` (name -> (dtype, extra shape, needed
    when ok)), else None: it is then ignored, as a torn line is."""
    if not isinstance(rec, dict):
        return None
    index, status = rec.get("index"), rec.get("status")
    if not _is_int(index) or not 0 <= index < int(np.prod(shape)):
        return None
    if not _is_int(status) or not MISSING < status < len(STATUS):
        return None
    values = rec.get("values", {})
    if not isinstance(values, dict):
        return None
    if "reason" in rec and not isinstance(rec["reason"], str):
        return None
    if "run" in rec and not (_is_int(rec["run"]) and 1 <= rec["run"] < 2 ** 31):
        return None
    if "wall_time" in rec and rec["wall_time"] is not None and not (
            isinstance(rec["wall_time"], (int, float)) and not isinstance(rec["wall_time"], bool)):
        return None
    for name, value in values.items():
        if name not in arrays:
            continue
        dtype, extra, _ = arrays[name]
        if not _fits(value, dtype, extra):
            return None
    if status == 1 and any(need and name not in values for name, (_, _, need)
                           in arrays.items()):
        return None                      # an ok point has every result
    return rec


def _is_int(v) -> bool:
    return isinstance(v, int) and not isinstance(v, bool)


def _fits(value, dtype, extra: tuple) -> bool:
    """Is ``value`` (from JSON) a number, or nested lists of numbers, of shape ``extra``
    that the array's dtype holds?"""
    dtype = np.dtype(dtype)
    if dtype.kind == "O":
        return isinstance(value, str)
    try:
        a = np.asarray(value)
    except (ValueError, TypeError, OverflowError):
        return False
    if a.shape != tuple(extra) or a.dtype.kind not in ("iu" if dtype.kind in "iu" else "iuf"):
        return False
    if dtype.kind in "iu" and a.size:
        info = np.iinfo(dtype)
        return bool(info.min <= a.min() and a.max() <= info.max)
    return True
FLUSH_SECONDS = 2.0
MAX_CHUNK = 1 << 22            # elements per chunk; larger variables are chunked on dim 0


class Store:
    """The Dataset of one sweep, in memory and on disk (Zarr + journal)."""

    def __init__(self, directory: str | Path, spec: SweepSpec):
        self.dir = Path(directory)
        self.spec = spec
        self.path = self.dir / STORE_NAME
        self.journal_path = self.dir / JOURNAL_NAME
        self.vars = variables(spec)
        self.fixed = sample_only(spec)
        self.shape = spec.shape
        self.data: dict[str, np.ndarray] = {}
        self.dirty = False
        self.last_flush = time.monotonic()
        self.run = 1
        self._journal = None

    # ------------------------------------------------------------- opening
    def open(self) -> "Store":
        import zarr
        self.dir.mkdir(parents=True, exist_ok=True)
        if self.path.exists():
            self._load()
        else:
            self._create()
        self._group = zarr.open_group(str(self.path), mode="r+")
        self._arrays = {n: self._group[n] for n in self.vars if n not in self.fixed}
        replayed = self._replay()
        self._group.attrs["runs"] = self.run
        _consolidate(self.path)               # the attributes changed
        if replayed:
            self.flush()
        self._journal = open(self.journal_path, "a", encoding="utf-8")
        return self

    def _template(self):
        import xarray as xr
        spec = self.spec
        coords = {"inflow": ("inflow", np.array(spec.inflows, dtype=object),
                             {"description": "inflow model"})}
        for name, values in spec.axes.items():
            info = axis_info(name)
            coords[name] = (name, np.array(values), {"units": info.unit,
                                                     "description": info.description})
        for name, (values, unit, desc) in extra_coords(spec).items():
            coords[name] = (name, values, {"units": unit, "description": desc})
        grid = spec.dims
        extra = {n: len(c[1]) for n, c in coords.items()}
        data_vars = {}
        for name, v in self.vars.items():
            attrs = {"units": v.units, "description": v.description}
            if name in self.fixed:
                data_vars[name] = (("sample",), np.asarray(spec.draws[name]), attrs)
                continue
            shape = (*self.shape, *(extra[d] for d in v.dims))
            data_vars[name] = ((*grid, *v.dims), np.full(shape, fill_value(v), dtype=v.dtype),
                               attrs)
        ds = xr.Dataset(data_vars, coords=coords)
        ds["status"].attrs.update(flag_values=list(range(5)),
                                  flag_meanings="missing ok no_trim diverged error")
        ds.attrs.update(spec_kind=spec.kind, spec_digest=spec.digest(), spec=spec.text,
                        helicopter=spec.helicopter_name, runs=1, variables=list(self.vars),
                        history="written by heli-fmu " + spec.kind)
        return ds

    def _create(self) -> None:
        ds = self._template()
        encoding = {}
        for name, da in ds.data_vars.items():
            chunks = list(da.shape)
            if da.size > MAX_CHUNK:
                chunks[0] = 1
            encoding[name] = {"chunks": tuple(chunks)}
        tmp = self.path.with_name(self.path.name + ".partial")
        shutil.rmtree(tmp, ignore_errors=True)
        ds.to_zarr(str(tmp), mode="w", encoding=encoding, consolidated=False)
        _consolidate(tmp)
        os.rename(tmp, self.path)             # a store exists whole or not at all
        self.data = {n: ds[n].values.copy() for n in self.vars}
        self.run = 1

    def _load(self) -> None:
        import xarray as xr
        try:
            ds = xr.open_zarr(str(self.path), consolidated=False)
            digest = ds.attrs.get("spec_digest")
        except Exception as exc:  # noqa: BLE001 - any reading error is one line
            raise _unreadable(self.path, exc) from None
        if digest != self.spec.digest():
            raise SpecError(f"--output: {self.dir} holds a different sweep (its spec "
                            f"differs); give a new output folder")
        template = {n: (v.dtype, self._extra_shape(n)) for n, v in self.vars.items()}
        try:
            data = {}
            for n, (dtype, shape) in template.items():
                if n not in ds.variables:
                    raise ValueError(f"it has no {n!r} array")
                values = ds[n].values
                if values.shape != shape:
                    raise ValueError(f"{n!r} has the shape {values.shape}, not {shape}")
                data[n] = values.astype(dtype, copy=True) if dtype != "object" \
                    else values.copy()
            bad = ~np.isin(data["status"], np.arange(len(STATUS)))
            if bad.any():
                raise ValueError(f"'status' holds {int(data['status'][bad].flat[0])}, not "
                                 f"one of 0 to {len(STATUS) - 1}")
            runs = ds.attrs.get("runs", 1)
            if not _is_int(runs) or not 1 <= runs < 2 ** 31 - 1:
                raise ValueError(f"its 'runs' attribute is {runs!r:.40}")
        except Exception as exc:  # noqa: BLE001 - a damaged array or chunk (Zstd...)
            raise _unreadable(self.path, exc) from None
        self.data = data
        self.run = runs + 1

    def _extra_shape(self, name: str) -> tuple:
        if name in self.fixed:
            return (self.spec.samples,)
        extra = {n: len(c[0]) for n, c in extra_coords(self.spec).items()}
        return (*self.shape, *(extra[d] for d in self.vars[name].dims))

    def _record_arrays(self) -> dict:
        """name -> (dtype, extra shape, needed when ok) of the per-point arrays."""
        grid = len(self.shape)
        return {n: (self.data[n].dtype, self.data[n].shape[grid:], n not in COMMON)
                for n in self.vars if n not in self.fixed}

    def _replay(self) -> int:
        """Apply the journal's points (a killed run's, not yet flushed); returns how many."""
        n = 0
        arrays = self._record_arrays()
        for rec in journal_records(self.journal_path):
            if valid_record(rec, self.shape, arrays) is not None:
                self._apply(rec)
                n += 1
        return n

    # ------------------------------------------------------------ points
    @property
    def status(self) -> np.ndarray:
        return self.data["status"]

    def missing(self) -> list[int]:
        """Flat indices of the points still to compute."""
        return [int(i) for i in np.flatnonzero(self.status.reshape(-1) == MISSING)]

    def record(self, rec: dict) -> None:
        """A finished point: journal it now, into the arrays at the next flush."""
        rec = dict(rec, run=self.run)
        self._journal.write(json.dumps(rec) + "\n")
        self._journal.flush()
        self._apply(rec)
        if time.monotonic() - self.last_flush >= FLUSH_SECONDS:
            self.flush()

    def _apply(self, rec: dict) -> None:
        idx = np.unravel_index(int(rec["index"]), self.shape)
        for name, value in rec.get("values", {}).items():
            if name in self.data and name not in self.fixed:
                self.data[name][idx] = np.asarray(value, dtype=self.data[name].dtype) \
                    if self.vars[name].dtype != "object" else value
        self.data["reason"][idx] = rec.get("reason", "")
        self.data["run"][idx] = rec.get("run", self.run)
        self.data["wall_time"][idx] = rec.get("wall_time", np.nan)
        self.data["status"][idx] = rec["status"]
        self.dirty = True

    def flush(self) -> None:
        """Write the arrays (status last), then empty the journal."""
        if self.dirty:
            for name, arr in self._arrays.items():
                if name != "status":
                    arr[...] = self.data[name]
            self._arrays["status"][...] = self.data["status"]
            self.dirty = False
        if self._journal is not None:
            self._journal.truncate(0)
            self._journal.seek(0)
        elif self.journal_path.exists():
            with open(self.journal_path, "w"):
                pass
        self.last_flush = time.monotonic()

    def close(self) -> None:
        self.flush()
        if self._journal is not None:
            self._journal.close()
            self._journal = None
        if self.journal_path.exists() and os.path.getsize(self.journal_path) == 0:
            self.journal_path.unlink()

    def dataset(self):
        """The Dataset as written (open it again from disk)."""
        import xarray as xr
        return xr.open_zarr(str(self.path), consolidated=False)


def _consolidate(path: Path) -> None:
    """Consolidated metadata (what ``xr.open_zarr(path)`` looks for first: without it,
    xarray warns), written again whenever the metadata change. Only the arrays' data
    change afterwards, which consolidated metadata do not hold."""
    import warnings

    import zarr
    with warnings.catch_warnings():      # zarr: "not part of the Zarr format 3 spec yet"
        warnings.simplefilter("ignore")
        zarr.consolidate_metadata(str(path))


def journal_records(path: Path):
    """The points of a journal, in order; a torn (last) line is skipped."""
    if not path.exists():
        return
    with open(path, encoding="utf-8", errors="replace") as f:
        for line in f:
            try:
                yield json.loads(line)
            except (ValueError, RecursionError):
                continue


def _unreadable(path: Path, exc: Exception) -> StoreError:
    reason = " ".join(str(exc).split())[:200] or type(exc).__name__
    return StoreError(f"--output: {path} is not a readable sweep store: {reason}")


def open_results(directory: str | Path):
    """The Dataset of a sweep's output folder, fully loaded, with the points of its
    journal applied (a running or killed sweep's latest points); reads only. A damaged
    store is a StoreError (``not a readable sweep store``)."""
    import xarray as xr
    directory = Path(directory)
    path = directory / STORE_NAME
    try:
        with xr.open_zarr(str(path), consolidated=False) as ds:
            ds = ds.load()
        names = ds.attrs.get("variables", [])            # (stores written before: none)
        missing = [n for n in (*COMMON, *(names if isinstance(names, list) else []))
                   if n not in ds.data_vars]
        if missing:
            raise ValueError(f"it has no {missing[0]!r} array")
        status = ds["status"].values
        if not np.isin(status, np.arange(len(STATUS))).all():
            raise ValueError("'status' holds values outside 0 to 4")
    except Exception as exc:  # noqa: BLE001 - a damaged array or chunk (Zstd...)
        raise _unreadable(path, exc) from None
    dims = ds["status"].dims
    shape = ds["status"].shape
    arrays = {n: (v.dtype, v.shape[len(dims):], n not in COMMON)
              for n, v in ds.data_vars.items() if v.dims[:len(dims)] == dims}
    for rec in journal_records(directory / JOURNAL_NAME):
        if valid_record(rec, shape, arrays) is None:
            continue
        idx = dict(zip(dims, np.unravel_index(int(rec["index"]), shape)))
        for name, value in rec.get("values", {}).items():
            if name in ds.data_vars and set(idx) <= set(ds[name].dims):
                ds[name][idx] = value
        for name in ("reason", "run", "wall_time", "status"):
            if name in rec:
                ds[name][idx] = rec[name]
    return ds
