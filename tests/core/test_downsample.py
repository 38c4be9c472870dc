"""Voxel down-sampling: centroids, density, deterministic order, bad input."""
import numpy as np
import pytest

import asiswalk
from asiswalk.core import scenes
from asiswalk.core.cloud_ops import voxel_downsample
from asiswalk.core.scanner_sim import ScanOptions, simulate_scan


def test_density_about_1000_points_per_square_metre_on_a_floor():
    sc = scenes.furnished_room()
    scan = simulate_scan(sc, options=ScanOptions(horizontal_step_deg=0.45, vertical_step_deg=0.45,
                                                     max_range=15.0))
    d = voxel_downsample(scan.positions, 0.03)
    q = d.positions
    # An open patch of floor, 1 x 1 m, near a station (dense raw points there).
    m = (q[:, 0] > 3.6) & (q[:, 0] < 4.6) & (q[:, 1] > 0.2) & (q[:, 1] < 1.2) & (np.abs(q[:, 2]) < 0.02)
    assert 900 <= m.sum() <= 1300        # 1 / 0.03^2 = 1111
    assert int(d.count.sum()) == len(scan)
    assert d.positions.dtype == np.float32 and d.count.dtype == np.int32


def test_centroids_and_sorted_keys_are_deterministic():
    rng = np.random.default_rng(3)
    pts = rng.uniform(0, 1, (50000, 3)).astype(np.float32)
    a = voxel_downsample(pts, 0.1, threads=1)
    b = voxel_downsample(pts, 0.1, threads=2)
    assert np.array_equal(a.positions, b.positions) and np.array_equal(a.count, b.count)
    keys = np.floor((pts - pts.min(0)) / 0.1).astype(np.int64)
    uniq, inv = np.unique(keys, axis=0, return_inverse=True)   # lexicographic = x-major
    assert len(a) == len(uniq)
    expect = np.zeros((len(uniq), 3))
    np.add.at(expect, inv.ravel(), pts.astype(np.float64))
    expect /= np.bincount(inv.ravel())[:, None]
    assert np.abs(a.positions - expect).max() < 1e-5


def test_attribute_comes_from_the_first_point_of_the_voxel():
    pts = np.array([[0.01, 0, 0], [0.02, 0, 0], [0.5, 0, 0]], np.float32)
    d = voxel_downsample(pts, 0.1, attribute=np.array([7, 8, 9], np.int32))
    assert d.attribute.tolist() == [7, 9] and d.count.tolist() == [2, 1]


def test_bad_input():
    pts = np.zeros((3, 3), np.float32)
    for bad in (0.0, -0.1, float("nan")):
        with pytest.raises(asiswalk.ParameterError, match="voxel_size"):
            voxel_downsample(pts, bad)
    with pytest.raises(asiswalk.ParameterError):
        voxel_downsample(np.zeros((3, 2), np.float32))
    assert len(voxel_downsample(np.zeros((0, 3), np.float32))) == 0
    d = voxel_downsample(np.full((4, 3), np.nan, np.float32))
    assert len(d) == 0 and d.dropped_nonfinite == 4
