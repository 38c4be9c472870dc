"""read_scan on small files with known content: each format, units, origin, merge, progress."""
import struct

import numpy as np
import pytest

import asiswalk
from scan_helpers import write_ply_binary


def test_ply_binary_both_endians_with_colours_and_a_face_element(tmp_path):
    xyz = np.array([[1, 2, 3], [4.5, -5, 6], [0, 0, 0.25]], np.float32)
    rgb = np.array([[255, 0, 0], [0, 128, 0], [1, 2, 3]], np.uint8)
    for big in (False, True):
        path = tmp_path / f"c{int(big)}.ply"
        write_ply_binary(path, xyz, rgb, big_endian=big)
        cloud = asiswalk.read_scan(path)
        assert isinstance(cloud, asiswalk.PointCloud)
        assert len(cloud) == 3
        assert cloud.positions.dtype == np.float32 and cloud.positions.shape == (3, 3)
        np.testing.assert_array_equal(cloud.positions, xyz)
        np.testing.assert_array_equal(cloud.colors, rgb)
        assert cloud.normals is None and cloud.intensity is None and cloud.classification is None
        assert cloud.units == "m" and cloud.dropped_nonfinite == 0
        assert cloud.origin.dtype == np.float64 and cloud.viewpoints.shape == (0, 3)
        assert cloud.sources == [str(path)]


def test_ply_ascii_normals_intensity_and_extra_properties(tmp_path):
    path = tmp_path / "a.ply"
    path.write_text("ply\nformat ascii 1.0\nelement vertex 2\nproperty double x\nproperty double y\n"
                    "property double z\nproperty float nx\nproperty float ny\nproperty float nz\n"
                    "property int label\nproperty float intensity\nend_header\n"
                    "1 2 3 0 0 1 7 0.5\n4 5 6 1 0 0 8 0.75\n")
    cloud = asiswalk.read_scan(str(path))
    np.testing.assert_array_equal(cloud.normals, [[0, 0, 1], [1, 0, 0]])
    np.testing.assert_array_equal(cloud.intensity, np.array([0.5, 0.75], np.float32))
    assert cloud.fields() == ["normals", "intensity"]


def test_pcd_ascii_packed_rgb_and_viewpoint(tmp_path):
    rgb_float = struct.unpack("<f", struct.pack("<I", 0x00FF8001))[0]
    path = tmp_path / "v.pcd"
    path.write_text("VERSION 0.7\nFIELDS x y z rgb\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\n"
                    "WIDTH 2\nHEIGHT 1\nVIEWPOINT 1.5 2 3 1 0 0 0\nPOINTS 2\nDATA ascii\n"
                    f"1 2 3 {rgb_float:.9g}\nnan nan nan 0\n")
    cloud = asiswalk.read_scan(path)
    assert len(cloud) == 1 and cloud.dropped_nonfinite == 1
    np.testing.assert_array_equal(cloud.colors, [[255, 128, 1]])
    np.testing.assert_array_equal(cloud.viewpoints, [[1.5, 2, 3]])


@pytest.mark.parametrize("name,text,xyz,extra", [
    ("a.xyz", "1 2 3\n4 5 6\n", [[1, 2, 3], [4, 5, 6]], {}),
    ("a.csv", "x,y,z,r,g,b\n1,2,3,10,20,30\n", [[1, 2, 3]], {"colors": [[10, 20, 30]]}),
    ("a.txt", "//X Y Z Intensity\n1 2 3 9\n", [[1, 2, 3]], {"intensity": [9]}),
    ("a.pts", "1\n1 2 3 -5 7 8 9\n", [[1, 2, 3]], {"intensity": [-5], "colors": [[7, 8, 9]]}),
])
def test_text_formats(tmp_path, name, text, xyz, extra):
    path = tmp_path / name
    path.write_text(text)
    cloud = asiswalk.read_scan(path)
    np.testing.assert_array_equal(cloud.positions, np.array(xyz, np.float32))
    for field, value in extra.items():
        np.testing.assert_array_equal(getattr(cloud, field), value)


