"""Find Route in the sidebar on the embedded sample scan (an L-shaped route: flat stretch,
5 degree ramp, landing, stairs up to the goal). The model is built once per module with
asiswalk.core and handed to the Blender side as Build Environment leaves it."""
from pathlib import Path

import numpy as np
import pytest

import bpy

import asiswalk
from asiswalk.blender import environment_display as display
from asiswalk.blender import operators_route, scan_import
from asiswalk.core import scenes

SAMPLE = Path(__file__).resolve().parents[3] / "assets" / "sample_scan.ply"
TRUTH = scenes.sample_building().truth


@pytest.fixture(scope="module")
def sample():
    cloud = asiswalk.read_scan([str(SAMPLE)])
    return cloud, asiswalk.build_environment(cloud)


@pytest.fixture
def scan(sample):
    """The scan with its environment, as after Build Environment on an unsaved .blend."""
    cloud, model = sample
    obj = scan_import.create_point_cloud_object(bpy.context.scene.collection, cloud,
                                                "sample_scan")
    display.remember_model(obj, model)
    display.show_environment(bpy.context.scene, obj, model)
    return obj


def _points(curve_object):
    (spline,) = curve_object.data.splines
    co = np.empty(len(spline.points) * 4, dtype=np.float32)
    spline.points.foreach_get("co", co)
    return co.reshape(-1, 4)[:, :3]


def _add_points(start, goal):
    scene = bpy.context.scene
    scene.cursor.location = start
    assert bpy.ops.asiswalk.add_route_point(which="START") == {"FINISHED"}
    scene.cursor.location = goal
    assert bpy.ops.asiswalk.add_route_point(which="GOAL") == {"FINISHED"}
    return scene.asiswalk_route


def _route_objects():
    collection = bpy.data.collections.get("asiswalk route sample_scan")
    return {} if collection is None else {o.name: o for o in collection.objects}


def test_add_start_and_goal_makes_empties_at_the_cursor():
    settings = _add_points((1.0, 2.0, 0.0), (3.0, 4.0, 0.5))
    assert settings.start.name == "asiswalk start" and settings.start.type == "EMPTY"
    assert tuple(settings.start.location) == (1.0, 2.0, 0.0)
    assert tuple(settings.goal.location) == (3.0, 4.0, 0.5)
    assert bpy.context.view_layer.objects.active == settings.goal


def test_find_route_draws_the_chosen_path_alternatives_and_trajectory(sample, scan):
    _, model = sample
    settings = _add_points(TRUTH["start"], (0.0, 0.0, 0.0))
    settings.goal.location = TRUTH["goal"]          # the user drags the goal empty
    settings.k_alternatives = 2
    assert bpy.ops.asiswalk.find_route() == {"FINISHED"}
    expected = asiswalk.find_route(model, settings.start.location, TRUTH["goal"],
                                   {"k_alternatives": 2})
    objs = _route_objects()
    chosen = objs["route path (cost %.2f)" % expected.weighted_cost]
    np.testing.assert_array_equal(_points(chosen), model.nav_graph.node_position[expected.path])
    assert chosen["asiswalk_weighted_cost"] == pytest.approx(expected.weighted_cost)
    assert chosen["asiswalk_length_m"] == pytest.approx(expected.path_length_m)
    alts = sorted((o for o in objs.values() if o.get("asiswalk_rank", 0) > 0),
                  key=lambda o: o["asiswalk_rank"])
    assert len(alts) == 2 == len(expected.alternatives)
    costs = [chosen["asiswalk_weighted_cost"]] + [o["asiswalk_weighted_cost"] for o in alts]
    assert costs == sorted(costs)                   # ranked: the choice is the cheapest
    for obj, alt in zip(alts, expected.alternatives):
        np.testing.assert_array_equal(_points(obj), alt.points(model))
    traj = _points(objs["route trajectory"])
    np.testing.assert_array_equal(traj, expected.positions)
    # S^O at pelvis height above the start and above the top of the stairs at the goal
    np.testing.assert_allclose(traj[0, :2], TRUTH["start"][:2], atol=0.4)
    np.testing.assert_allclose(traj[-1, :2], TRUTH["goal"][:2], atol=0.4)
    assert traj[-1, 2] - traj[0, 2] == pytest.approx(TRUTH["goal"][2], abs=0.1)
    assert chosen.data.bevel_depth > 0                 # renders


