"""The SSP fixture's staleness check itself: a bundle hash that differs is seen."""

import json
import shutil
import zipfile

from .conftest import bundle_hash, fresh_bundle_hash, stale_fmus


def test_fresh_stage_hash_is_the_dist_fmus_after_the_fixture(helicopter_fmus):
    expected = fresh_bundle_hash()
    assert bundle_hash(helicopter_fmus / "osp" / "Helicopter.fmu") == expected
    assert stale_fmus(helicopter_fmus, expected) == []


def test_an_fmu_with_another_bundle_hash_is_stale(helicopter_fmus, tmp_path):
    (tmp_path / "osp").mkdir()
    good = helicopter_fmus / "Helicopter.fmu"
    shutil.copyfile(good, tmp_path / "Helicopter.fmu")
    bad = tmp_path / "osp" / "Helicopter.fmu"
    with zipfile.ZipFile(good) as src, zipfile.ZipFile(bad, "w") as dst:
        for item in src.infolist():
            data = src.read(item)
            if item.filename == "resources/heli_fmu_bundle.json":
                info = json.loads(data)
                info["hash"] = "0" * 16
                data = json.dumps(info).encode()
            dst.writestr(item, data)
    expected = fresh_bundle_hash()
    assert stale_fmus(tmp_path, expected) == ["osp/Helicopter.fmu"]
    assert stale_fmus(tmp_path / "missing", expected) == ["Helicopter.fmu",
                                                          "osp/Helicopter.fmu"]
