"""Malformed boundary files (issue 24, item 8): each is a BoundaryError, one line, and
``heli-fmu hq --boundaries FILE`` exits with status 2 before any work."""

from __future__ import annotations

import os
import subprocess
import sys

import pytest

from heli_fmu.cli import main
from heli_fmu.hq.boundaries import BoundaryError, load_boundaries

from .test_boundaries import USER_FILE

MALFORMED = {
    "not TOML": ("schema = 1\n[[boundary]\n", "not valid TOML"),
    "schema 2": (USER_FILE.replace("schema = 1", "schema = 2"), "schema must be 1"),
    "schema true": (USER_FILE.replace("schema = 1", "schema = true"), "schema must be 1"),
    "boundary = 5": ("schema = 1\nboundary = 5\n", "boundary must be an array of tables"),
    "non-table entries": ("schema = 1\nboundary = [1, 2]\n", "boundary 1: expected a table"),
    "limit abc": (USER_FILE.replace("limit = 5.0", 'limit = "abc"'),
                  "limit must be a finite number"),
    "limit nan": (USER_FILE.replace("limit = 5.0", "limit = nan"),
                  "limit must be a finite number"),
    "limit inf": (USER_FILE.replace("limit = 5.0", "limit = -inf"),
                  "limit must be a finite number"),
    "limit 1 and 400 zeros": (USER_FILE.replace("limit = 5.0", "limit = 1" + "0" * 400),
                              "limit must be a finite number"),
    "2-point region": (USER_FILE.replace("[[2.0, 0.0], [10.0, 0.0], ", "[", 1),
                       "at least 3 distinct points"),
    "points abc": (USER_FILE.replace("points = [[2.0", 'points = "abc"\nxx = [[2.0', 1)
                   .replace("xx = ", "applies_to = \"\"\n#", 1),
                   "points must be a list of [x, y] pairs"),
    "NaN point": (USER_FILE.replace("[10.0, 0.0]", "[nan, 0.0]", 1),
                  "points[1][0] must be a finite number"),
    "level 0": (USER_FILE.replace("level = 1", "level = 0", 1), "level must be an integer"),
    "level true": (USER_FILE.replace("level = 1", "level = true", 1),
                   "level must be an integer"),
    "source without figure or table": (USER_FILE.replace('figure = "1"\n', "", 1),
                                       "document, section and figure or table"),
    "string source": (USER_FILE.replace('[boundary.source]\ndocument = "test document"\n'
                                        'section = "1.1"\nfigure = "1"\n',
                                        'source = "ADS-33E"\n', 1),
                      "'source' must be a table"),
    "source figure a number": (USER_FILE.replace('figure = "1"', "figure = 1", 1),
                               "source.figure must be a non-empty string"),
    "metric a list": (USER_FILE.replace('metric = "roll"', "metric = [1]", 1),
                      "metric must be a non-empty string"),
    "empty file": ("", "schema must be 1"),
    "nested 20000 deep": ("schema = 1\nx = " + "[" * 20000 + "]" * 20000 + "\n",
                          "nested too deeply"),
}


@pytest.mark.parametrize("name", MALFORMED)
def test_malformed_boundary_file_is_one_line(name, tmp_path):
    text, needle = MALFORMED[name]
    p = tmp_path / "b.toml"
    p.write_text(text)
    with pytest.raises(BoundaryError, match=None) as info:
        load_boundaries(p)
    message = str(info.value)
    assert needle in message and "\n" not in message


def test_non_utf8_and_huge_boundary_files(tmp_path):
    bad = tmp_path / "latin1.toml"
    bad.write_bytes(USER_FILE.replace('"test document"', '"caf\xe9"').encode("latin-1"))
    with pytest.raises(BoundaryError, match="boundary file .* is not UTF-8 text"):
        load_boundaries(bad)
    huge = tmp_path / "huge.toml"
    with open(huge, "wb") as f:                 # 1 GiB, sparse: nothing is written
        f.truncate(1 << 30)
    with pytest.raises(BoundaryError, match="larger than the limit of 1048576 bytes"):
        load_boundaries(huge)


def test_fifo_boundary_file_is_refused_without_waiting(tmp_path):
    fifo = tmp_path / "b.toml"
    os.mkfifo(fifo)
    p = subprocess.run([sys.executable, "-c", "import sys\n"
                        "from heli_fmu.hq.boundaries import load_boundaries, BoundaryError\n"
                        "try:\n    load_boundaries(sys.argv[1])\n"
                        "except BoundaryError as e:\n    print(e)\n", str(fifo)],
                       capture_output=True, text=True, timeout=60)
    assert "not a regular file" in p.stdout, p.stderr[-2000:]


@pytest.mark.parametrize("name", ["schema 2", "limit nan", "string source", "empty file"])
def test_hq_with_a_malformed_boundary_file_exits_2_before_any_work(name, tmp_path, capsys,
                                                                   monkeypatch):
    from heli_fmu.hq import report

    def no_work(*a, **k):
        raise AssertionError("the assessment ran")
    monkeypatch.setattr(report, "assess_and_write", no_work)
    p = tmp_path / "b.toml"
    p.write_text(MALFORMED[name][0])
    code = main(["hq", "--boundaries", str(p), "--output", str(tmp_path / "hq")])
    err = capsys.readouterr().err
    assert code == 2, err
    assert err.count("\n") == 1 and err.startswith("heli-fmu: error: ")
    assert MALFORMED[name][1] in err
    assert not (tmp_path / "hq").exists()
