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
(the last, torn line of a killed run is ignored). A point is done when its status is not
``missing``: failed points are done too (their reason is the result).
"""

from __future__ import annotations

import json
import os
import shutil
import time
from pathlib import Path

import numpy as np

from .spec import SpecError, SweepSpec, axis_info
from .variables import MISSING, extra_coords, fill_value, sample_only, variables

STORE_NAME = "sweep.zarr"
JOURNAL_NAME = "points.jsonl"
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
                        helicopter=spec.helicopter_name, runs=1,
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
        os.rename(tmp, self.path)             # a store exists whole or not at all
        self.data = {n: ds[n].values.copy() for n in self.vars}
        self.run = 1

    def _load(self) -> None:
        import xarray as xr
        try:
            ds = xr.open_zarr(str(self.path), consolidated=False)
        except Exception as exc:  # noqa: BLE001 - any reading error is one line
            raise SpecError(f"--output: {self.path} is not a readable sweep store: {exc}") \
                from None
        if ds.attrs.get("spec_digest") != self.spec.digest():
            raise SpecError(f"--output: {self.dir} holds a different sweep (its spec "
                            f"differs); give a new output folder")
        self.data = {n: ds[n].values.copy() for n in self.vars}
        self.run = int(ds.attrs.get("runs", 1)) + 1

    def _replay(self) -> int:
        """Apply the journal's points (a killed run's, not yet flushed); returns how many."""
        n = 0
        for rec in journal_records(self.journal_path):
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


def journal_records(path: Path):
    """The points of a journal, in order; a torn (last) line is skipped."""
    if not path.exists():
        return
    with open(path, encoding="utf-8") as f:
        for line in f:
            try:
                yield json.loads(line)
            except ValueError:
                continue


def open_results(directory: str | Path):
    """The Dataset of a sweep's output folder, fully loaded, with the points of its
    journal applied (a running or killed sweep's latest points); reads only."""
    import xarray as xr
    directory = Path(directory)
    with xr.open_zarr(str(directory / STORE_NAME), consolidated=False) as ds:
        ds = ds.load()
    for rec in journal_records(directory / JOURNAL_NAME):
        idx = dict(zip(ds["status"].dims, np.unravel_index(int(rec["index"]),
                                                           ds["status"].shape)))
        for name, value in rec.get("values", {}).items():
            if name in ds.data_vars and set(idx) <= set(ds[name].dims):
                ds[name][idx] = value
        for name in ("reason", "run", "wall_time", "status"):
            if name in rec:
                ds[name][idx] = rec[name]
    return ds
