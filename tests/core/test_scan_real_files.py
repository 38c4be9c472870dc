"""Every file in ../shared/data/scans read by read_scan and checked against its header
or an independent parse of the same file (scan_helpers: numpy + a Python LZF decoder)."""
import struct

import numpy as np
import pytest

import asiswalk
from scan_helpers import las_header, parse_pcd, parse_ply_vertices

SCANS = ("room_scan1.pcd", "room_scan1_written_by_pcl.ply", "samp11-utm.pcd",
         "samp11-utm-ground.pcd", "autzen_trim.las", "autzen_trim.laz", "1.2-with-color.las")


@pytest.fixture(scope="module")
def scans(shared_data):
    return shared_data / "scans"


def test_every_scan_file_in_the_folder_is_covered(scans):
    present = {p.name for p in scans.iterdir() if not p.name.startswith("LICENSE")}
    assert present == set(SCANS)


@pytest.mark.parametrize("name,count", [("room_scan1.pcd", 112586),
                                        ("samp11-utm.pcd", 38010),
                                        ("samp11-utm-ground.pcd", 21786)])
def test_pcd_binary_compressed_matches_an_independent_parse(scans, name, count):
    cloud = asiswalk.read_scan(scans / name)
    ref = parse_pcd(scans / name)
    assert len(cloud) == count == len(ref)
    # The local-origin path keeps every point within 1 mm of its double value
    # (the UTM files are around 5.4e6 m, where float32 alone is off by ~0.25 m).
    assert np.abs(cloud.world_positions() - ref).max() < 1e-3
    lo, hi = cloud.bounds()
    np.testing.assert_allclose(lo, ref.min(axis=0), atol=1e-3)
    np.testing.assert_allclose(hi, ref.max(axis=0), atol=1e-3)


def test_utm_origin_is_whole_metres_near_the_data(scans):
    cloud = asiswalk.read_scan(scans / "samp11-utm.pcd")
    assert cloud.origin[1] > 5e6 and np.all(cloud.origin == np.round(cloud.origin))
    assert np.abs(cloud.positions).max() < 1e4


def test_ply_written_by_pcl_with_camera_element(scans):
    cloud = asiswalk.read_scan(scans / "room_scan1_written_by_pcl.ply")
    ref = parse_ply_vertices(scans / "room_scan1_written_by_pcl.ply")
    assert len(cloud) == 112586
    np.testing.assert_array_equal(cloud.world_positions(), ref)
    pcd = asiswalk.read_scan(scans / "room_scan1.pcd")
    np.testing.assert_array_equal(cloud.positions, pcd.positions)


@pytest.mark.parametrize("name,units", [("autzen_trim.las", "ft"), ("1.2-with-color.las", "m")])
def test_las_counts_and_ranges_match_the_header(scans, name, units):
    header = las_header(scans / name)
    mx_x, mn_x, mx_y, mn_y, mx_z, mn_z = header["bounds"]
    raw = asiswalk.read_scan(scans / name, units="m")  # the file's own numbers
    assert len(raw) == header["count"]
    lo, hi = raw.bounds()
    np.testing.assert_allclose(lo, [mn_x, mn_y, mn_z], atol=0.006)
    np.testing.assert_allclose(hi, [mx_x, mx_y, mx_z], atol=0.006)
    cloud = asiswalk.read_scan(scans / name)
    assert cloud.units == units
    scale = 0.3048 if units == "ft" else 1.0
    np.testing.assert_allclose(cloud.bounds()[0], np.array([mn_x, mn_y, mn_z]) * scale, atol=0.006)
    assert cloud.colors is not None and cloud.colors.dtype == np.uint8
    assert cloud.intensity is not None and cloud.classification is not None


def test_autzen_vlrs_say_international_feet(scans):
    # The data README calls autzen "US survey feet"; the file's own CRS says otherwise:
    # GeoTIFF ProjLinearUnitsGeoKey 3076 = 9002 (foot) and WKT UNIT["foot",0.3048].
    raw = (scans / "autzen_trim.las").read_bytes()
    assert b'UNIT["foot",0.3048' in raw
    assert struct.pack("<HHHH", 3076, 0, 1, 9002) in raw
    assert asiswalk.read_scan(scans / "autzen_trim.las").units == "ft"
    us = asiswalk.read_scan(scans / "autzen_trim.las", units="us-ft")
    assert us.units == "us-ft"


def test_laz_matches_las_point_for_point(scans):
    las = asiswalk.read_scan(scans / "autzen_trim.las")
    laz = asiswalk.read_scan(scans / "autzen_trim.laz")
    assert len(laz) == len(las) == 110000
    assert laz.units == las.units == "ft"
    np.testing.assert_array_equal(laz.origin, las.origin)
    np.testing.assert_array_equal(laz.positions, las.positions)
    np.testing.assert_array_equal(laz.colors, las.colors)
    np.testing.assert_array_equal(laz.intensity, las.intensity)
    np.testing.assert_array_equal(laz.classification, las.classification)


def test_laz_and_las_merge_with_one_origin(scans):
    merged = asiswalk.read_scan([scans / "autzen_trim.laz", scans / "1.2-with-color.las"])
    assert len(merged) == 110000 + 1065
    assert merged.source_units == ["ft", "m"] and merged.units == "mixed"
    las = asiswalk.read_scan(scans / "1.2-with-color.las", origin=tuple(merged.origin))
    np.testing.assert_array_equal(merged.positions[110000:], las.positions)
