"""Navigation graph (method §3.3) on a simulated L corridor with a bin and a 2 cm
threshold: connected around the corner and across the threshold, bin excluded,
clear width from the node radii."""
import numpy as np
import pytest

import asiswalk
from env_scenes import scene_and_model


@pytest.fixture(scope="module")
def corridor():
    return scene_and_model("l_corridor")


def nearest(g, p):
    return int(np.argmin(np.linalg.norm(g.node_position - np.asarray(p, np.float32), axis=1)))


def test_csr_arrays_have_the_contract_shapes(corridor):
    _, model = corridor
    g = model.nav_graph
    V, E = g.node_count, g.indices.shape[0]
    assert V > 20
    assert g.node_position.shape == (V, 3) and g.node_position.dtype == np.float32
    assert g.indptr.shape == (V + 1,) and g.indptr.dtype == np.int32 and g.indptr[-1] == E
    assert g.edge_region_centroid.shape == (E, 3)
    for v in range(V):
        for w in g.neighbours(v):
            assert v in g.neighbours(w)
    src = np.repeat(np.arange(V), np.diff(g.indptr))
    np.testing.assert_allclose(g.edge_length, np.linalg.norm(
        g.node_position[g.indices] - g.node_position[src], axis=1), atol=1e-5)
    np.testing.assert_allclose(g.edge_rise, g.node_position[g.indices, 2] - g.node_position[src, 2],
                               atol=1e-6)


def test_connected_around_the_corner(corridor):
    scene, model = corridor
    g = model.nav_graph
    comp = g.components()
    assert comp[nearest(g, scene.truth["start"])] == comp[nearest(g, scene.truth["goal"])]


def test_clear_width_from_node_radius(corridor):
    scene, model = corridor
    g = model.nav_graph
    leg = scene.truth["leg_a"]
    w = scene.truth["clear_width"]
    # Nodes in the middle stretch of leg A, away from the bin, the end and the corner.
    x = g.node_position[:, 0]
    sel = ((x > 1.0) & (x < 2.5)) & (np.abs(g.node_position[:, 1] - w / 2) < 0.1)
    assert sel.any()
    assert abs(2 * np.median(g.node_radius[sel]) - w) < 0.05


def test_bin_excluded(corridor):
    scene, model = corridor
    g = model.nav_graph
    x0, y0, x1, y1 = scene.truth["bin_footprint"]
    p = g.node_position
    inside = (p[:, 0] > x0) & (p[:, 0] < x1) & (p[:, 1] > y0) & (p[:, 1] < y1)
    assert not inside.any()
    # Nodes beside the bin see it: their radius is the gap to it, not half the corridor.
    beside = (p[:, 0] > x0) & (p[:, 0] < x1)
    assert beside.any()
    gap = y0 - p[beside, 1]
    assert np.all(g.node_radius[beside] <= gap + 0.05)
    assert np.all(g.node_radius[beside] < scene.truth["clear_width"] / 2 - 0.1)
    # The obstacle points include the bin.
    o = model.obstacle_points
    assert ((o[:, 0] > x0 - 0.02) & (o[:, 0] < x1 + 0.02) & (o[:, 1] > y0 - 0.02)
            & (o[:, 1] < y1 + 0.02)).sum() > 50


def test_threshold_is_walkable_and_crossed(corridor):
    scene, model = corridor
    g = model.nav_graph
    thr = scene.truth["threshold"]
    # The 2 cm threshold is still in the walk surface as a height change ...
    q = model.points[model.point_surface >= 0]
    on = (q[:, 1] > thr["y0"] + 0.02) & (q[:, 1] < thr["y1"] - 0.02) & (q[:, 0] > thr["x0"]) \
        & (q[:, 0] < thr["x1"])
    assert on.sum() > 10
    assert abs(np.median(q[on, 2]) - thr["height"]) < 0.005
    # ... and an edge of the graph crosses it.
    src = np.repeat(np.arange(g.node_count), np.diff(g.indptr))
    ya, yb = g.node_position[src, 1], g.node_position[g.indices, 1]
    crossing = (np.minimum(ya, yb) < thr["y0"]) & (np.maximum(ya, yb) > thr["y1"]) \
        & (g.node_position[src, 0] > thr["x0"]) & (g.node_position[src, 0] < thr["x1"])
    assert crossing.any()
    # The graph joins the two sides of the threshold.
    comp = g.components()
    before = nearest(g, (0.5 * (thr["x0"] + thr["x1"]), thr["y0"] - 0.8, 0.0))
    after = nearest(g, (0.5 * (thr["x0"] + thr["x1"]), thr["y1"] + 0.8, 0.0))
    assert comp[before] == comp[after]


def test_deterministic():
    from asiswalk.core import scanner_sim, scenes
    from asiswalk.core.environment import build_environment
    scene = scenes.stairs(n_steps=3)
    opts = scanner_sim.ScanOptions(horizontal_step_deg=0.6, vertical_step_deg=0.6)
    scan = scanner_sim.simulate_scan(scene, options=opts)
    a, b = build_environment(scan), build_environment(scan)
    for name in ("node_position", "node_radius", "indptr", "indices", "edge_region_centroid"):
        np.testing.assert_array_equal(getattr(a.nav_graph, name), getattr(b.nav_graph, name))


def test_build_nav_graph_binding_on_labelled_points():
    from asiswalk.core.native import native
    rng = np.random.default_rng(1)
    floor = np.column_stack([rng.uniform(0, 4, 6000), rng.uniform(0, 1.2, 6000),
                             rng.normal(0, 0.002, 6000)]).astype(np.float32)
    labels = np.zeros(len(floor), np.int32)
    d = native.build_nav_graph(floor, labels, 1, None, {"node_spacing": 0.4})
    assert d["node_position"].shape[0] > 5
    assert d["indptr"].shape == (d["node_position"].shape[0] + 1,)
    with pytest.raises(asiswalk.ParameterError, match="NavGraphOptions.cell_size"):
        native.build_nav_graph(floor, labels, 1, None, {"cell_size": -1.0})
    with pytest.raises(asiswalk.ParameterError, match="points"):
        native.build_nav_graph(floor.astype(np.float64), labels, 1)
