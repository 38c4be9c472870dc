"""Walk surfaces on simulated scans with known geometry (issue 3 items 3 and 8): the
as-is details survive (threshold, bin hole, furniture), stairs give one surface per tread,
ramps keep their slope."""
import math

import numpy as np
import pytest

import asiswalk
from asiswalk.core import scenes
from asiswalk.core.cloud_ops import estimate_normals, voxel_downsample
from asiswalk.core.scanner_sim import ScanOptions, simulate_scan
from asiswalk.core.walk_surface import WalkSurfaceOptions, extract_walk_surfaces

OPTS = ScanOptions(horizontal_step_deg=0.45, vertical_step_deg=0.45, max_range=15.0)
_CACHE = {}


def model(name, **ws_options):
    if name not in _CACHE:
        sc = getattr(scenes, name)()
        scan = simulate_scan(sc, options=OPTS)
        d = voxel_downsample(scan.positions, 0.03, attribute=scan.station)
        n = estimate_normals(d.positions, viewpoints=scan.stations, point_viewpoint=d.attribute)
        _CACHE[name] = (sc, d.positions, n.normals)
    sc, q, normals = _CACHE[name]
    return sc, q, extract_walk_surfaces(q, normals, **ws_options)


def test_corridor_one_floor_around_the_corner_with_the_threshold_2cm_up():
    sc, q, ws = model("l_corridor")
    t = sc.truth
    floor = ws.surfaces[0]
    assert all(s.reachable for s in ws.surfaces)
    # The floor surface covers both legs (it goes round the corner).
    assert floor.bbox[0] < 0.1 and floor.bbox[2] > t["leg_a"]["x1"] - 0.1
    assert floor.bbox[3] > t["leg_b"]["y1"] - 0.1
    ps = ws.point_surface
    thr = t["threshold"]
    on_floor = ps == 0
    across = on_floor & (q[:, 0] > thr["x0"] + 0.2) & (q[:, 0] < thr["x1"] - 0.2)
    top = across & (q[:, 1] > thr["y0"] + 0.02) & (q[:, 1] < thr["y1"] - 0.02)
    before = across & (q[:, 1] > thr["y0"] - 0.4) & (q[:, 1] < thr["y0"] - 0.1)
    after = across & (q[:, 1] > thr["y1"] + 0.1) & (q[:, 1] < thr["y1"] + 0.4)
    assert top.sum() >= 10 and before.sum() > 50 and after.sum() > 50
    assert abs(np.median(q[top, 2]) - np.median(q[before, 2]) - thr["height"]) < 0.004
    assert abs(np.median(q[top, 2]) - np.median(q[after, 2]) - thr["height"]) < 0.004
    assert abs(np.median(q[before, 2]) - np.median(q[after, 2])) < 0.002


def test_bin_leaves_a_hole_and_its_top_is_not_floor():
    sc, q, ws = model("l_corridor")
    x0, y0, x1, y1 = sc.truth["bin_footprint"]
    inside = (q[:, 0] > x0) & (q[:, 0] < x1) & (q[:, 1] > y0) & (q[:, 1] < y1)
    assert inside.sum() > 50                        # the bin top was scanned...
    assert (ws.point_surface[inside] == -1).all()   # ...but is not a walk surface
    assert ws.unreachable_dropped > 0
    # Kept on request as its own, unreachable surface at the bin's height.
    _, _, ws2 = model("l_corridor", keep_unreachable=True)
    tops = [s for s in ws2.surfaces if abs(s.centroid[2] - sc.truth["bin_height"]) < 0.01]
    assert len(tops) == 1 and not tops[0].reachable
    assert tops[0].component != ws2.surfaces[0].component
    assert x0 - 0.01 < tops[0].centroid[0] < x1 + 0.01


def test_clear_width_of_the_walk_points():
    sc, q, ws = model("l_corridor")
    w = ws.point_surface == 0
    band = w & (q[:, 0] > 1.5) & (q[:, 0] < 3.0)
    width = q[band, 1].max() - q[band, 1].min()
    assert sc.truth["clear_width"] - 0.1 < width <= sc.truth["clear_width"] + 0.01


