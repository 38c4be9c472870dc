"""Routes (method §4.2) on navigation graphs with known geometry: Eq. 1 path choice,
A* against the DFS, constraints, unreachable goals, and the trajectory S^O."""
import numpy as np
import pytest

import asiswalk
from asiswalk.core.native import native
from asiswalk.core.route import graph_arrays, route_paths, walking_trajectory

from route_graphs import STAIR, RAMP, GraphBuilder, l_corridor, wall


def band_clearance(positions, surface, obstacles, lo=0.25, hi=2.0, under=None):
    """Min plan distance from each sample to obstacle points in its body band. ``under``:
    optional (M,) walk-surface z under each obstacle point; a point then also has to stand
    ``lo`` above it (the treads and risers of a flight are not obstacles)."""
    if under is not None:
        obstacles = obstacles[obstacles[:, 2] - under >= lo]
    best = np.inf
    for p, z in zip(positions, surface):
        sel = obstacles[(obstacles[:, 2] - z >= lo) & (obstacles[:, 2] - z <= hi)]
        if len(sel):
            best = min(best, float(np.min(np.hypot(sel[:, 0] - p[0], sel[:, 1] - p[1]))))
    return best


def bending(points):
    """Sum over samples of turning angle^2 / local step: a discrete integral of curvature^2."""
    d = np.diff(points[:, :2].astype(np.float64), axis=0)
    lengths = np.hypot(d[:, 0], d[:, 1])
    keep = lengths > 1e-9
    d, lengths = d[keep], lengths[keep]
    turn = np.arctan2(d[:-1, 0] * d[1:, 1] - d[:-1, 1] * d[1:, 0], np.sum(d[:-1] * d[1:], axis=1))
    return float(np.sum(turn ** 2 / (0.5 * (lengths[:-1] + lengths[1:]))))


def resample(points, h):
    seg = np.linalg.norm(np.diff(points, axis=0), axis=1)
    s = np.concatenate([[0], np.cumsum(seg)])
    t = np.arange(0, s[-1], h)
    return np.stack([np.interp(t, s, points[:, k]) for k in range(3)], axis=1)


def two_routes():
    """A (0,0) to B (10,0): straight narrow (r 0.4 m: 0.8 m wide) or via (5,4) wide (r 1.6)."""
    b = GraphBuilder()
    a, e, top = b.node(0, 0, 0, 1.6), b.node(10, 0, 0, 1.6), b.node(5, 4, 0, 1.6)
    narrow = b.chain(a, e, 0.5, 0.4)
    b.chain(a, top, 0.5, 1.6)
    b.chain(top, e, 0.5, 1.6)
    return b.build(), narrow, top


def stairs_and_ramp():
    """Floor A (z 0) to floor B (z 1.02): 6 risers of 0.17 m straight ahead, or a 4.76 deg
    ramp round the side (12.24 m run)."""
    b = GraphBuilder()
    a, e = b.node(0, 0, 0, 0.8), b.node(4.0, 0, 1.02, 0.8)
    prev, treads = a, []
    for k in range(1, 7):
        v = b.node(0.5 * k, 0, 0.17 * k, 0.6, STAIR, 0.0)
        b.edge(prev, v)
        treads.append(v)
        prev = v
    b.edge(prev, e)
    r0 = b.node(0, 4, 0, 0.8)
    r1 = b.node(12.24, 4, 1.02, 0.8, RAMP, 4.76)
    b.chain(a, r0, 0.5, 0.8)
    ramp = b.chain(r0, r1, 0.5, 0.8, RAMP, 4.76)
    b.chain(r1, e, 0.5, 0.8)
    return b.build(), treads, ramp


