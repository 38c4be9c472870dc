"""Cross-check of asiswalk's BVH reader, FK and writer against Blender's own BVH
importer (io_anim_bvh), code nobody on this project wrote.

Every real clip in ../shared/data/mocap is imported with bpy.ops.import_anim.bvh
with the axis conversion and scale that match our Z-up metres (Y-up file:
forward -Z, up Y, as our reader; global_scale = the unit our reader chose), and
every bone head's world position (after frame_set) is compared with our FK over
ALL frames: within 1 mm. A DHM motion written by our writer is re-imported the
same way.

Blender 3.4's importer opens files with mode 'rU', which Python 3.11 rejects; for
the importer call only, builtins.open is wrapped to drop the 'U' (a no-op mode
since Python 3), so the check is real in 3.4 too.
"""
import builtins
import contextlib

import bpy
import numpy as np
import pytest

import asiswalk.core as core

TOL_M = 1e-3


@contextlib.contextmanager
def _open_without_universal_newlines():
    real_open = builtins.open

    def patched(file, mode="r", *args, **kwargs):
        if isinstance(mode, str) and "U" in mode:
            mode = mode.replace("U", "") or "r"
        return real_open(file, mode, *args, **kwargs)

    builtins.open = patched
    try:
        yield
    finally:
        builtins.open = real_open


def _blender_import(path, motion):
    if motion.up_axis == "y":
        forward, up = "-Z", "Y"
    else:
        forward, up = "Y", "Z"
    with _open_without_universal_newlines():
        result = bpy.ops.import_anim.bvh(
            filepath=str(path), global_scale=motion.metres_per_unit, axis_forward=forward, axis_up=up,
            frame_start=1, use_fps_scale=False, update_scene_fps=False, update_scene_duration=True,
            rotate_mode="NATIVE")
    assert result == {"FINISHED"}
    obj = bpy.context.view_layer.objects.active
    assert obj is not None and obj.type == "ARMATURE"
    return obj


def _blender_heads(obj, names, frames):
    scene = bpy.context.scene
    mw = np.array(obj.matrix_world)
    bones = [obj.pose.bones[n] for n in names]
    out = np.empty((frames, len(names), 3))
    for f in range(frames):
        scene.frame_set(1 + f)
        for j, pb in enumerate(bones):
            h = pb.head
            out[f, j] = mw[:3, :3] @ np.array([h[0], h[1], h[2]]) + mw[:3, 3]
    return out


def _compare(path, motion):
    obj = _blender_import(path, motion)
    keep = [j for j in range(len(motion.names)) if not motion.is_end_site[j]]
    names = [motion.names[j] for j in keep]
    heads = _blender_heads(obj, names, motion.frames)
    ours = motion.world_positions()[:, keep, :].astype(np.float64)
    err = np.linalg.norm(heads - ours, axis=2)
    worst = np.unravel_index(np.argmax(err), err.shape)
    assert err.max() < TOL_M, (f"{path}: max {err.max() * 1000:.3f} mm at frame {worst[0]}, "
                               f"joint {names[worst[1]]}")
    return err.max()


CLIPS = ["cmu_131_01.bvh", "cmu_114_13_walk.bvh", "cmu_007_01_ccbase_rig.bvh",
         "dataset-2_walk_normal_001.bvh", "dataset-2_walk_elderly_001.bvh",
         "dataset-1_walk_childish_001.bvh"]


@pytest.mark.parametrize("clip", CLIPS)
def test_reader_fk_matches_blender_importer_on_every_frame(shared_data, clip):
    path = shared_data / "mocap" / clip
    motion = core.read_bvh(path)
    worst = _compare(path, motion)
    print(f"{clip}: {motion.frames} frames, worst {worst * 1000:.4f} mm")


def test_writer_output_matches_blender_importer(shared_data, tmp_path):
    motion = core.read_bvh(shared_data / "mocap" / "dataset-2_walk_normal_001.bvh")
    dhm = core.retarget(motion)
    out = tmp_path / "dhm_walk.bvh"
    dhm.write_bvh(out)  # Y up, cm
    written = dhm.to_motion()
    # The file's unit (cm) for Blender's scale; our FK of the DHM motion is the reference.
    reread = core.read_bvh(out, units="cm")
    assert reread.up_axis == "y"
    assert np.allclose(reread.world_positions(), written.world_positions(), atol=1e-4)
    obj = _blender_import(out, reread)
    keep = [j for j in range(len(written.names)) if not written.is_end_site[j]]
    heads = _blender_heads(obj, [written.names[j] for j in keep], written.frames)
    err = np.linalg.norm(heads - written.world_positions()[:, keep, :], axis=2)
    assert err.max() < TOL_M, f"max {err.max() * 1000:.3f} mm"


def test_writer_round_trip_of_a_real_clip_matches_blender(shared_data, tmp_path):
    """Our writer on a read clip (Bandai: 6 channels everywhere) -> Blender -> same heads."""
    motion = core.read_bvh(shared_data / "mocap" / "cmu_114_13_walk.bvh")
    out = tmp_path / "cmu_rewritten.bvh"
    core.write_bvh(motion, out, rotation_order="XYZ")
    reread = core.read_bvh(out, units="cm")
    assert np.allclose(reread.world_positions(), motion.world_positions(), atol=1e-4)
    _compare(out, reread)
