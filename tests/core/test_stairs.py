"""Stair flights and tread boundaries (method §3.4) on simulated scans of known stairs."""
import numpy as np
import pytest

from env_scenes import stairs


@pytest.mark.parametrize("n_steps,riser,tread", [(10, 0.17, 0.28), (7, 0.15, 0.30)])
def test_every_step_found_risers_and_treads_within_1cm(n_steps, riser, tread):
    scene, model = stairs(n_steps, riser, tread)
    truth = scene.truth["flights"][0]
    assert len(model.flights) == 1
    f = model.flights[0]
    assert f.step_count == truth["riser_count"]
    assert len(f.tread_surfaces) == truth["tread_count"]
    assert f.lower_landing >= 0 and f.upper_landing >= 0
    np.testing.assert_allclose(f.riser_heights, truth["risers"], atol=0.01)
    np.testing.assert_allclose(f.tread_depths, truth["tread_depths"], atol=0.01)
    assert abs(f.width - truth["width"]) < 0.05
    np.testing.assert_allclose(f.direction, truth["direction"], atol=0.01)
    assert abs(f.rise - (truth["top_z"] - truth["bottom_z"])) < 0.02
    # Nosing lines: each tread's front edge at its start, across the full width.
    assert f.nosings.shape == (truth["tread_count"] + 1, 2, 3)
    for n, t in enumerate(truth["treads"]):
        edge = f.nosings[n]
        assert np.all(np.abs(edge[:, 0] - t["start"]) < 0.01)
        assert np.all(np.abs(edge[:, 2] - t["z"]) < 0.01)
        assert abs(abs(edge[1, 1] - edge[0, 1]) - truth["width"]) < 0.05


def test_tread_boundaries_enclose_each_tread():
    scene, model = stairs()
    truth = scene.truth["flights"][0]
    f = model.flights[0]
    for b, t in zip(f.boundaries, truth["treads"]):
        assert b.polygon.dtype == np.float32 and b.polygon.shape[1] == 3
        assert b.added > 0
        x = b.polygon[:, 0]
        # Within a couple of cm of the true tread (side walls' feet may run a little past).
        assert t["start"] - 0.06 < x.min() < t["start"] + 0.02
        assert t["end"] - 0.02 < x.max() < t["end"] + 0.06
        np.testing.assert_allclose(b.polygon[:, 2], t["z"], atol=0.01)
        # Counter-clockwise in plan (positive signed area).
        xy = b.polygon[:, :2].astype(float)
        area = 0.5 * np.sum(xy[:, 0] * np.roll(xy[:, 1], -1) - np.roll(xy[:, 0], -1) * xy[:, 1])
        assert area > 0.8 * t["depth"] * truth["width"]


def test_stair_nodes_are_treads_and_connect_bottom_to_top():
    scene, model = stairs()
    g = model.nav_graph
    comp = g.components()
    start, goal = np.array(scene.truth["start"]), np.array(scene.truth["goal"])
    a = np.argmin(np.linalg.norm(g.node_position - start, axis=1))
    b = np.argmin(np.linalg.norm(g.node_position - goal, axis=1))
    assert comp[a] == comp[b]
    treads = set(int(s) for s in model.flights[0].tread_surfaces)
    on_treads = np.isin(g.node_surface, list(treads))
    assert on_treads.sum() >= len(treads)
    assert np.all(g.node_kind[on_treads] == 2)
    assert np.all(np.abs(g.edge_rise) <= g.node_step_height[0] + 1e-6)


def test_detect_stair_flights_binding_checks_its_inputs():
    from asiswalk.core.native import native
    import asiswalk
    pts = np.zeros((4, 3), np.float32)
    with pytest.raises(asiswalk.ParameterError, match="point_surface"):
        native.detect_stair_flights(pts, np.zeros(3, np.int32), 1)
    with pytest.raises(asiswalk.ParameterError, match="StairFlightOptions.min_riser"):
        native.detect_stair_flights(pts, np.zeros(4, np.int32), 1, {"min_riser": -1.0})
    with pytest.raises(asiswalk.ParameterError, match="stairs.no_such"):
        native.detect_stair_flights(pts, np.zeros(4, np.int32), 1, {"no_such": 1})
    flights, is_tread = native.detect_stair_flights(pts, np.full(4, -1, np.int32), 0)
    assert flights == [] and is_tread.shape == (0,)