def test_corridor_with_corner_and_bin_keeps_clearance_and_is_smooth():
    g, obs, a, e, corner = l_corridor()
    r = asiswalk.find_route(g, (0.05, 0.1, 0.0), (8.0, 5.95, 0.2), obstacle_points=obs)
    assert r.start_node == a and r.goal_node == e
    assert r.path[0] == a and r.path[-1] == e and corner in r.path
    assert r.path_count == 1 and not r.bound_hit and r.bound is None
    assert r.path_length_m == pytest.approx(14.0, abs=1e-4)
    assert r.cost[0] == pytest.approx(1.0) and 0.0 < r.cost[1] < 1.0
    n = r.positions.shape[0]
    assert r.positions.dtype == np.float32 and r.positions.shape == (n, 3) and n > 100
    np.testing.assert_allclose(r.positions[:, 2], 0.9, atol=1e-6)   # h_p over a flat floor
    np.testing.assert_allclose(r.positions[0], [0, 0, 0.9], atol=1e-6)
    np.testing.assert_allclose(r.positions[-1], [8, 6, 0.9], atol=1e-5)
    steps = np.linalg.norm(np.diff(r.positions, axis=0), axis=1)
    np.testing.assert_allclose(steps[:-1], 0.1, rtol=0.05)
    # Half width + margin = 0.35 m from every wall and bin point in the body band.
    clear = band_clearance(r.positions, r.surface_height, obs)
    assert clear >= 0.35 - 2e-3
    assert r.tight_samples == 0
    assert r.min_clearance_m == pytest.approx(clear, abs=1e-3)
    # Smoother than the raw S^O through node centres and centroids, and shorter.
    raw = r.initial_points
    assert raw.shape == (2 * len(r.path) - 1, 3)
    assert bending(r.positions) < 0.5 * bending(resample(raw, 0.1))
    assert r.length_m < 14.0
    np.testing.assert_allclose(np.linalg.norm(r.headings[:, :2], axis=1), 1.0, atol=1e-5)
    assert abs(r.heading_deg[0]) < 15 and abs(r.heading_deg[-1] - 90) < 15
    # Deterministic.
    again = asiswalk.find_route(g, (0.05, 0.1, 0.0), (8.0, 5.95, 0.2), obstacle_points=obs)
    np.testing.assert_array_equal(again.positions, r.positions)


def test_bin_pushes_the_trajectory_away():
    g, obs, *_ = l_corridor()
    with_bin = asiswalk.find_route(g, (0, 0, 0), (8, 6, 0), obstacle_points=obs)
    # The bin's inner face is at y = -0.4: samples beside it stay at y >= -0.05.
    beside = (with_bin.positions[:, 0] > 4.0) & (with_bin.positions[:, 0] < 4.4)
    assert beside.any()
    assert np.all(with_bin.positions[beside, 1] >= -0.05 - 1e-3)


