"""Import Scan in real Blender: the operator, the object it makes, its errors.

Runs in the bpy wheel (5.x) and in Debian's Blender 3.4 (see conftest.py).
"""
import numpy as np
import pytest

import bpy

import asiswalk
from asiswalk.blender import menus, scan_import
from scan_files import stairs_scan, write_ply


def _positions(obj):
    n = len(obj.data.vertices)
    co = np.empty(n * 3, dtype=np.float32)
    obj.data.vertices.foreach_get("co", co)
    return co.reshape(n, 3)


def _attribute(obj, name, field, width):
    attribute = obj.data.attributes[name]
    values = np.empty(len(attribute.data) * width, dtype=np.float32)
    attribute.data.foreach_get(field, values)
    return values.reshape(-1, width) if width > 1 else values


def _scan_objects():
    return [o for o in bpy.data.objects if scan_import.ORIGIN_PROPERTY in o]


def test_import_one_ply_keeps_positions_and_attributes(tmp_path):
    positions, colors, normals, intensity = stairs_scan()
    path = write_ply(tmp_path / "stairs.ply", positions, colors, normals, intensity)
    assert bpy.ops.asiswalk.import_scan(filepath=str(path), origin="AUTO") == {"FINISHED"}

    (obj,) = _scan_objects()
    assert obj.name == "stairs" and obj.type == "MESH"
    assert bpy.context.view_layer.objects.active == obj
    mesh = obj.data
    assert len(mesh.vertices) == len(positions) and len(mesh.edges) == 0 == len(mesh.polygons)
    assert tuple(obj[scan_import.ORIGIN_PROPERTY]) == (0.0, 0.0, 0.0)   # |coords| < 1 km
    np.testing.assert_allclose(_positions(obj), positions, atol=1e-6)
    assert _positions(obj)[:, 2].max() == pytest.approx(8 * 0.17, abs=1e-6)
    np.testing.assert_allclose(_attribute(obj, "intensity", "value", 1), intensity, atol=0)
    np.testing.assert_allclose(_attribute(obj, "scan_normal", "vector", 3), normals, atol=0)
    srgb = _attribute(obj, "color", "color_srgb", 4)
    np.testing.assert_array_equal(np.rint(srgb[:, :3] * 255).astype(np.uint8), colors)
    assert mesh.attributes["color"].data_type == "FLOAT_COLOR"
    assert mesh.attributes["color"].domain == "POINT"
    assert mesh.color_attributes.active_color.name == "color"
    assert "classification" not in mesh.attributes       # a PLY without it
    assert obj[scan_import.SOURCES_PROPERTY].endswith("stairs.ply")
    assert obj[scan_import.DROPPED_PROPERTY] == 0
    assert obj.modifiers[scan_import.POINTS_MODIFIER].type == "NODES"


def test_points_modifier_makes_points_with_the_chosen_radius(tmp_path):
    positions, colors, _, _ = stairs_scan(500)
    path = write_ply(tmp_path / "s.ply", positions, colors)
    bpy.ops.asiswalk.import_scan(filepath=str(path), point_radius=0.02)
    (obj,) = _scan_objects()
    evaluated = obj.evaluated_get(bpy.context.evaluated_depsgraph_get())
    if hasattr(evaluated, "evaluated_geometry"):   # 4.3+: the geometry set is visible
        assert len(evaluated.evaluated_geometry().pointcloud.points) == 500
    group = obj.modifiers[scan_import.POINTS_MODIFIER].node_group
    to_points = next(n for n in group.nodes if n.bl_idname == "GeometryNodeMeshToPoints")
    assert to_points.inputs["Radius"].default_value == pytest.approx(0.02)


def test_georeferenced_scan_keeps_millimetres_through_the_origin(tmp_path):
    rng = np.random.default_rng(3)
    utm = np.array([512345.678, 5412345.432, 287.25]) + rng.uniform(0, 50, (2000, 3))
    path = write_ply(tmp_path / "utm.ply", utm, dtype="<f8")
    bpy.ops.asiswalk.import_scan(filepath=str(path), origin="AUTO")
    (obj,) = _scan_objects()
    origin = np.array(obj[scan_import.ORIGIN_PROPERTY], dtype=np.float64)
    assert np.all(origin[:2] != 0)                       # shifted: float32 alone loses cm
    assert np.all(np.abs(_positions(obj)) < 1000)
    back = _positions(obj).astype(np.float64) + origin  # the documented recovery
    assert np.abs(back - utm).max() < 1e-3


def test_several_files_merge_into_one_object(tmp_path):
    positions, colors, _, _ = stairs_scan(1000)
    write_ply(tmp_path / "a.ply", positions, colors)
    write_ply(tmp_path / "b.ply", positions[:400] + [0.0, 3.0, 0.0], colors[:400])
    result = bpy.ops.asiswalk.import_scan(directory=str(tmp_path), origin="AUTO",
                                          files=[{"name": "a.ply"}, {"name": "b.ply"}])
    assert result == {"FINISHED"}
    (obj,) = _scan_objects()
    co = _positions(obj)
    assert len(co) == 1400
    np.testing.assert_allclose(co[:1000], positions, atol=1e-6)
    np.testing.assert_allclose(co[1000:], positions[:400] + [0, 3, 0], atol=1e-6)
    assert obj[scan_import.SOURCES_PROPERTY].count("\n") == 1


