"""BVH reader/writer and FK through the Python API: known geometry, every real
clip, and malformed input -> MotionFormatError naming file, line and problem."""
import numpy as np
import pytest

import asiswalk.core as core
from asiswalk.core.errors import InputFileError, MotionFormatError, ParameterError
from asiswalk.core.motion import parse_bvh

ARM = """HIERARCHY
ROOT Root
{
  OFFSET 0 0 0
  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
  JOINT Elbow
  {
    OFFSET 0 30 0
    CHANNELS 3 Zrotation Xrotation Yrotation
    End Site
    {
      OFFSET 20 0 0
    }
  }
}
MOTION
Frames: 2
Frame Time: 0.01
0 100 0 0 0 0 0 0 0
10 100 0 90 0 0 0 0 90
"""


def test_known_geometry_y_up_cm_to_z_up_metres():
    m = parse_bvh(ARM.encode(), "arm.bvh", units="cm")
    assert m.names == ["Root", "Elbow", "Elbow_end"]
    assert list(m.parents) == [-1, 0, 1]
    assert list(m.is_end_site) == [False, False, True]
    p = m.world_positions()
    assert p.shape == (2, 3, 3) and p.dtype == np.float32
    np.testing.assert_allclose(p[0], [[0, 0, 1.0], [0, 0, 1.3], [0.2, 0, 1.3]], atol=1e-6)
    # Frame 1: root +10 cm X, turned 90 about the file's Z; elbow turned 90 about the file's Y.
    np.testing.assert_allclose(p[1], [[0.1, 0, 1.0], [-0.2, 0, 1.0], [-0.2, 0.2, 1.0]], atol=1e-6)


@pytest.mark.parametrize("mode", ["cm", "auto"])
def test_units_option(mode):
    m = parse_bvh(ARM.encode(), "arm.bvh", units=mode)
    assert m.metres_per_unit == pytest.approx(0.01 if mode == "cm" else 0.056444)
    m2 = parse_bvh(ARM.encode(), "arm.bvh", metres_per_unit=0.0254)
    assert m2.world_positions()[0, 1, 2] == pytest.approx(130 * 0.0254, rel=1e-6)


def test_write_read_round_trip(tmp_path):
    m = parse_bvh(ARM.encode(), "arm.bvh", units="cm")
    for order in ("ZXY", "XYZ", "YXZ"):
        out = tmp_path / f"arm_{order}.bvh"
        core.write_bvh(m, out, rotation_order=order, metres_per_unit=0.001, up_axis="z")
        back = core.read_bvh(out, units="mm", up_axis="z")
        np.testing.assert_allclose(back.world_positions(), m.world_positions(), atol=1e-5)


BAD = [
    (lambda s: s.replace("}\n}\nMOTION", "}\nMOTION"), 15, "missing '}'"),
    (lambda s: s.replace("0 100 0 0 0 0 0 0 0", "0 100 0 0 0 0 0 0"), 19, "has 8 values, the channels need 9"),
    (lambda s: s.replace("10 100 0 90", "10 abc 0 90"), 20, "non-numeric value 'abc'"),
    (lambda s: s.replace("Frames: 2", "Frames: 0"), 17, "zero frames"),
    (lambda s: s.replace("Frame Time: 0.01", "Frame Time: 0"), 18, "absurd frame time"),
    (lambda s: s.replace("Frame Time: 0.01", "Frame Time: 86400"), 18, "absurd frame time"),
    (lambda s: s.replace("CHANNELS 3 Zrotation", "CHANNELS 3 Wrotation"), 9, "unknown channel"),
    (lambda s: s.replace("JOINT Elbow", "JIONT Elbow"), 6, "unexpected 'JIONT'"),
]


@pytest.mark.parametrize("edit,line,problem", BAD)
def test_malformed_files_raise_motion_format_error(tmp_path, edit, line, problem):
    path = tmp_path / "bad.bvh"
    path.write_text(edit(ARM))
    with pytest.raises(MotionFormatError) as e:
        core.read_bvh(path, units="cm")
    assert e.value.path == str(path)
    assert e.value.line == line
    assert problem in e.value.problem
    assert str(path) in str(e.value) and f"line {line}" in str(e.value)


def test_missing_file_and_bad_options(tmp_path):
    with pytest.raises(InputFileError):
        core.read_bvh(tmp_path / "nope.bvh")
    with pytest.raises(ParameterError):
        core.read_bvh(tmp_path / "nope.bvh", units="furlong")
    with pytest.raises(ParameterError):
        parse_bvh(ARM.encode(), up_axis="x")


CLIPS = {  # file: (frames, joints incl. End Sites, fps, metres per unit)
    "cmu_131_01.bvh": (994, 38, 120, 0.056444),
    "cmu_114_13_walk.bvh": (311, 38, 120, 0.056444),
    "cmu_007_01_ccbase_rig.bvh": (157, 142, 60, 0.01),
    "dataset-2_walk_normal_001.bvh": (273, 27, 30, 0.01),
    "dataset-2_walk_elderly_001.bvh": (414, 27, 30, 0.01),
    "dataset-1_walk_childish_001.bvh": (235, 27, 30, 0.01),
}


@pytest.mark.parametrize("clip", sorted(CLIPS))
def test_every_real_clip_parses_and_stands_on_z(shared_data, clip):
    frames, joints, fps, unit = CLIPS[clip]
    m = core.read_bvh(shared_data / "mocap" / clip)
    assert m.frames == frames and len(m.names) == joints
    assert 1.0 / m.frame_time == pytest.approx(fps, rel=1e-3)
    assert m.metres_per_unit == pytest.approx(unit)
    p = m.world_positions()
    assert p.shape == (frames, joints, 3)
    assert np.isfinite(p).all()
    # Z up in metres: the figure is 1.2-2.0 m tall (median over frames; cmu_131 also
    # crouches, to 0.78 m at frame 375) and the lowest joint is near the floor.
    height = p[:, :, 2].max(axis=1) - p[:, :, 2].min(axis=1)
    assert 1.2 < np.median(height) < 2.0 and height.max() < 2.0
    assert -0.1 < np.percentile(p[:, :, 2].min(axis=1), 5) < 0.15
