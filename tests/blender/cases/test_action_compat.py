"""BakeAction writes the same animation in Blender 3.4 (Action.fcurves) and 5.x (slots)."""
import math

import numpy as np
import pytest

import bpy

from asiswalk.blender import action_compat

FRAMES = np.arange(1, 241, dtype=np.float64)


def known_location(f):
    return np.stack([np.sin(f * 0.05), 2.0 * np.cos(f * 0.03), 0.01 * f], axis=-1)


def known_rotation(f):
    return np.stack([0.5 * np.sin(f * 0.07), 0.0 * f, 0.3 * np.cos(f * 0.02)], axis=-1)


def bone_angle(f):
    return 0.8 * np.sin(f * 0.04)


def make_empty(name="walker"):
    obj = bpy.data.objects.new(name, None)
    bpy.context.scene.collection.objects.link(obj)
    return obj


def make_armature(name="rig"):
    arm = bpy.data.armatures.new(name)
    obj = bpy.data.objects.new(name, arm)
    bpy.context.scene.collection.objects.link(obj)
    bpy.context.view_layer.objects.active = obj
    bpy.ops.object.mode_set(mode="EDIT")
    bone = arm.edit_bones.new("thigh")
    bone.head, bone.tail = (0.0, 0.0, 0.0), (0.0, 1.0, 0.0)
    bpy.ops.object.mode_set(mode="OBJECT")
    obj.pose.bones["thigh"].rotation_mode = "XYZ"
    return obj


def bake_all(obj, rig):
    bake = action_compat.BakeAction(obj)
    bake.write("location", FRAMES, known_location(FRAMES))
    bake.write("rotation_euler", FRAMES, known_rotation(FRAMES))
    rig_bake = action_compat.BakeAction(rig)
    angles = np.zeros((len(FRAMES), 3))
    angles[:, 0] = bone_angle(FRAMES)
    rig_bake.write('pose.bones["thigh"].rotation_euler', FRAMES, angles, group="thigh")
    return bake, rig_bake


def check_scrubbing(obj, rig):
    scene = bpy.context.scene
    for f in (1, 17, 100, 173, 240):
        scene.frame_set(f)
        np.testing.assert_allclose(obj.location[:], known_location(float(f)), atol=1e-5)
        np.testing.assert_allclose(obj.rotation_euler[:], known_rotation(float(f)), atol=1e-5)
        theta = bone_angle(float(f))
        tail = rig.matrix_world @ rig.pose.bones["thigh"].tail
        np.testing.assert_allclose(tail[:], (0.0, math.cos(theta), math.sin(theta)), atol=1e-5)


def test_bake_then_scrub_gives_the_known_curves():
    obj, rig = make_empty(), make_armature()
    bake, rig_bake = bake_all(obj, rig)
    assert len(bake.fcurves) == 6 and len(rig_bake.fcurves) == 3
    assert all(len(fc.keyframe_points) == len(FRAMES) for fc in bake.fcurves)
    assert bake.fcurves[0].keyframe_points[0].interpolation == "LINEAR"
    assert obj.animation_data.action == bake.action
    if action_compat.slotted_actions():
        assert obj.animation_data.action_slot == bake.slot
        assert not hasattr(bake.action, "fcurves") or bpy.app.version < (5, 0, 0)
    check_scrubbing(obj, rig)


def test_linear_keys_interpolate_between_frames():
    obj = make_empty()
    action_compat.BakeAction(obj).write("location", [1, 11], [[0, 0, 0], [1, 2, 3]])
    bpy.context.scene.frame_set(6)
    np.testing.assert_allclose(obj.location[:], (0.5, 1.0, 1.5), atol=1e-6)


def test_constant_interpolation_holds_values():
    obj = make_empty()
    bake = action_compat.BakeAction(obj)
    bake.write_curve("location", 2, [1, 11], [0.0, 4.0], interpolation="CONSTANT")
    bpy.context.scene.frame_set(10)
    assert obj.location.z == 0.0
    bpy.context.scene.frame_set(11)
    assert obj.location.z == 4.0


def test_names_are_versioned_and_the_users_action_is_kept():
    obj = make_empty()
    user_action = bpy.data.actions.new("asiswalk_walk")     # the user's, same name
    first = action_compat.BakeAction(obj)
    assert first.action.name == "asiswalk_walk.001"
    first.write("location", FRAMES, known_location(FRAMES))
    second = action_compat.BakeAction(obj)
    assert second.action.name == "asiswalk_walk.002"
    assert obj.animation_data.action == second.action
    assert first.action.use_fake_user                      # not lost when the file is saved
    assert bpy.data.actions["asiswalk_walk"] == user_action
    assert len(bpy.data.actions) == 3
    assert action_compat.unique_action_name("other") == "other"


def test_mismatched_lengths_raise():
    bake = action_compat.BakeAction(make_empty())
    with pytest.raises(ValueError, match="location"):
        bake.write_curve("location", 0, [1, 2, 3], [0.0, 1.0])


def test_saved_and_reopened_blend_scrubs_the_same(tmp_path):
    obj, rig = make_empty(), make_armature()
    bake_all(obj, rig)
    path = str(tmp_path / "baked.blend")
    bpy.ops.wm.save_as_mainfile(filepath=path)
    bpy.ops.wm.open_mainfile(filepath=path)
    obj, rig = bpy.data.objects["walker"], bpy.data.objects["rig"]
    assert obj.animation_data.action.name == "asiswalk_walk"
    assert rig.animation_data.action.name == "asiswalk_walk.001"
    check_scrubbing(obj, rig)


def test_custom_property_curve_for_contact_states():
    obj = make_empty()
    obj["contact_left"] = 0.0
    contact = (np.arange(40) // 10) % 2                       # 10 frames on, 10 off
    action_compat.BakeAction(obj).write_curve('["contact_left"]', 0, np.arange(1, 41),
                                              contact, interpolation="CONSTANT")
    for f in (1, 10, 11, 20, 21, 35):
        bpy.context.scene.frame_set(f)
        assert obj["contact_left"] == float(contact[f - 1])
