"""What the command-line tests share: running ``heli-fmu`` in this process."""

from heli_fmu.cli import main


def run_cli(capsys, *args):
    """(exit status, stdout, stderr) of ``heli-fmu ARGS`` run in this process."""
    code = main([str(a) for a in args])
    out, err = capsys.readouterr()
    return code, out, err


#: a short simulate command line (0.05 s, a row every 0.01 s)
SHORT = ["simulate", "--duration", "0.05", "--output-interval", "0.01"]


def one_line(err: str) -> str:
    """The one line of a CLI error (``heli-fmu: error: ...``); fails on anything else."""
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("heli-fmu") and "error:" in lines[0], err
    return lines[0]
