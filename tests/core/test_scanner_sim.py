"""Scanner simulator and scenes: points lie on the scene's surfaces, noise, occlusion,
determinism, the committed sample is what the script makes."""
import math
import os

import numpy as np
import pytest

import asiswalk
from asiswalk.core import scenes
from asiswalk.core.scanner_sim import ScanOptions, simulate_scan

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
COARSE = ScanOptions(horizontal_step_deg=0.6, vertical_step_deg=0.6)


def test_stairs_scan_has_points_on_every_tread_at_its_height():
    sc = scenes.stairs(n_steps=9, riser=0.17, tread=0.28)
    scan = simulate_scan(sc, options=COARSE)
    p = scan.positions
    assert p.dtype == np.float32 and p.shape[1] == 3 and scan.station.dtype == np.int32
    assert set(np.unique(scan.station)) == set(range(len(sc.stations)))
    fl = sc.truth["flights"][0]
    assert fl["tread_count"] == 9 and fl["riser_count"] == 10
    for t in fl["treads"]:
        m = (p[:, 0] > t["start"] + 0.05) & (p[:, 0] < t["end"] - 0.05) & \
            (p[:, 1] > 0.1) & (p[:, 1] < 1.1) & (np.abs(p[:, 2] - t["z"]) < 0.05)
        assert m.sum() > 20
        assert abs(np.median(p[m, 2]) - t["z"]) < 0.002


def test_ramp_points_follow_the_slope():
    sc = scenes.ramps(angles=(3.0, 6.0))
    p = simulate_scan(sc, options=COARSE).positions
    for r in sc.truth["ramps"]:
        m = (p[:, 0] > r["x0"] + 0.2) & (p[:, 0] < r["x1"] - 0.2) & (p[:, 1] > 0.2) & \
            (p[:, 1] < 1.3) & (p[:, 2] < r["z1"] + 0.05)
        z_expected = r["z0"] + (p[m, 0] - r["x0"]) * math.tan(math.radians(r["angle_deg"]))
        assert m.sum() > 100
        assert np.abs(p[m, 2] - z_expected).max() < 0.02
        slope = np.polyfit(p[m, 0], p[m, 2], 1)[0]
        assert abs(math.degrees(math.atan(slope)) - r["angle_deg"]) < 0.1


def test_bin_occludes_the_floor_below_it_and_threshold_is_2cm():
    sc = scenes.l_corridor()
    p = simulate_scan(sc, options=COARSE).positions
    x0, y0, x1, y1 = sc.truth["bin_footprint"]
    inside = (p[:, 0] > x0 + 0.01) & (p[:, 0] < x1 - 0.01) & (p[:, 1] > y0 + 0.01) & \
             (p[:, 1] < y1 - 0.01)
    assert np.all(p[inside, 2] > 0.1)          # nothing of the floor under the bin
    thr = sc.truth["threshold"]
    on = (p[:, 1] > thr["y0"] + 0.02) & (p[:, 1] < thr["y1"] - 0.02) & \
         (p[:, 0] > thr["x0"] + 0.1) & (p[:, 0] < thr["x1"] - 0.1) & (p[:, 2] < 0.1)
    assert on.sum() > 10 and abs(np.median(p[on, 2]) - 0.02) < 0.002


def test_deterministic_and_seeded():
    sc = scenes.stairs(n_steps=8)
    a = simulate_scan(sc, options=ScanOptions(horizontal_step_deg=1, vertical_step_deg=1, threads=1))
    b = simulate_scan(sc, options=ScanOptions(horizontal_step_deg=1, vertical_step_deg=1, threads=2))
    c = simulate_scan(sc, options=ScanOptions(horizontal_step_deg=1, vertical_step_deg=1, seed=7))
    assert np.array_equal(a.positions, b.positions) and np.array_equal(a.station, b.station)
    assert not np.array_equal(a.positions, c.positions)


def test_bad_options_raise_parameter_error():
    sc = scenes.stairs(n_steps=8)
    with pytest.raises(asiswalk.ParameterError, match="horizontal_step_deg"):
        simulate_scan(sc, options=ScanOptions(horizontal_step_deg=-1))
    with pytest.raises(asiswalk.ParameterError, match="max_range"):
        simulate_scan(sc, options=ScanOptions(max_range=0.1))
    with pytest.raises(asiswalk.ParameterError, match="stations"):
        simulate_scan(sc, stations=np.zeros((0, 3), np.float32))


def test_committed_sample_scan_is_the_scripted_one():
    import importlib.util
    spec = importlib.util.spec_from_file_location(
        "make_sample_scan", os.path.join(ROOT, "scripts", "make_sample_scan.py"))
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    scene, pos, st = mod.make_sample()
    data = open(os.path.join(ROOT, "assets", "sample_scan.ply"), "rb").read()
    assert len(data) < 3_200_000
    body = data[data.index(b"end_header\n") + len(b"end_header\n"):]
    rec = np.frombuffer(body, dtype=[("x", "<f4"), ("y", "<f4"), ("z", "<f4"), ("s", "u1")])
    assert len(rec) == len(pos)
    # Same geometry (allowing last-bit libm differences between machines).
    assert np.abs(rec["x"] - pos[:, 0]).max() < 1e-4 and np.abs(rec["z"] - pos[:, 2]).max() < 1e-4
    assert np.array_equal(rec["s"], st.astype(np.uint8))
