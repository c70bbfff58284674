"""The benchmark runs on a tiny case and reports every quantity (no timing is asserted:
speed is measured by the benchmark itself, on a quiet machine)."""

import json

from heli_fmu import bench


def test_bench_quick_native(tmp_path):
    r = bench.run(fmu=None, quick=True)
    acc = r["accuracy"]
    assert set(acc) == {"euler", "rk4"}
    # RK4 must be accurate at a coarser step than explicit Euler
    rk4 = acc["rk4"]["coarsest_accurate_step_deg"]
    euler = acc["euler"]["coarsest_accurate_step_deg"]
    assert rk4 is not None and (euler is None or rk4 > euler)
    for label in ("coarsest", "paper_0.5deg"):
        v = r["native"][label]["dynamic"]
        assert v["wall_s"] > 0 and v["real_time_factor"] > 0 and v["trim_and_response_s"] > 0
    t = r["trim_and_linearize"]
    assert t["trim_s"] > 0 and t["linearize_s"] > 0
    text = bench.format_table(r)
    assert "accuracy rk4" in text and "one trim" in text
    out = tmp_path / "b.json"
    assert bench.main(["--quick", "--output", str(out)]) == 0
    assert json.loads(out.read_text())["accuracy"]["rk4"]["coarsest_accurate_step_deg"] == rk4
