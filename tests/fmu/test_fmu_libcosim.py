"""A second importer: libcosimpy (OSP FMU, in a fresh process) matches fmpy to 1e-9."""

import json
import math
import subprocess
import sys

import numpy as np

from heli_fmu.physics import conventions as C
from heli_fmu.fmu import fmu_worker, harness


def test_libcosim_run_matches_fmpy(fmus, tmp_path):
    case = harness.Case("libcosim", "updated_drees", 0.1, turn_rate=math.radians(3.0),
                        steps=(harness._step("theta_1c", 1.0, 0.5),
                               harness._step("theta_0", -0.5, 1.0)), duration=1.5)
    spec = case.worker_case(fmus["osp"], outputs=C.OUTPUT_NAMES)
    (tmp_path / "case.json").write_text(json.dumps(spec))
    p = subprocess.run([sys.executable, fmu_worker.__file__, "cosim", str(tmp_path / "case.json"),
                        str(tmp_path / "cosim.npz")], capture_output=True, text=True,
                       timeout=300)
    assert p.returncode == 0, p.stderr[-3000:]
    cos = np.load(tmp_path / "cosim.npz")
    fm = harness.run_fmu(fmus["main"], case, outputs=C.OUTPUT_NAMES)   # Enumeration FMU
    assert len(cos["time"]) == 150
    assert np.max(np.abs(cos["time"] - fm["time"][1:])) < 1e-9
    worst = 0.0
    for k, name in enumerate(C.OUTPUT_NAMES):
        ref = fm[name][1:]
        scale = max(np.max(np.abs(ref)), harness.SCALE_FLOOR)
        worst = max(worst, np.max(np.abs(cos["outputs"][:, k] - ref)) / scale)
    print(f"libcosim vs fmpy: largest relative difference {worst:.3e}")
    assert worst < 1e-9
