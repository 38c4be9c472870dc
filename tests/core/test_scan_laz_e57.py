"""LAZ and E57 go through laspy/pye57; without them (Debian's Blender Python) the error says
what to install or convert to."""
import sys

import numpy as np
import pytest

import asiswalk


def test_laz_without_laspy_says_what_to_do(shared_data, monkeypatch):
    monkeypatch.setitem(sys.modules, "laspy", None)  # import laspy -> ImportError
    path = shared_data / "scans" / "autzen_trim.laz"
    with pytest.raises(asiswalk.ScanFormatError) as info:
        asiswalk.read_scan(path)
    message = str(info.value)
    assert str(path) in message and "laspy" in message and "lazrs" in message
    assert "convert" in message and "LAS" in message


def test_e57_without_pye57_says_what_to_do(tmp_path, monkeypatch):
    monkeypatch.setitem(sys.modules, "pye57", None)
    path = tmp_path / "scan.e57"
    path.write_bytes(b"ASTM-E57" + bytes(100))
    with pytest.raises(asiswalk.ScanFormatError) as info:
        asiswalk.read_scan(path)
    assert "pye57" in str(info.value) and "convert" in str(info.value)


def test_e57_written_by_pye57_reads_with_pose_and_intensity(tmp_path):
    pye57 = pytest.importorskip("pye57")
    path = tmp_path / "two.e57"
    rng = np.random.default_rng(3)
    xyz = rng.uniform(-5, 5, (200, 3))
    data = {"cartesianX": xyz[:, 0], "cartesianY": xyz[:, 1], "cartesianZ": xyz[:, 2],
            "intensity": rng.uniform(0, 1, 200)}
    e57 = pye57.E57(str(path), mode="w")
    e57.write_scan_raw(data, rotation=np.array([1.0, 0, 0, 0]),
                       translation=np.array([512000.0, 5403000.0, 10.0]))
    e57.close()
    cloud = asiswalk.read_scan(path)
    assert len(cloud) == 200
    expected = xyz + [512000.0, 5403000.0, 10.0]
    assert np.abs(cloud.world_positions() - expected).max() < 1e-3
    np.testing.assert_array_equal(cloud.origin, np.round(expected[0]) * [1, 1, 0])
    np.testing.assert_array_equal(cloud.viewpoints, [[512000.0, 5403000.0, 10.0]])
    np.testing.assert_allclose(cloud.intensity, data["intensity"], rtol=1e-6)


def test_corrupt_e57_is_a_scan_format_error(tmp_path):
    pytest.importorskip("pye57")
    path = tmp_path / "bad.e57"
    path.write_bytes(b"ASTM-E57" + bytes(2000))
    with pytest.raises(asiswalk.ScanFormatError) as info:
        asiswalk.read_scan(path)
    assert str(path) in str(info.value)