def test_stairs_one_surface_per_tread_with_its_height_and_depth():
    sc, q, ws = model("stairs")
    fl = sc.truth["flights"][0]
    assert len(ws.surfaces) == fl["tread_count"] + 2       # treads + two landings
    assert len({s.component for s in ws.surfaces}) == 1    # linked bottom to top
    zs = sorted(s.centroid[2] for s in ws.surfaces)
    assert np.allclose(zs, [i * fl["riser"] for i in range(fl["riser_count"] + 1)], atol=0.01)
    by_z = sorted(ws.surfaces, key=lambda s: s.centroid[2])
    for s, tread in zip(by_z[1:-1], fl["treads"]):
        assert abs(s.z_max - s.z_min) < 0.015 and s.slope_deg < 1.0
        depth = s.bbox[2] - s.bbox[0]
        assert tread["depth"] - 0.1 < depth <= tread["depth"] + 0.01
        assert s.bbox[0] > tread["start"] - 0.01 and s.bbox[2] < tread["end"] + 0.01
    links = {tuple(l) for l in ws.links.tolist()}
    order = [s.index for s in by_z]
    for a, b in zip(order, order[1:]):
        assert (min(a, b), max(a, b)) in links


def test_ramps_keep_their_angle():
    sc, q, ws = model("ramps")
    assert len({s.component for s in ws.surfaces}) == 1
    for r in sc.truth["ramps"]:
        m = (ws.point_surface >= 0) & (q[:, 0] > r["x0"] + 0.2) & (q[:, 0] < r["x1"] - 0.2) & \
            (q[:, 2] < r["z1"] + 0.05)
        assert m.sum() > 500
        slope = math.degrees(math.atan(np.polyfit(q[m, 0], q[m, 2], 1)[0]))
        assert abs(slope - r["angle_deg"]) < 0.5


def test_furniture_tops_and_under_the_table_are_not_walkable():
    sc, q, ws = model("furnished_room")
    t = sc.truth
    w = ws.point_surface >= 0
    in_box = lambda b: (q[:, 0] > b[0]) & (q[:, 0] < b[2]) & (q[:, 1] > b[1]) & (q[:, 1] < b[3])
    assert not (w & in_box(t["table_top"])).any()            # top and under it
    assert (in_box(t["table_top"]) & (np.abs(q[:, 2] - 0.75) < 0.01)).sum() > 100
    assert not (w & in_box(t["cabinet"])).any()
    assert ws.headroom_dropped > 0
    assert np.nanmax(q[w, 2]) < t["platform_height"] + 0.02
    # The 15 cm platform is a step: walkable, linked to the floor.
    plat = w & in_box(t["platform"]) & (np.abs(q[:, 2] - 0.15) < 0.01)
    assert plat.sum() > 200
    k = np.bincount(ws.point_surface[plat]).argmax()
    assert ws.surfaces[k].reachable and ws.surfaces[k].component == ws.surfaces[0].component


def test_deterministic_and_bad_options():
    sc, q, ws = model("stairs")
    _, _, ws2 = model("stairs", threads=1)
    assert np.array_equal(ws.point_surface, ws2.point_surface)
    n = np.tile(np.array([[0, 0, 1]], np.float32), (len(q), 1))
    with pytest.raises(asiswalk.ParameterError, match="max_normal_angle_deg"):
        extract_walk_surfaces(q, n, max_normal_angle_deg=95)
    with pytest.raises(asiswalk.ParameterError, match="max_height_step"):
        extract_walk_surfaces(q, n, max_height_step=0.5)
    with pytest.raises(asiswalk.ParameterError, match="nonsense"):
        extract_walk_surfaces(q, n, nonsense=1)
    walls = np.tile(np.array([[1, 0, 0]], np.float32), (len(q), 1))
    empty = extract_walk_surfaces(q, walls)
    assert empty.surfaces == [] and (empty.point_surface == -1).all()