def test_second_scan_reuses_the_scene_origin_so_scans_line_up(tmp_path):
    rng = np.random.default_rng(4)
    base = np.array([600000.0, 4100000.0, 10.0])
    first = base + rng.uniform(0, 20, (300, 3))
    second = base + [30.0, 40.0, 0.0] + rng.uniform(0, 20, (300, 3))
    write_ply(tmp_path / "one.ply", first, dtype="<f8")
    write_ply(tmp_path / "two.ply", second, dtype="<f8")
    bpy.ops.asiswalk.import_scan(filepath=str(tmp_path / "one.ply"))
    bpy.ops.asiswalk.import_scan(filepath=str(tmp_path / "two.ply"))   # default: SCENE
    one, two = sorted(_scan_objects(), key=lambda o: o.name)
    assert tuple(one[scan_import.ORIGIN_PROPERTY]) == tuple(two[scan_import.ORIGIN_PROPERTY])
    origin = np.array(one[scan_import.ORIGIN_PROPERTY])
    assert np.abs(_positions(two) + origin - second).max() < 1e-3


@pytest.mark.parametrize("content, problem", [
    (b"this is not a point cloud\n", "bad.ply"),
    (b"ply\nformat binary_little_endian 1.0\nelement vertex 100\nproperty float x\n"
     b"property float y\nproperty float z\nend_header\n" + bytes(12 * 10), "bad.ply"),
], ids=["wrong-magic", "truncated"])
def test_bad_file_cancels_with_a_report_naming_it_and_creates_nothing(tmp_path, content, problem):
    path = tmp_path / "bad.ply"
    path.write_bytes(content)
    meshes = len(bpy.data.meshes)
    # In background mode an ERROR report becomes the RuntimeError of bpy.ops.
    with pytest.raises(RuntimeError, match=problem):
        bpy.ops.asiswalk.import_scan(filepath=str(path))
    assert _scan_objects() == [] and len(bpy.data.meshes) == meshes


def test_missing_file_reports_the_path(tmp_path):
    missing = tmp_path / "nowhere.pcd"
    with pytest.raises(RuntimeError, match="nowhere.pcd"):
        bpy.ops.asiswalk.import_scan(filepath=str(missing))
    assert _scan_objects() == []


def test_error_is_one_report_line_and_import_is_one_undo_step(tmp_path):
    op_class = bpy.types.ASISWALK_OT_import_scan
    assert {"REGISTER", "UNDO"} <= set(op_class.bl_options)   # one undo step per import
    (tmp_path / "x.xyz").write_text("1 2\n")
    with pytest.raises(RuntimeError) as info:
        bpy.ops.asiswalk.import_scan(filepath=str(tmp_path / "x.xyz"))
    assert "x.xyz" in str(info.value)
    assert "Traceback" not in str(info.value) and str(info.value).count("\n") <= 1


def test_create_point_cloud_object_from_read_scan(tmp_path):
    positions, colors, normals, intensity = stairs_scan(200)
    cloud = asiswalk.read_scan([str(write_ply(tmp_path / "c.ply", positions))])
    obj = scan_import.create_point_cloud_object(bpy.context.scene.collection, cloud, "C")
    assert obj.users_collection[0] == bpy.context.scene.collection
    np.testing.assert_allclose(_positions(obj), cloud.positions, atol=0)
    assert set(a.name for a in obj.data.attributes) & {"color", "intensity", "scan_normal"} == set()


def test_menu_and_panel_are_registered():
    assert "ASISWALK_PT_scan" in dir(bpy.types)
    draw_funcs = bpy.types.TOPBAR_MT_file_import._dyn_ui_initialize()
    assert menus._menu_import in draw_funcs
    asiswalk.unregister()
    assert menus._menu_import not in bpy.types.TOPBAR_MT_file_import._dyn_ui_initialize()
    asiswalk.register()


def test_saved_blend_keeps_the_scan(tmp_path):
    positions, colors, _, _ = stairs_scan(800)
    bpy.ops.asiswalk.import_scan(filepath=str(write_ply(tmp_path / "k.ply", positions, colors)))
    blend = str(tmp_path / "k.blend")
    bpy.ops.wm.save_as_mainfile(filepath=blend)
    bpy.ops.wm.open_mainfile(filepath=blend)
    obj = bpy.data.objects["k"]
    np.testing.assert_allclose(_positions(obj), positions, atol=1e-6)
    srgb = _attribute(obj, "color", "color_srgb", 4)
    np.testing.assert_array_equal(np.rint(srgb[:, :3] * 255).astype(np.uint8), colors)
    assert tuple(obj[scan_import.ORIGIN_PROPERTY]) == (0.0, 0.0, 0.0)


def test_real_room_scan_imports(shared_data):
    path = shared_data / "scans" / "room_scan1.pcd"
    assert bpy.ops.asiswalk.import_scan(filepath=str(path)) == {"FINISHED"}
    (obj,) = _scan_objects()
    assert len(obj.data.vertices) == 112586
    co = _positions(obj)
    assert np.isfinite(co).all()
    extent = co.max(axis=0) - co.min(axis=0)
    assert 1.0 < extent.max() < 100.0   # a room, metres
