"""Build Environment on the embedded sample scan (assets/sample_scan.ply: an L-shaped route
with a 5 degree ramp, a landing and stairs of 0.16 m risers): what the operator shows.

The model is built once per module with asiswalk.core (deterministic), and the operator's
result is compared with it; the operator itself runs in two tests only (~3 s each).
"""
import json
import os
from pathlib import Path

import numpy as np
import pytest

import bpy

import asiswalk
from asiswalk.blender import environment_display as display
from asiswalk.blender import scan_import

SAMPLE = Path(__file__).resolve().parents[3] / "assets" / "sample_scan.ply"
NAME = "sample_scan"


@pytest.fixture(scope="module")
def sample():
    cloud = asiswalk.read_scan([str(SAMPLE)])
    return cloud, asiswalk.build_environment(cloud)


def _import_sample():
    assert bpy.ops.asiswalk.import_scan(filepath=str(SAMPLE)) == {"FINISHED"}
    return bpy.data.objects[NAME]


def _vectors(mesh, n):
    co = np.empty(n * 3, dtype=np.float32)
    mesh.vertices.foreach_get("co", co)
    return co.reshape(n, 3)


def _attr(mesh, name, field, dtype, width=1):
    a = mesh.attributes[name]
    values = np.empty(len(a.data) * width, dtype=dtype)
    a.data.foreach_get(field, values)
    return values.reshape(-1, width) if width > 1 else values


def _check_display(collection, model):
    """The collection shows exactly the model: walk points by surface, graph, treads."""
    names = sorted(o.name for o in collection.objects)
    assert names == sorted([NAME + " walk surfaces", NAME + " nav graph"]
                           + ["%s flight %d treads" % (NAME, m + 1)
                              for m in range(len(model.flights))])
    walk = model.point_surface >= 0
    surf = bpy.data.objects[NAME + " walk surfaces"]
    n = int(walk.sum())
    assert len(surf.data.vertices) == n and len(surf.data.edges) == 0
    np.testing.assert_array_equal(_vectors(surf.data, n), model.points[walk])
    k = _attr(surf.data, display.SURFACE_ATTRIBUTE, "value", np.int32)
    np.testing.assert_array_equal(k, model.point_surface[walk])
    rgb = _attr(surf.data, "color", "color_srgb", np.float32, 4)[:, :3]
    palette = display.surface_colors(len(model.surfaces))
    np.testing.assert_allclose(rgb, palette[k], atol=1e-4)      # one colour per surface
    assert len(np.unique(palette, axis=0)) == len(model.surfaces)
    assert surf.modifiers[scan_import.POINTS_MODIFIER].type == "NODES"

    graph = model.nav_graph
    g = bpy.data.objects[NAME + " nav graph"].data
    assert len(g.vertices) == graph.node_count and len(g.edges) == graph.edge_count
    np.testing.assert_array_equal(_vectors(g, graph.node_count), graph.node_position)
    np.testing.assert_array_equal(_attr(g, "node_radius", "value", np.float32),
                                  graph.node_radius)
    np.testing.assert_array_equal(_attr(g, "node_kind", "value", np.int32), graph.node_kind)
    edges = np.empty(len(g.edges) * 2, dtype=np.int32)
    g.edges.foreach_get("vertices", edges)
    drawn = {tuple(sorted(e)) for e in edges.reshape(-1, 2).tolist()}
    csr = {(v, int(w)) for v in range(graph.node_count) for w in graph.neighbours(v) if v < w}
    assert drawn == csr

    for m, flight in enumerate(model.flights, start=1):
        curve = bpy.data.objects["%s flight %d treads" % (NAME, m)].data
        assert len(curve.splines) == len(flight.boundaries)
        for spline, boundary in zip(curve.splines, flight.boundaries):
            assert spline.type == "POLY" and spline.use_cyclic_u
            co = np.empty(len(spline.points) * 4, dtype=np.float32)
            spline.points.foreach_get("co", co)
            np.testing.assert_allclose(co.reshape(-1, 4)[:, :3], boundary.polygon, atol=1e-6)
            assert np.ptp(boundary.polygon[:, 2]) < 1e-4            # each tread is level
            assert boundary.polygon[0, 2] == pytest.approx(boundary.height, abs=1e-4)


