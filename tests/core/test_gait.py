"""Gait-cycle analysis on every real walking clip, checked against an independent
count on the raw clip, the reference step's content, and the no-gait-cycle error.

Independent check (no DHM, no foot model, no contact detector): on the source
clip's own ankle joint (FK of the file), the stance phases are the frames where
the ankle is within 30 % of its height range above its lowest level; each stance
gives a time (its first frame) and a place (the mean ankle position, which stays
put while the foot is down). Stride time = median time between consecutive
stances of one foot; stride length = median distance between their places.
"""
import numpy as np
import pytest

import asiswalk.core as core
from asiswalk.core.errors import MotionFormatError

WALKS = ["cmu_114_13_walk.bvh", "cmu_007_01_ccbase_rig.bvh", "cmu_131_01.bvh",
         "dataset-2_walk_normal_001.bvh", "dataset-2_walk_elderly_001.bvh",
         "dataset-1_walk_childish_001.bvh"]


def _ankle_stances(pos, dt):
    z = pos[:, 2]
    lo, hi = np.percentile(z, 2), np.percentile(z, 98)
    down = z < lo + 0.3 * (hi - lo)
    runs, start = [], None
    for f, d in enumerate(np.append(down, False)):
        if d and start is None:
            start = f
        elif not d and start is not None:
            if (f - start) * dt > 0.1:
                runs.append((start, f))
            start = None
    times = [a * dt for a, b in runs if a > 0]
    places = [pos[a:b, :2].mean(axis=0) for a, b in runs if a > 0]
    return np.array(times), np.array(places)


def _independent(clip_path, dhm):
    m = core.read_bvh(clip_path)
    p = m.world_positions()
    times, lengths = [], []
    for side in ("ankle_l", "ankle_r"):
        t, x = _ankle_stances(p[:, m.index(dhm.mapping[side])], m.frame_time)
        times += list(np.diff(t))
        lengths += list(np.linalg.norm(np.diff(x, axis=0), axis=1))
    times, lengths = np.array(times), np.array(lengths)
    keep = (times > 0.6) & (times < 2.5)
    times, lengths = times[keep], lengths[keep]
    steady = lengths > 0.8 * np.percentile(lengths, 90)  # steady walking, not starts, stops or turns
    return np.median(times[steady]), np.median(lengths[steady])


@pytest.mark.parametrize("clip", WALKS)
def test_cycle_detection_matches_the_clip(shared_data, clip):
    path = shared_data / "mocap" / clip
    d = core.retarget(core.read_bvh(path))
    g = core.analyse_gait(d)
    t_ind, l_ind = _independent(path, d)
    assert len(g.strides) >= 2
    lengths = np.array([s.length for s in g.strides])
    steady = lengths > 0.8 * np.percentile(lengths, 90)
    assert np.median([s.duration for s, k in zip(g.strides, steady) if k]) == pytest.approx(t_ind, rel=0.12)
    assert np.median(lengths[steady]) == pytest.approx(l_ind, rel=0.12)
    # Cadence is two steps per stride.
    assert g.cadence == pytest.approx(120.0 / g.stride_time, rel=0.15)
    assert 0.05 < g.double_support < 0.45
    # Heel strikes alternate and each foot's toe off comes before its next heel strike.
    hs = sorted([(f, 0) for f in g.heel_strikes[0]] + [(f, 1) for f in g.heel_strikes[1]])
    alternations = sum(1 for a, b in zip(hs, hs[1:]) if a[1] != b[1])
    assert alternations >= 0.8 * (len(hs) - 1)


def test_spatiotemporal_figures_of_the_plain_walks(shared_data):
    """Hand-checked on the clip: the left foot's height minima (heel strikes) of the Bandai
    normal walk come every 33 frames at 30 fps = 1.1 s strides; the root moves about
    1.2 m/s (543 cm in z over the 273 frames' walking part)."""
    d = core.retarget(core.read_bvh(shared_data / "mocap" / "dataset-2_walk_normal_001.bvh"))
    g = core.analyse_gait(d)
    assert list(np.diff(g.heel_strikes[0])) == pytest.approx([33] * (len(g.heel_strikes[0]) - 1), abs=1)
    assert g.stride_time == pytest.approx(1.1, abs=0.05)
    assert g.cadence == pytest.approx(108, abs=4)
    assert g.speed == pytest.approx(1.21, abs=0.1)
    assert g.stride_length == pytest.approx(1.34, abs=0.08)


