"""The 41-DOF DHM: DOF table, Drillis & Contini dimensions, rest geometry and DOF signs."""
import numpy as np
import pytest

import asiswalk.core as core
from asiswalk.core.body import DOF_NAMES, JOINT_NAMES, JOINT_PARENTS
from asiswalk.core.errors import ParameterError


def test_dof_table_is_the_41_dof_split_with_cited_rom():
    t = core.dof_table()
    assert len(t) == 41 == len(set(d["name"] for d in t))
    per_joint = {}
    for d in t:
        per_joint[d["joint"]] = per_joint.get(d["joint"], 0) + 1
    assert per_joint == {"pelvis": 6, "lumbar": 3, "thorax": 3, "neck": 3, "shoulder_l": 3, "shoulder_r": 3,
                         "elbow_l": 1, "elbow_r": 1, "wrist_l": 2, "wrist_r": 2, "hip_l": 3, "hip_r": 3,
                         "knee_l": 1, "knee_r": 1, "ankle_l": 2, "ankle_r": 2, "toe_l": 1, "toe_r": 1}
    for d in t:
        assert d["min"] < d["max"]
        assert d["source"]
        if d["joint"] != "pelvis":
            assert "AAOS" in d["source"], d
    by = {d["name"]: d for d in t}
    assert (by["hip_l_flexion"]["min"], by["hip_l_flexion"]["max"]) == (-30, 120)
    assert (by["knee_r_flexion"]["min"], by["knee_r_flexion"]["max"]) == (0, 135)
    assert (by["ankle_l_dorsiflexion"]["min"], by["ankle_l_dorsiflexion"]["max"]) == (-50, 20)


def test_skeleton_is_depth_first():
    assert len(JOINT_NAMES) == 23
    assert JOINT_PARENTS[0] == -1
    assert all(JOINT_PARENTS[j] < j for j in range(1, 23))


def test_from_stature_rest_geometry_follows_drillis_contini():
    H = 1.70
    b = core.Body.from_stature(H)
    joints, feet = b.pose(b.rest_dofs())
    z = dict(zip(JOINT_NAMES, joints[0, :, 2]))
    assert z["hip_l"] == pytest.approx(0.530 * H)
    assert z["knee_l"] == pytest.approx(0.285 * H)
    assert z["ankle_r"] == pytest.approx(0.039 * H)
    assert z["head_top"] == pytest.approx(H)
    assert z["shoulder_l"] == pytest.approx(0.818 * H)
    names = b.foot_point_names
    fp = dict(zip(names, feet[0]))
    assert fp["heel_l"][2] == pytest.approx(0) and fp["toe_l"][2] == pytest.approx(0)
    assert np.linalg.norm(fp["toe_l"] - fp["heel_l"]) == pytest.approx(0.152 * H)
    assert b.foot_length == pytest.approx(0.152 * H)
    assert fp["toe_r"][1] > fp["heel_r"][1]  # faces +Y
    assert joints[0, JOINT_NAMES.index("hip_r"), 0] > 0  # right at +X


def _pose(b, **dofs):
    d = b.rest_dofs()
    for k, v in dofs.items():
        d[DOF_NAMES.index(k)] = v
    j, f = b.pose(d)
    return dict(zip(JOINT_NAMES, j[0])), dict(zip(b.foot_point_names, f[0]))


def test_dof_signs_are_clinical():
    b = core.Body.from_stature(1.7)
    rest, rest_f = _pose(b)
    j, _ = _pose(b, hip_l_flexion=30)
    assert j["knee_l"][1] > rest["knee_l"][1] + 0.1  # knee forward
    j, _ = _pose(b, knee_r_flexion=60)
    assert j["ankle_r"][1] < rest["ankle_r"][1] - 0.2  # shank back
    _, f = _pose(b, ankle_l_dorsiflexion=15)
    assert f["toe_l"][2] > 0.02  # toes up
    j, _ = _pose(b, hip_l_adduction=10)
    assert j["knee_l"][0] > rest["knee_l"][0] + 0.05  # left knee towards +X (medial)
    j, _ = _pose(b, hip_r_adduction=10)
    assert j["knee_r"][0] < rest["knee_r"][0] - 0.05  # right knee towards -X (medial)
    _, f = _pose(b, hip_l_rotation=20)
    assert f["toe_l"][0] > rest_f["toe_l"][0] + 0.03  # internal rotation: toes in
    j, _ = _pose(b, lumbar_flexion=20)
    assert j["head_top"][1] > rest["head_top"][1] + 0.2  # bend forward
    j, _ = _pose(b, shoulder_r_flexion=90)
    assert j["wrist_r"][1] > 0.4  # arm forward
    j, _ = _pose(b, elbow_l_flexion=90)
    assert j["wrist_l"][1] > 0.2
    j, _ = _pose(b, pelvis_rotation=90)
    assert j["hip_r"][1] > 0.05  # turned left: the right hip comes forward (+Y)


def test_bad_body_arguments():
    with pytest.raises(ParameterError):
        core.Body.from_stature(0.2)
    with pytest.raises(ParameterError):
        core.Body.from_stature(1.7, sex="x")
    dims = core.Body.from_stature(1.7).dimensions
    dims["thigh"] = -1
    with pytest.raises(ParameterError, match="thigh"):
        core.Body.from_dimensions(dims)