def test_operator_shows_walk_surfaces_graph_and_tread_boundaries(sample):
    _, model = sample
    scan = _import_sample()
    assert bpy.ops.asiswalk.build_environment() == {"FINISHED"}
    collection = bpy.data.collections["asiswalk environment " + NAME]
    assert collection.name in bpy.context.scene.collection.children
    _check_display(collection, model)   # deterministic: the same model as the fixture's
    # Known geometry of the sample: one flight of 0.16 m risers, one 5 degree ramp.
    summary = json.loads(scan[display.SUMMARY_PROPERTY])
    (flight,) = summary["flights"]
    assert flight["step_count"] == model.flights[0].step_count >= 8
    np.testing.assert_allclose(flight["riser_heights_m"], 0.16, atol=0.01)
    (ramp,) = summary["ramps"]
    assert ramp["angle_deg"] == pytest.approx(5.0, abs=0.5)
    assert summary["counts"]["graph_components"] == 1
    # Unsaved .blend: no model folder, the model stays in memory for the route finder.
    assert display.MODEL_PATH_PROPERTY not in scan
    assert display.model_for(scan).nav_graph.node_count == model.nav_graph.node_count
    # The environment objects are not scans (they would lend their origin to new imports).
    assert all(scan_import.ORIGIN_PROPERTY not in o for o in collection.objects)


def test_saved_blend_keeps_the_summary_and_reloads_the_saved_model(sample, tmp_path):
    _, model = sample
    _import_sample()
    blend = tmp_path / "site.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(blend))
    assert bpy.ops.asiswalk.build_environment() == {"FINISHED"}
    scan = bpy.data.objects[NAME]
    assert scan[display.MODEL_PATH_PROPERTY] == "//site_sample_scan.asiswalk_env"
    folder = tmp_path / "site_sample_scan.asiswalk_env"
    assert (folder / "model.json").is_file() and (folder / "arrays.npz").is_file()
    bpy.ops.wm.save_mainfile()
    bpy.ops.wm.open_mainfile(filepath=str(blend))   # load_post empties the model cache
    assert display._MODELS == {}
    scan = bpy.data.objects[NAME]
    assert json.loads(scan[display.SUMMARY_PROPERTY])["counts"]["nodes"] == \
        model.nav_graph.node_count
    loaded = display.model_for(scan)                # read back from the folder
    np.testing.assert_array_equal(loaded.nav_graph.node_position, model.nav_graph.node_position)
    _check_display(bpy.data.collections["asiswalk environment " + NAME], model)


def test_show_environment_replaces_the_previous_display(sample):
    cloud, model = sample
    scan = scan_import.create_point_cloud_object(bpy.context.scene.collection, cloud, NAME)
    meshes = len(bpy.data.meshes)
    display.show_environment(bpy.context.scene, scan, model)
    first = len(bpy.data.meshes)
    display.show_environment(bpy.context.scene, scan, model)
    assert len(bpy.data.meshes) == first == meshes + 2
    assert [c.name for c in bpy.data.collections] == ["asiswalk environment " + NAME]
    _check_display(bpy.data.collections[0], model)


def test_moved_scan_builds_in_world_coordinates(sample):
    cloud, _ = sample
    scan = scan_import.create_point_cloud_object(bpy.context.scene.collection, cloud, NAME)
    scan.location = (10.0, -2.0, 1.0)
    bpy.context.view_layer.update()
    world = display.scan_positions(scan)
    np.testing.assert_allclose(world - cloud.positions, np.tile([10.0, -2.0, 1.0],
                                                                (len(world), 1)), atol=1e-5)


def test_too_few_points_cancels_with_the_reason_and_creates_nothing():
    cloud = asiswalk.read_scan([str(SAMPLE)])
    scan = scan_import.create_point_cloud_object(bpy.context.scene.collection, cloud, "tiny")
    bpy.context.view_layer.objects.active = scan
    scan.data.clear_geometry()
    with pytest.raises(RuntimeError, match="no points"):
        bpy.ops.asiswalk.build_environment()
    scan.data.vertices.add(5)
    scan.data.vertices.foreach_set("co", np.random.default_rng(1).random(15).astype(np.float32))
    with pytest.raises(RuntimeError) as info:
        bpy.ops.asiswalk.build_environment()
    assert "points" in str(info.value) and "Traceback" not in str(info.value)
    assert not [c for c in bpy.data.collections if c.name.startswith("asiswalk environment")]
    assert display.SUMMARY_PROPERTY not in scan


