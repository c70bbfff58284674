"""``python -m heli_fmu.bench``: the benchmark, through the CLI's ``bench`` command (its
arguments are parsed there). An entry point: nothing imports this module."""
import sys

from heli_fmu.cli import main

sys.exit(main(["bench", *sys.argv[1:]]))