def test_step_free_goal_up_the_stairs_is_reported_and_draws_nothing(scan):
    settings = _add_points(TRUTH["start"], TRUTH["goal"])
    settings.step_free = True
    with pytest.raises(RuntimeError, match="not connected"):
        bpy.ops.asiswalk.find_route()
    assert _route_objects() == {}


def test_start_far_from_the_walk_surface_is_reported(scan):
    _add_points((50.0, 50.0, 0.0), TRUTH["goal"])
    with pytest.raises(RuntimeError, match="start .* not on a walk surface"):
        bpy.ops.asiswalk.find_route()


def test_rerun_replaces_the_route_and_options_change_it(scan):
    settings = _add_points(TRUTH["start"], TRUTH["goal"])
    settings.k_alternatives = 0
    bpy.ops.asiswalk.find_route()
    assert len(_route_objects()) == 2                 # path + trajectory
    settings.k_alternatives = 3
    bpy.ops.asiswalk.find_route()
    assert len(_route_objects()) == 5
    assert len([c for c in bpy.data.collections if c.name.startswith("asiswalk route")]) == 1


def test_without_environment_or_points_it_cancels_with_a_reason(sample):
    with pytest.raises(RuntimeError, match="Build Environment"):
        bpy.ops.asiswalk.find_route()
    cloud, model = sample
    obj = scan_import.create_point_cloud_object(bpy.context.scene.collection, cloud, "s")
    display.show_environment(bpy.context.scene, obj, model)
    with pytest.raises(RuntimeError, match="start and a goal"):
        bpy.ops.asiswalk.find_route()
    display.forget_models()    # built in another session and never saved
    _add_points(TRUTH["start"], TRUTH["goal"])
    with pytest.raises(RuntimeError, match="not in memory"):
        bpy.ops.asiswalk.find_route()


def test_route_after_reopening_uses_the_saved_model(sample, scan, tmp_path):
    _, model = sample
    blend = tmp_path / "r.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(blend))
    path = display.default_model_path(scan)
    model.save(bpy.path.abspath(path))
    display.remember_model(scan, model, path)
    _add_points(TRUTH["start"], TRUTH["goal"])
    bpy.ops.wm.save_mainfile()
    bpy.ops.wm.open_mainfile(filepath=str(blend))
    assert display._MODELS == {}
    assert bpy.context.scene.asiswalk_route.goal.name == "asiswalk goal"
    assert bpy.ops.asiswalk.find_route() == {"FINISHED"}
    assert "route trajectory" in _route_objects()


def test_route_panel_and_settings_are_registered():
    assert "ASISWALK_PT_route" in dir(bpy.types)
    opts = bpy.context.scene.asiswalk_route.route_options()
    assert opts.beta == (1.0, 0.0) and not opts.step_free and opts.k_alternatives == 3
    assert operators_route.route_scan(bpy.context.scene) is None


def test_route_panel_draws_options_and_the_found_paths(scan):
    from test_environment_ui import FakeLayout
    settings = _add_points(TRUTH["start"], TRUTH["goal"])
    settings.k_alternatives = 1
    panel = type("P", (), {"layout": FakeLayout()})()
    operators_route.ASISWALK_PT_route.draw(panel, bpy.context)
    log = panel.layout.log
    for prop in ("scan", "start", "goal", "beta1", "beta2", "step_free", "max_slope_deg",
                 "min_clear_width_m", "k_alternatives"):
        assert "prop:" + prop in log
    assert "op:asiswalk.find_route" in log and not any(t.startswith("route") for t in log)
    bpy.ops.asiswalk.find_route()
    panel.layout = FakeLayout()
    operators_route.ASISWALK_PT_route.draw(panel, bpy.context)
    paths = [t for t in panel.layout.log if t.startswith("route")]
    assert len(paths) == 2 and paths[0].startswith("route path (cost")
