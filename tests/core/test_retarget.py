"""Retargeting every real clip onto the DHM by name maps, and user maps."""
import numpy as np
import pytest

import asiswalk.core as core
from asiswalk.core.errors import ParameterError
from asiswalk.core.motion import Motion

EXPECTED_RIG = {
    "cmu_131_01.bvh": "cmu", "cmu_114_13_walk.bvh": "cmu", "cmu_007_01_ccbase_rig.bvh": "cc_base",
    "dataset-2_walk_normal_001.bvh": "bandai_namco", "dataset-2_walk_elderly_001.bvh": "bandai_namco",
    "dataset-1_walk_childish_001.bvh": "bandai_namco",
}


@pytest.mark.parametrize("clip", sorted(EXPECTED_RIG))
def test_every_real_clip_retargets(shared_data, clip):
    m = core.read_bvh(shared_data / "mocap" / clip)
    d = core.retarget(m)
    assert d.rig == EXPECTED_RIG[clip]
    assert d.dofs.shape == (m.frames, 41) and np.isfinite(d.dofs).all()
    # The DHM has the subject's own leg lengths: its hips, knees, ankles and toes follow the
    # source joints to within 1.5 cm on average (the pelvis geometry is the DHM's).
    assert d.leg_error_mean < 0.015
    assert 1.4 < d.body.stature < 2.0
    # Unmapped joints are reported on both sides.
    if EXPECTED_RIG[clip] == "bandai_namco":
        assert d.unmapped_dhm_joints == ["toe_tip_l", "toe_tip_r", "hand_end_l", "hand_end_r"]
        assert "joint_Root" in d.unmapped_source_joints
    elif clip.startswith("cmu_1"):
        assert d.unmapped_dhm_joints == []
        assert "LHipJoint" in d.unmapped_source_joints
    else:
        assert "CC_Base_L_ThighTwist01" in d.unmapped_source_joints
        assert len(d.unmapped_source_joints) > 60
    # Grounded: in most frames a sole point is on z = 0.
    _, feet = d.joint_positions()
    lowest = feet[:, :, 2].min(axis=1)
    assert abs(np.percentile(lowest, 25)) < 1e-3
    assert np.percentile(lowest, 5) > -0.03
    # Walking: the knee bends to 35+ deg (swing; cmu_131 also crouches to 120), within the ROM.
    knee = d.dof("knee_l_flexion")
    assert 35 < knee.max() <= 135 and knee.min() < 30


def test_user_map_for_unknown_joint_names(shared_data):
    m = core.read_bvh(shared_data / "mocap" / "dataset-2_walk_normal_001.bvh")
    auto = core.retarget(m)
    renamed = Motion.from_arrays(["j%d" % i for i in range(len(m.names))], m.parents, m.offsets, m.rotations,
                                 m.translations, m.frame_time, m.is_end_site, source="renamed.bvh")
    with pytest.raises(ParameterError, match="no source joint"):
        core.retarget(renamed)
    user = {dhm: "j%d" % m.names.index(src) for dhm, src in auto.mapping.items()}
    d = core.retarget(renamed, rig=user)
    np.testing.assert_allclose(d.dofs, auto.dofs, atol=1e-9)
    with pytest.raises(ParameterError, match="unknown DHM joint"):
        core.retarget(m, rig={"tail": "Hips"})
    with pytest.raises(ParameterError, match="not in"):
        core.retarget(m, rig={"thorax": "NoSuchJoint"})
    # A partial user map overrides the auto-detected entries.
    d2 = core.retarget(m, rig={"thorax": "Spine"})
    assert d2.mapping["thorax"] == "Spine"


def test_retarget_onto_a_given_body_scales_the_pelvis_path(shared_data):
    m = core.read_bvh(shared_data / "mocap" / "cmu_114_13_walk.bvh")
    own = core.retarget(m)
    tall = core.Body.from_stature(1.9)
    d = core.retarget(m, body=tall)
    ratio = tall.pelvis_height / own.body.pelvis_height
    np.testing.assert_allclose(d.dofs[:, :3], own.dofs[:, :3] * ratio)
    np.testing.assert_allclose(d.dofs[:, 3:], own.dofs[:, 3:])


def test_dhm_motion_writes_bvh_that_reads_back(shared_data, tmp_path):
    m = core.read_bvh(shared_data / "mocap" / "cmu_114_13_walk.bvh")
    d = core.retarget(m)
    d.write_bvh(tmp_path / "dhm.bvh")
    back = core.read_bvh(tmp_path / "dhm.bvh", units="cm")
    assert back.names[:3] == ["pelvis", "hip_l", "knee_l"]
    joints, _ = d.joint_positions()
    ours = back.world_positions()
    # Motion joints = DHM joints (End Sites included) in the same order.
    np.testing.assert_allclose(ours, joints, atol=2e-5)