def test_beta_flips_the_choice_between_narrow_short_and_wide_long():
    g, narrow, top = two_routes()
    short = asiswalk.find_route(g, (0, 0, 0), (10, 0, 0), {"beta": (1, 0), "with_trajectory": False})
    assert narrow[5] in short.path
    assert short.path_count == 2 and len(short.alternatives) == 1
    assert short.path_length_m == pytest.approx(10.0, abs=1e-4)
    long_len = 2 * np.sqrt(41.0)
    # Shared normaliser L_ref = the longest path compared.
    assert short.cost[0] == pytest.approx(10 / long_len, rel=1e-4)
    assert short.alternatives[0].cost[0] == pytest.approx(1.0, rel=1e-6)
    assert short.alternatives[0].cost[1] == pytest.approx(0.0, abs=1e-6)
    # n(0.4) = (1.5 - 0.4) / 1.2 on the narrow route's inner nodes.
    assert short.narrow_length_m == pytest.approx(9.5 * 1.1 / 1.2, rel=1e-3)
    # What a viewer draws: the node centres of each ranked path.
    pts = short.paths[1].points(g)
    assert pts.shape == (len(short.alternatives[0].nodes), 3)
    np.testing.assert_allclose(pts[len(pts) // 2], [5, 4, 0], atol=0.5)
    wide = asiswalk.find_route(g, (0, 0, 0), (10, 0, 0), {"beta": (0.3, 1.0), "with_trajectory": False})
    assert top in wide.path and narrow[5] not in wide.path
    # The same choice by A* (no enumeration).
    astar = asiswalk.find_route(g, (0, 0, 0), (10, 0, 0),
                                {"beta": (0.3, 1.0), "method": "astar", "with_trajectory": False})
    np.testing.assert_array_equal(astar.path, wide.path)
    assert astar.method == "astar"
    # A wheelchair's 0.90 m clear width rules the narrow route out whatever beta says.
    w = asiswalk.find_route(g, (0, 0, 0), (10, 0, 0), {"min_clear_width_m": 0.9, "with_trajectory": False})
    assert top in w.path and w.path_count == 1


def test_stairs_versus_ramp_by_preference_and_step_free():
    g, treads, ramp = stairs_and_ramp()
    start, goal = (0, 0, 0), (4.0, 0, 1.02)
    plain = asiswalk.find_route(g, start, goal, {"with_trajectory": False})
    assert treads[2] in plain.path            # shortest: the stairs
    free = asiswalk.find_route(g, start, goal, {"step_free": True})
    assert treads[2] not in free.path and ramp[5] in free.path
    assert free.surface_height[0] == pytest.approx(0.0, abs=1e-6)
    assert free.surface_height[-1] == pytest.approx(1.02, abs=1e-5)
    assert np.all(np.diff(free.surface_height) >= -1e-3)  # up the ramp, never down
    low = asiswalk.find_route(g, start, goal, {"max_step_height_m": 0.15, "with_trajectory": False})
    assert ramp[5] in low.path
    flat = asiswalk.find_route(g, start, goal, {"max_slope_deg": 4.0, "with_trajectory": False})
    assert treads[2] in flat.path
    with pytest.raises(asiswalk.RouteError) as info:
        asiswalk.find_route(g, start, goal, {"max_slope_deg": 4.0, "step_free": True})
    assert info.value.reason == "disconnected" and info.value.separated_by_constraints


def test_unreachable_goal_names_both_components():
    b = GraphBuilder()
    for y in range(3):
        for x in range(3):
            b.node(x, y, 0, 1.0)
    for y in range(3):
        for x in range(3):
            if x < 2:
                b.edge(3 * y + x, 3 * y + x + 1)
            if y < 2:
                b.edge(3 * y + x, 3 * y + x + 3)
    c = [b.node(10 + dx, dy, 0, 1.0) for dx, dy in ((0, 0), (1, 0), (0, 1), (1, 1))]
    b.edge(c[0], c[1]); b.edge(c[0], c[2]); b.edge(c[1], c[3]); b.edge(c[2], c[3])
    g = b.build()
    with pytest.raises(asiswalk.RouteError) as info:
        asiswalk.find_route(g, (0, 0, 0), (11, 1, 0))
    e = info.value
    assert e.reason == "disconnected" and not e.separated_by_constraints
    assert e.start_component["node_count"] == 9 and e.goal_component["node_count"] == 4
    assert e.goal_component["bbox_min"][0] == pytest.approx(10.0)
    assert e.goal_component["centroid"] == pytest.approx((10.5, 0.5, 0.0))
    assert "9 nodes" in str(e) and "4 nodes" in str(e)
    assert isinstance(e, asiswalk.AsiswalkError)


def test_start_inside_a_wall_or_far_from_the_walk_surface():
    g, obs, *_ = l_corridor()
    goal = (8, 6, 0)
    with pytest.raises(asiswalk.RouteError) as info:   # 0.15 m into the wall y = 0.8
        asiswalk.find_route(g, (3.0, 0.95, 0.0), goal, obstacle_points=obs)
    assert info.value.reason == "start_in_obstacle"
    with pytest.raises(asiswalk.RouteError) as info:   # 2.2 m beyond the corridor
        asiswalk.find_route(g, (3.0, 3.0, 0.0), goal, obstacle_points=obs)
    assert info.value.reason == "start_off_surface" and "not on a walk surface" in str(info.value)
    with pytest.raises(asiswalk.RouteError) as info:
        asiswalk.find_route(g, goal, (3.0, 0.0, -1.5), obstacle_points=obs)
    assert info.value.reason == "goal_off_surface"
    # Inside the corridor near the wall it snaps.
    r = asiswalk.find_route(g, (3.0, 0.6, 0.0), goal, obstacle_points=obs)
    assert r.start_distance_m == pytest.approx(np.hypot(0.6, 0.0), abs=0.16)


def test_native_route_error_is_translated():
    g, obs, *_ = l_corridor()
    with pytest.raises(asiswalk.RouteError) as info:
        native.find_route(graph_arrays(g), obs, np.array([3, 3, 0], np.float32),
                          np.array([8, 6, 0], np.float32), {}, True)
    assert info.value.reason == "start_off_surface"


def random_graph(rng, n):
    pos = np.column_stack([rng.uniform(0, 10, n), rng.uniform(0, 10, n), rng.uniform(0, 1, n)])
    b = GraphBuilder()
    for p in pos:
        b.node(*p, rng.uniform(0.2, 2.0))
    added = set()
    for i in range(n):
        d = np.hypot(pos[:, 0] - pos[i, 0], pos[:, 1] - pos[i, 1])
        for j in np.argsort(d)[1:4]:
            key = (min(i, int(j)), max(i, int(j)))
            if key not in added:
                added.add(key)
                b.edge(*key)
    return b.build()


def test_astar_and_yen_agree_with_the_dfs_where_it_completes():
    rng = np.random.default_rng(2016)
    compared = 0
    for trial in range(25):
        g = random_graph(rng, 14 + trial % 8)
        beta = tuple(rng.uniform(0, 1, 2))
        opts = {"beta": beta, "k_alternatives": 4, "max_step_height_m": 100.0,
                "time_limit_s": 10.0}
        dfs, info = route_paths(g, 0, len(g["node_radius"]) - 1, opts)
        if info["bound_hit"] or not dfs:
            continue
        astar, _ = route_paths(g, 0, len(g["node_radius"]) - 1, dict(opts, method="astar"))
        assert len(astar) == len(dfs)
        np.testing.assert_array_equal(astar[0].nodes, dfs[0].nodes)
        for p, q in zip(astar, dfs):
            assert p.weighted_cost == pytest.approx(q.weighted_cost, rel=1e-9)
        # Eq. 1 directly over the enumerated V^W picks the same path.
        c = np.array([p.cost for p in dfs], np.float64)
        assert int(np.argmin(c @ np.array(beta))) == 0 or \
            np.isclose(np.min(c @ np.array(beta)), c[0] @ np.array(beta), rtol=1e-5)
        compared += 1
    assert compared >= 18


def grid(n):
    b = GraphBuilder()
    for y in range(n):
        for x in range(n):
            b.node(x, y, 0, 1.0)
    for y in range(n):
        for x in range(n):
            if x < n - 1:
                b.edge(n * y + x, n * y + x + 1)
            if y < n - 1:
                b.edge(n * y + x, n * y + x + n)
    return b.build()


def test_dfs_bound_is_reported_and_auto_falls_back_to_astar():
    g = grid(6)
    paths, info = route_paths(g, 0, 35, {"max_paths": 40})
    assert info["path_count"] == 40 and info["bound_hit"] and info["count_bound_hit"]
    r = asiswalk.find_route(g, (0, 0, 0), (5, 5, 0), {"max_paths": 40, "k_alternatives": 2,
                                                      "with_trajectory": False})
    assert r.bound_hit and r.method == "astar" and r.path_count == 40 and r.bound == "max_paths"
    assert r.path_length_m == pytest.approx(10.0) and len(r.alternatives) == 2
    # 4x4 corner to corner has 184 simple paths (OEIS A007764).
    paths, info = route_paths(grid(4), 0, 15, {})
    assert info["path_count"] == 184 and not info["bound_hit"]


def test_walking_trajectory_function_and_obstacle_free_corridor():
    g, obs, a, e, corner = l_corridor(bin_box=False)
    path = asiswalk.find_route(g, (0, 0, 0), (8, 6, 0), {"with_trajectory": False}).path
    t = walking_trajectory(g, path, None, {"spacing_m": 0.2, "pelvis_height_m": 1.0})
    assert t["positions"].shape[1] == 3
    np.testing.assert_allclose(t["positions"][:, 2], 1.0, atol=1e-6)
    # Within r - c = 0.8 - 0.35 of a leg's medial line, or in the rounded inner corner at
    # least c = 0.35 from the wall corner (7.2, 0.8).
    p = t["positions"].astype(np.float64)
    in_leg = (np.abs(p[:, 1]) <= 0.451) | (np.abs(p[:, 0] - 8.0) <= 0.451)
    in_corner = (p[:, 0] >= 7.2) & (p[:, 1] <= 0.8) & (np.hypot(p[:, 0] - 7.2, p[:, 1] - 0.8) >= 0.349)
    assert np.all(in_leg | in_corner)
    assert np.max(np.minimum(np.abs(p[:, 1]), np.abs(p[:, 0] - 8.0))) > 0.3  # the corner is cut


def test_bad_options_and_arrays_are_parameter_errors():
    g, obs, *_ = l_corridor()
    with pytest.raises(asiswalk.ParameterError):
        asiswalk.find_route(g, (0, 0, 0), (8, 6, 0), {"betta": (1, 0)})
    with pytest.raises(asiswalk.ParameterError) as info:
        asiswalk.find_route(g, (0, 0, 0), (8, 6, 0), {"beta": (1.5, 0)})
    assert info.value.parameter == "beta"
    with pytest.raises(asiswalk.ParameterError):
        asiswalk.find_route(g, (0, 0, 0), (8, 6, 0), {"spacing_m": 0.0})
    with pytest.raises(asiswalk.ParameterError):
        asiswalk.find_route(g, (0, 0), (8, 6, 0))
    with pytest.raises(asiswalk.ParameterError):
        asiswalk.find_route(g, (0, 0, 0), (8, 6, 0), {"method": "bfs"})
    broken = dict(g)
    broken["indices"] = broken["indices"].copy()
    broken["indices"][0] = 10 ** 6
    with pytest.raises(asiswalk.ParameterError) as info:
        asiswalk.find_route(broken, (0, 0, 0), (8, 6, 0))
    assert info.value.parameter == "nav_graph.indices"
    missing = {k: v for k, v in g.items() if k != "edge_rise"}
    with pytest.raises(asiswalk.ParameterError):
        asiswalk.find_route(missing, (0, 0, 0), (8, 6, 0))
    with pytest.raises(asiswalk.ParameterError):
        asiswalk.find_route(g, (0, 0, 0), (8, 6, 0), obstacle_points=np.zeros((4, 2)))


def test_a_room_corner_is_on_the_walk_surface_though_far_from_the_medial_nodes():
    # A 6 x 5 m room whose medial graph is one chain along y = 2.5; its floor is sampled
    # every 0.1 m. The corner (0.2, 0.2) is 2.3 m from the chain but on the floor.
    b = GraphBuilder()
    a, e = b.node(1.0, 2.5, 0, 2.4), b.node(5.0, 2.5, 0, 2.4)
    b.chain(a, e, 0.3, 2.4)
    g = b.build()
    xs, ys = np.meshgrid(np.arange(0, 6.0001, 0.1), np.arange(0, 5.0001, 0.1))
    floor = np.column_stack([xs.ravel(), ys.ravel(), np.zeros(xs.size)]).astype(np.float32)
    r = asiswalk.find_route(g, (0.2, 0.2, 0.0), (5.0, 2.5, 0.0), {"with_trajectory": False},
                            walk_surface_points=floor)
    assert r.start_node == a and r.start_distance_m == pytest.approx(np.hypot(0.8, 2.3), abs=1e-4)
    with pytest.raises(asiswalk.RouteError) as info:   # measured to the nodes: too far
        asiswalk.find_route(g, (0.2, 0.2, 0.0), (5.0, 2.5, 0.0))
    assert info.value.reason == "start_off_surface"
    with pytest.raises(asiswalk.RouteError) as info:   # 1.5 m beyond the floor's edge
        asiswalk.find_route(g, (-1.5, 2.5, 0.0), (5.0, 2.5, 0.0), walk_surface_points=floor)
    assert info.value.reason == "start_off_surface" and "walk-surface point is 1.50 m" in str(info.value)
    with pytest.raises(asiswalk.RouteError) as info:   # on the floor, but no node within 1 m
        asiswalk.find_route(g, (0.2, 0.2, 0.0), (5.0, 2.5, 0.0), {"node_reach_m": 1.0},
                            walk_surface_points=floor)
    assert "no usable graph node" in str(info.value)
