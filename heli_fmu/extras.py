"""The optional parts of heli-fmu and the packages each needs (pyproject.toml's extras).

The core (data, physics, output, solvers, model) installs with numpy, scipy and numba;
each interface needs an extra: ``pip install 'heli-fmu[fmu]'`` and so on, or ``[all]``.
A missing package is reported in one line that names the extra to install
(``missing_extra_message``); the CLI does that for every command.
"""

from __future__ import annotations

#: importable top-level name -> the extra that installs it
PACKAGE_EXTRA = {
    "fmpy": "fmu", "pythonfmu": "fmu",
    "libcosimpy": "cosim",
    "dask": "sweep", "distributed": "sweep", "bokeh": "sweep", "xarray": "sweep",
    "zarr": "sweep", "tqdm": "sweep",
    "control": "hq",
    "matplotlib": "plots",
    "pyarrow": "parquet",
}

#: extra -> what it is for (the README and the messages say it this way)
EXTRAS = {
    "fmu": "build and run the FMUs (pythonfmu, fmpy)",
    "cosim": "SSP systems in libcosim (libcosimpy)",
    "sweep": "sweeps on dask with a zarr store and their plots (dask, distributed, bokeh, "
             "xarray, zarr, tqdm; matplotlib)",
    "hq": "handling qualities (python-control)",
    "plots": "figures (matplotlib)",
    "parquet": "Parquet result files and the fast CSV formatter (pyarrow)",
}


class MissingExtra(ImportError):
    """An optional package is not installed; the message names the extra."""


def missing_extra_message(exc: ImportError, what: str = "this") -> str | None:
    """One line naming the extra that installs the module ``exc`` did not find, or None
    when that module belongs to no extra (a real import error)."""
    name = (getattr(exc, "name", None) or "").split(".")[0]
    extra = PACKAGE_EXTRA.get(name)
    if extra is None:
        return None
    return (f"{what} needs {name}, which is not installed: "
            f"pip install 'heli-fmu[{extra}]' (or 'heli-fmu[all]')")


def require(module: str, what: str):
    """``importlib.import_module(module)``, or MissingExtra naming the extra."""
    import importlib
    try:
        return importlib.import_module(module)
    except ImportError as exc:
        message = missing_extra_message(exc, what)
        if message is None:
            raise
        raise MissingExtra(message, name=exc.name) from None
