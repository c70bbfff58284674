"""The FMU build hands the kernels its warm-up compiled to the package it was built from
(fmu/build.py share_kernels): missing or stale indexes are written with their data files,
one with the current stamp is kept."""

from __future__ import annotations

import pickle

from heli_fmu.fmu.build import _index_stamp, share_kernels


def index(stamp, version="0.68.1") -> bytes:
    return pickle.dumps(version) + pickle.dumps((stamp, {"sig": "f.1.nbc"}))


def test_missing_and_stale_indexes_are_written_current_ones_kept(tmp_path):
    files = {"physics/__pycache__/dynamics.f-10.py311.nbi": index("new"),
             "physics/__pycache__/dynamics.f-10.py311.1.nbc": b"code f",
             "solvers/__pycache__/trim.g-5.py311.nbi": index("new"),
             "solvers/__pycache__/trim.g-5.py311.1.nbc": b"code g",
             "solvers/__pycache__/trim.g-50.py311.1.nbc": b"another function's code"}
    pkg = tmp_path / "heli_fmu"
    (pkg / "solvers" / "__pycache__").mkdir(parents=True)
    kept = index("new") + b""
    (pkg / "solvers" / "__pycache__" / "trim.g-5.py311.nbi").write_bytes(kept)
    assert share_kernels(files, pkg) == 2          # f's index and its code; g's is current
    assert (pkg / "physics/__pycache__/dynamics.f-10.py311.1.nbc").read_bytes() == b"code f"
    assert not (pkg / "solvers/__pycache__/trim.g-5.py311.1.nbc").exists()
    assert not (pkg / "solvers/__pycache__/trim.g-50.py311.1.nbc").exists()

    (pkg / "solvers" / "__pycache__" / "trim.g-5.py311.nbi").write_bytes(index("old"))
    assert share_kernels(files, pkg) == 2          # g's stale index replaced, with its code
    assert _index_stamp((pkg / "solvers/__pycache__/trim.g-5.py311.nbi").read_bytes()) == \
        ("0.68.1", "new")
    assert share_kernels(files, pkg) == 0
    assert not list(pkg.rglob("*.tmp"))


def test_a_package_that_cannot_be_written_gets_nothing(tmp_path):
    pkg = tmp_path / "heli_fmu"
    pkg.write_text("a file where the folder would be")
    assert share_kernels({"physics/__pycache__/x.nbi": index("s")}, pkg) == 0
