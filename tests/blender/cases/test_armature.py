"""The DHM as an armature: names, DOF channels and locks, ROM constraints, rest pose and
posed joints against the native skeleton's forward kinematics, skinned body mesh."""
import math

import numpy as np
import pytest

import bpy

from asiswalk.blender import armature
from asiswalk.core import body as core_body
from asiswalk.core.body import Body

DOF_JOINTS = ["pelvis", "hip_l", "knee_l", "ankle_l", "toe_l", "hip_r", "knee_r", "ankle_r",
              "toe_r", "lumbar", "thorax", "neck", "shoulder_l", "elbow_l", "wrist_l",
              "shoulder_r", "elbow_r", "wrist_r"]


@pytest.fixture
def rig():
    body = Body.from_stature(1.75)
    obj = armature.create_dhm_armature(bpy.context.scene.collection, body)
    bpy.context.view_layer.update()
    return body, obj


def _joint(name):
    return core_body.JOINT_NAMES.index(name)


def _tail_joint(bone):
    return {"pelvis": "lumbar", "thorax": "neck"}.get(
        bone, core_body.JOINT_NAMES[list(core_body.JOINT_PARENTS).index(_joint(bone))])


def test_bones_are_the_dof_joints_with_exactly_41_unlocked_channels(rig):
    _, obj = rig
    assert [b.name for b in obj.data.bones] == DOF_JOINTS
    free = 0
    for pb in obj.pose.bones:
        dofs = pb["asiswalk_dofs"].split("\n")
        free += 3 - sum(pb.lock_rotation) + 3 - sum(pb.lock_location)
        assert len(dofs) == (3 - sum(pb.lock_rotation)) + (3 - sum(pb.lock_location))
        assert all(pb.lock_scale)
    assert free == 41
    assert obj.pose.bones["knee_l"].lock_rotation[:] == (False, True, True)   # flexion only
    assert obj.data.bones["hip_l"].parent.name == "pelvis"
    assert obj.data.bones["elbow_r"].parent.name == "shoulder_r"


def test_limit_rotation_holds_the_rom(rig):
    _, obj = rig
    con = obj.pose.bones["knee_l"].constraints["asiswalk ROM"]
    assert con.type == "LIMIT_ROTATION" and con.owner_space == "LOCAL"
    # knee flexion is -X with ROM [0, 135]: bone X = world X, so X in [-135, 0] degrees
    assert math.degrees(con.min_x) == pytest.approx(-135.0)
    assert math.degrees(con.max_x) == pytest.approx(0.0)
    assert con.min_y == con.max_y == 0.0 and con.use_limit_y
    hip = obj.pose.bones["hip_l"].constraints["asiswalk ROM"]
    spans = sorted(round(math.degrees(getattr(hip, "max_" + a) - getattr(hip, "min_" + a)))
                   for a in "xyz")
    assert spans == [75, 90, 150]       # adduction 75, rotation 90, flexion 150 degrees


def test_rest_pose_heads_equal_native_rest_joints_within_1mm(rig):
    body, obj = rig
    joints, _ = body.pose(body.rest_dofs())
    for pb in obj.pose.bones:
        head = np.array(obj.matrix_world @ pb.head)
        tail = np.array(obj.matrix_world @ pb.tail)
        np.testing.assert_allclose(head, joints[0, _joint(pb.name)], atol=1e-3)
        if pb.name[:-2] not in ("ankle", "toe"):   # foot bones point straight ahead
            np.testing.assert_allclose(tail, joints[0, _joint(_tail_joint(pb.name))],
                                       atol=1e-3)
        x_axis = np.array(obj.data.bones[pb.name].matrix_local.col[0][:3])
        np.testing.assert_allclose(x_axis, [1, 0, 0], atol=1e-6)


def test_posed_armature_matches_native_forward_kinematics(rig):
    body, obj = rig
    rng = np.random.default_rng(7)
    table = core_body.dof_table()
    dofs = body.rest_dofs()
    for i, d in enumerate(table):
        if d["kind"] == "rotation":
            dofs[i] = rng.uniform(max(d["min"], -40.0), min(d["max"], 40.0))
    dofs[:3] += [0.3, -0.2, 0.05]
    armature.set_dofs(obj, body, dofs)
    for con in (c for pb in obj.pose.bones for c in pb.constraints):
        con.mute = True            # compare the channels themselves
    bpy.context.view_layer.update()
    joints, _ = body.pose(dofs)
    for pb in obj.pose.bones:
        np.testing.assert_allclose(np.array(obj.matrix_world @ pb.head),
                                   joints[0, _joint(pb.name)], atol=1e-3, err_msg=pb.name)
        if pb.name[:-2] not in ("ankle", "toe"):
            np.testing.assert_allclose(np.array(obj.matrix_world @ pb.tail),
                                       joints[0, _joint(_tail_joint(pb.name))], atol=1e-3,
                                       err_msg=pb.name)
    for side in "lr":               # the foot segments: toe and toe-tip joints of the pose
        toe = obj.pose.bones["toe_" + side]
        np.testing.assert_allclose(np.array(obj.matrix_world @ toe.head),
                                   joints[0, _joint("toe_" + side)], atol=1e-3)


def test_body_mesh_is_skinned_to_every_bone(rig):
    body, obj = rig
    mesh = bpy.data.objects[armature.ARMATURE_NAME + armature.BODY_SUFFIX]
    assert mesh.parent == obj and mesh.modifiers["asiswalk armature"].object == obj
    assert sorted(g.name for g in mesh.vertex_groups) == sorted(DOF_JOINTS)
    assert all(len(v.groups) == 1 and v.groups[0].weight == 1.0 for v in mesh.data.vertices)
    co = np.array([v.co for v in mesh.data.vertices])
    assert co[:, 2].max() == pytest.approx(body.stature, abs=0.08)   # head top
    assert co[:, 2].min() < 0.05                                    # feet at the floor


def test_operator_adds_the_rig_scaled_to_the_stature():
    assert bpy.ops.asiswalk.add_dhm_armature(stature=1.6, sex="female") == {"FINISHED"}
    obj = bpy.context.view_layer.objects.active
    assert obj.type == "ARMATURE" and obj["asiswalk_stature_m"] == pytest.approx(1.6)
    expected = Body.from_stature(1.6, "female").pose(Body.from_stature(1.6, "female")
                                                     .rest_dofs())[0][0, _joint("neck")]
    np.testing.assert_allclose(obj.data.bones["neck"].head_local, expected, atol=1e-3)