def test_units_option_converts_to_metres(tmp_path):
    path = tmp_path / "f.xyz"
    path.write_text("10 20 30\n")
    assert asiswalk.read_scan(path).units == "m"
    ft = asiswalk.read_scan(path, units="ft")
    assert ft.units == "ft"
    np.testing.assert_allclose(ft.positions, [[3.048, 6.096, 9.144]], rtol=1e-6)
    us = asiswalk.read_scan(path, units="us-ft")
    np.testing.assert_allclose(us.positions[0, 0], 10 * 1200 / 3937, rtol=1e-6)
    with pytest.raises(asiswalk.ParameterError, match="units"):
        asiswalk.read_scan(path, units="yards")


def test_utm_coordinates_keep_a_millimetre_through_the_local_origin(tmp_path):
    rng = np.random.default_rng(7)
    world = np.column_stack([512000 + rng.uniform(0, 2000, 5000), 5403000 + rng.uniform(0, 2000, 5000),
                             rng.uniform(250, 450, 5000)])
    path = tmp_path / "utm.xyz"
    np.savetxt(path, world, fmt="%.4f")
    world = np.loadtxt(path)  # the values as written
    cloud = asiswalk.read_scan(path)
    first = world[0]
    np.testing.assert_array_equal(cloud.origin, [np.round(first[0]), np.round(first[1]), 0])
    assert np.abs(cloud.world_positions() - world).max() < 1e-3
    # Without the shift float32 would lose about 0.25 m here:
    assert np.abs(world.astype(np.float32).astype(np.float64) - world).max() > 0.05
    given = asiswalk.read_scan(path, origin=(512000, 5403000, 0))
    np.testing.assert_array_equal(given.origin, [512000, 5403000, 0])
    assert np.abs(given.world_positions() - world).max() < 1e-3


def test_several_files_merge_with_one_origin(tmp_path):
    a, b = tmp_path / "a.xyz", tmp_path / "b.ply"
    a.write_text("2000.25 3000 1 9 9 9\n")
    write_ply_binary(b, [[2010, 3010, 2], [2020, 3020, 3]], [[1, 2, 3], [4, 5, 6]], extra_face=False)
    cloud = asiswalk.read_scan([a, b])
    assert len(cloud) == 3
    np.testing.assert_array_equal(cloud.origin, [2000, 3000, 0])
    np.testing.assert_allclose(cloud.world_positions(), [[2000.25, 3000, 1], [2010, 3010, 2],
                                                         [2020, 3020, 3]])
    np.testing.assert_array_equal(cloud.colors, [[9, 9, 9], [1, 2, 3], [4, 5, 6]])
    assert cloud.sources == [str(a), str(b)]


def test_nonfinite_points_are_dropped_and_counted(tmp_path):
    path = tmp_path / "n.ply"
    write_ply_binary(path, [[1, 2, 3], [np.nan, 0, 0], [0, np.inf, 0], [4, 5, 6]], extra_face=False)
    cloud = asiswalk.read_scan(path)
    assert len(cloud) == 2 and cloud.dropped_nonfinite == 2
    np.testing.assert_array_equal(cloud.positions, [[1, 2, 3], [4, 5, 6]])


def test_progress_is_called_and_can_cancel(tmp_path):
    path = tmp_path / "big.xyz"
    path.write_text("1 2 3\n" * 100000)
    seen = []
    cloud = asiswalk.read_scan(path, progress=lambda f, stage: seen.append((f, stage)))
    assert len(cloud) == 100000
    assert seen and seen[-1][0] == 1.0
    assert all(b[0] >= a[0] for a, b in zip(seen, seen[1:]))
    with pytest.raises(asiswalk.CancelledError):
        asiswalk.read_scan(path, progress=lambda f, stage: False)