def test_operator_needs_a_scan_as_active_object():
    mesh = bpy.data.meshes.new("plain")
    obj = bpy.data.objects.new("plain", mesh)
    bpy.context.scene.collection.objects.link(obj)
    bpy.context.view_layer.objects.active = obj
    assert not bpy.ops.asiswalk.build_environment.poll()
    assert "ASISWALK_PT_environment" in dir(bpy.types)


def test_preview_render_shows_surfaces_graph_and_red_tread_boundaries(sample, tmp_path):
    _, model = sample
    png = tmp_path / "env.png"
    display.render_environment_preview(bpy.context.scene, model, str(png), resolution=(320, 180))
    image = bpy.data.images.load(str(png))
    px = np.empty(320 * 180 * 4, dtype=np.float32)
    image.pixels.foreach_get(px)
    rgb = px.reshape(180, 320, 4)[:, :, :3]
    background = np.median(rgb.reshape(-1, 3), axis=0)
    drawn = np.abs(rgb - background).sum(axis=2) > 0.15
    assert 0.05 < drawn.mean() < 0.9
    red = (rgb[:, :, 0] > 0.6) & (rgb[:, :, 1] < 0.2) & (rgb[:, :, 2] < 0.2)
    white = rgb.min(axis=2) > 0.75
    assert red.sum() > 20 and white.sum() > 20
    assert [o.name for o in bpy.data.objects] == ["asiswalk preview camera"]   # no leftovers


def test_build_job_on_a_thread_gives_the_same_model_and_can_be_cancelled(sample):
    from asiswalk.blender.operators_environment import BuildJob
    from asiswalk.core.errors import CancelledError
    cloud, model = sample
    scan = scan_import.create_point_cloud_object(bpy.context.scene.collection, cloud, NAME)
    job = BuildJob(scan).start()
    job.thread.join(120)
    assert job.done and job.error is None
    np.testing.assert_array_equal(job.model.nav_graph.node_position,
                                  model.nav_graph.node_position)
    assert job.fraction == pytest.approx(1.0, abs=0.05)
    stopped = BuildJob(scan)
    stopped.cancel()                      # Esc before the first progress report
    stopped.start().thread.join(120)
    assert isinstance(stopped.error, CancelledError) and stopped.model is None


class FakeLayout:
    """Records what a panel's draw() puts in its layout (panels do not draw in -b)."""

    def __init__(self, log=None):
        self.log = [] if log is None else log

    def column(self, **_):
        return self

    row = box = column

    def label(self, text="", **_):
        self.log.append(text)

    def operator(self, idname, **_):
        self.log.append("op:" + idname)
        return type("Props", (), {})()

    def prop(self, data, name, **_):
        self.log.append("prop:" + name)


def test_environment_panel_lists_flights_and_ramps_with_dimensions(sample):
    from asiswalk.blender.operators_environment import ASISWALK_PT_environment
    cloud, model = sample
    scan = scan_import.create_point_cloud_object(bpy.context.scene.collection, cloud, NAME)
    panel = type("P", (), {"layout": FakeLayout()})()
    ASISWALK_PT_environment.draw(panel, bpy.context)
    assert panel.layout.log == ["op:asiswalk.build_environment"]     # nothing built yet
    display.show_environment(bpy.context.scene, scan, model)
    panel.layout = FakeLayout()
    ASISWALK_PT_environment.draw(panel, bpy.context)
    log = panel.layout.log
    flight = model.flights[0]
    assert "Flight 1: %d steps, width %.2f m" % (flight.step_count, flight.width) in log
    assert any(t.startswith("Risers 0.15") or t.startswith("Risers 0.16") for t in log)
    assert "Ramp 1: %.1f\u00b0, width %.2f m" % (model.ramps[0].angle_deg,
                                                model.ramps[0].width) in log
    assert "%d walk surfaces, %d points" % (len(model.surfaces),
                                            int((model.point_surface >= 0).sum())) in log
