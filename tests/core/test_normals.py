"""PCA normals on simulated scans: floors up, ramps tilted by their angle, walls
horizontal, ceilings toward the scanner, degenerate neighbourhoods NaN."""
import math

import numpy as np
import pytest

import asiswalk
from asiswalk.core import scenes
from asiswalk.core.cloud_ops import estimate_normals, voxel_downsample
from asiswalk.core.scanner_sim import ScanOptions, simulate_scan

OPTS = ScanOptions(horizontal_step_deg=0.5, vertical_step_deg=0.5, max_range=15.0)


def _model(scene):
    scan = simulate_scan(scene, options=OPTS)
    d = voxel_downsample(scan.positions, 0.03, attribute=scan.station)
    n = estimate_normals(d.positions, viewpoints=scan.stations, point_viewpoint=d.attribute)
    return d.positions, n


def test_ramp_normals_tilt_by_the_ramp_angle():
    sc = scenes.ramps(angles=(3.0, 6.0))
    q, n = _model(sc)
    for r in sc.truth["ramps"]:
        m = (q[:, 0] > r["x0"] + 0.3) & (q[:, 0] < r["x1"] - 0.3) & (q[:, 1] > 0.3) & \
            (q[:, 1] < 1.2) & (q[:, 2] < r["z1"] + 0.05)
        tilt = np.degrees(np.arccos(np.clip(n.normals[m, 2], -1, 1)))
        assert m.sum() > 200
        assert abs(np.median(tilt) - r["angle_deg"]) < 0.3
        assert np.median(n.normals[m, 0]) < 0          # faces downhill (-x)
        assert np.median(n.curvature[m]) < 0.01


def test_walls_horizontal_ceiling_faces_the_scanner():
    sc = scenes.l_corridor()
    q, n = _model(sc)
    wall = (q[:, 1] < 0.01) & (q[:, 2] > 0.5) & (q[:, 2] < 2.0) & (q[:, 0] > 0.5) & (q[:, 0] < 7)
    assert np.abs(n.normals[wall, 2]).max() < 0.2
    assert np.median(n.normals[wall, 1]) > 0.99          # toward the corridor (+y)
    ceil = q[:, 2] > 2.49
    assert np.median(n.normals[ceil, 2]) < -0.99
    floor = (np.abs(q[:, 2]) < 0.005) & (q[:, 0] > 0.5) & (q[:, 0] < 3.5)
    assert np.median(n.normals[floor, 2]) > 0.999
    # Without a viewpoint everything near-horizontal faces up, the ceiling too.
    up = estimate_normals(q)
    assert np.nanmin(up.normals[:, 2]) >= 0


def test_degenerate_and_bad_input():
    line = np.stack([np.linspace(0, 1, 50), np.zeros(50), np.zeros(50)], 1).astype(np.float32)
    n = estimate_normals(line)
    assert n.degenerate == 50 and np.isnan(n.normals).all() and np.isnan(n.curvature).all()
    with pytest.raises(asiswalk.ParameterError, match="k"):
        estimate_normals(line, k=1)
    bad = line.copy()
    bad[3, 1] = np.nan
    with pytest.raises(asiswalk.ParameterError, match="row 3"):
        estimate_normals(bad)
    with pytest.raises(asiswalk.ParameterError, match="point_viewpoint"):
        estimate_normals(line, viewpoints=[[0, 0, 1]], point_viewpoint=np.full(50, 4, np.int32))
    assert estimate_normals(np.zeros((0, 3), np.float32)).normals.shape == (0, 3)
