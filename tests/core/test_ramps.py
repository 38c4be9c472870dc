"""Ramps on simulated scans: 3 and 6 degree ramps between landings."""
import numpy as np
import pytest

from env_scenes import scene_and_model


def test_ramp_angles_within_half_a_degree_and_dimensions():
    scene, model = scene_and_model("ramps")
    truth = scene.truth["ramps"]
    assert len(model.ramps) == len(truth)
    for r, t in zip(sorted(model.ramps, key=lambda r: r.foot[0]), truth):
        assert abs(r.angle_deg - t["angle_deg"]) < 0.5
        assert abs(r.width - t["width"]) < 0.05
        assert abs(r.rise - t["rise"]) < 0.02
        assert abs(r.run - t["run"]) < 0.15
        assert abs(r.length - t["length"]) < 0.15
        np.testing.assert_allclose(r.direction, t["direction"], atol=0.01)
        assert abs(r.foot[0] - t["x0"]) < 0.15 and abs(r.head[0] - t["x1"]) < 0.15
        assert abs(r.foot[2] - t["z0"]) < 0.02 and abs(r.head[2] - t["z1"]) < 0.02
        assert r.lower_landing >= 0 and r.upper_landing >= 0
        assert r.points.dtype == np.int32 and r.points.size > 100


def test_ramp_nodes_carry_slope_and_the_route_is_connected():
    scene, model = scene_and_model("ramps")
    g = model.nav_graph
    ramp_nodes = g.node_kind == 1
    assert ramp_nodes.sum() >= 4
    for r, t in zip(sorted(model.ramps, key=lambda r: r.foot[0]), scene.truth["ramps"]):
        mid = (g.node_position[:, 0] > t["x0"] + 0.5) & (g.node_position[:, 0] < t["x1"] - 0.5)
        assert mid.any()
        np.testing.assert_allclose(g.node_slope_deg[mid], t["angle_deg"], atol=0.5)
        assert np.all(g.node_kind[mid] == 1)
    comp = g.components()
    a = np.argmin(np.linalg.norm(g.node_position - np.array(scene.truth["start"]), axis=1))
    b = np.argmin(np.linalg.norm(g.node_position - np.array(scene.truth["goal"]), axis=1))
    assert comp[a] == comp[b]


def test_no_ramp_on_level_floors():
    _, model = scene_and_model("l_corridor")
    assert model.ramps == []


def test_detect_ramps_binding_rejects_absurd_options():
    from asiswalk.core.native import native
    import asiswalk
    pts = np.zeros((4, 3), np.float32)
    with pytest.raises(asiswalk.ParameterError, match="RampOptions.cell_size"):
        native.detect_ramps(pts, np.zeros(4, np.int32), 1, {"cell_size": 0.0})