def test_reference_step_contents(shared_data):
    d = core.retarget(core.read_bvh(shared_data / "mocap" / "dataset-2_walk_normal_001.bvh"))
    g = core.analyse_gait(d, phase_samples=51)
    s = g.step
    assert len(g.phases) == 51 and g.phases[0] == 0 and g.phases[-1] == 1
    for arr, cols in ((s.stance_angles, 7), (s.swing_angles, 7), (s.pelvis, 3), (s.swing_ankle, 3),
                      (s.dofs, 41)):
        assert arr.shape == (51, cols)
    assert s.elevation_stance.shape == s.elevation_swing.shape == (51,)
    np.testing.assert_allclose(s.initial_posture, s.dofs[-1])
    # Step frame: the stance heel at phi = 0 is the origin; the swing ankle comes from behind
    # to ahead of it; the pelvis moves forward (+Y) all the time.
    np.testing.assert_allclose(s.stance_heel[0], [0, 0, s.stance_heel[0, 2]], atol=1e-9)
    assert s.swing_ankle[0, 1] < -0.2 and s.swing_ankle[-1, 1] > 0.3
    assert np.all(np.diff(s.pelvis[:, 1]) > 0)
    assert s.length == pytest.approx(g.stride_length / 2, rel=0.15)
    # Stance foot flat in mid-stance (elevation ~90), swing foot pushed off (minimum < 70)
    # between phi 0.1 and 0.5 and toes up at heel strike (> 90).
    mid = (g.phases >= 0.4) & (g.phases <= 0.6)
    assert np.all(np.abs(s.elevation_stance[mid] - 90) < 12)
    win = (g.phases >= 0.1) & (g.phases <= 0.5)
    assert s.elevation_swing[win].min() < 70
    assert s.elevation_swing[-1] > 90
    assert 0.1 < s.swing_toe_off_phase < 0.45
    # Clinical angles: knee flexion of the stance leg is small in mid-stance, the swing knee large.
    assert s.stance_angles[mid, 3].mean() < 30
    assert s.swing_angles[:, 3].max() > 45
    clin = d.clinical_angles()
    np.testing.assert_allclose(clin["knee_l_flexion"], d.dof("knee_l_flexion"))
    assert {"hip_r_flexion", "hip_r_adduction", "hip_r_rotation", "ankle_r_dorsiflexion"} <= set(clin)


def test_no_gait_cycle_raises_motion_format_error():
    body = core.Body.from_stature(1.7)
    still = np.tile(body.rest_dofs(), (240, 1))
    d = core.DhmMotion(body, still, 1 / 120, source="standing.bvh")
    with pytest.raises(MotionFormatError, match="no detectable gait cycle") as e:
        core.analyse_gait(d)
    assert e.value.path == "standing.bvh"


def test_too_short_a_clip_has_no_gait_cycle(shared_data):
    d = core.retarget(core.read_bvh(shared_data / "mocap" / "cmu_114_13_walk.bvh"))
    short = core.DhmMotion(d.body, d.dofs[:40], d.frame_time, source="short.bvh")
    with pytest.raises(MotionFormatError, match="short.bvh.*no detectable gait cycle"):
        core.analyse_gait(short)


def test_default_reference_gait_asset():
    """assets/reference_gait.bvh (scripts/make_reference_gait.py): a level walk at the set
    cadence with a stride near Perry & Burnfield's adult 1.41 m, feet never below the floor."""
    from pathlib import Path
    path = Path(__file__).resolve().parents[2] / "assets" / "reference_gait.bvh"
    clip = core.read_bvh(path, units="cm")
    assert clip.names[:2] == ["pelvis", "hip_l"] and clip.frames > 400
    d = core.retarget(clip, rig={n: n for n in ("pelvis", "hip_l", "knee_l", "ankle_l", "toe_l", "hip_r",
                                                "knee_r", "ankle_r", "toe_r", "lumbar", "thorax", "neck")},
                      ground_to_floor=False)
    g = core.analyse_gait(d)
    assert g.cadence == pytest.approx(113, abs=3)
    assert g.stride_length == pytest.approx(1.41, rel=0.1)
    _, feet = d.joint_positions()
    assert feet[:, :, 2].min() > -0.02
