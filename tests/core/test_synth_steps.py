"""asiswalk.core.gait_synthesis_steps: the §4.3 blocks from Python, numbers asserted."""
import math

import numpy as np
import pytest

import asiswalk
from asiswalk.core import gait_synthesis_steps as gs


def _rotation(yaw, pitch=0.0):
    cz, sz, cx, sx = math.cos(yaw), math.sin(yaw), math.cos(pitch), math.sin(pitch)
    rz = np.array([[cz, -sz, 0], [sz, cz, 0], [0, 0, 1.0]])
    rx = np.array([[1, 0, 0], [0, cx, -sx], [0, sx, cx]])
    return rz @ rx


def test_exported_from_the_package():
    assert asiswalk.gait_synthesis_steps is gs
    assert "gait_synthesis_steps" in asiswalk.__all__


def test_clamped_spline_interpolates_knots_and_end_slopes():
    x = [0.0, 0.3, 0.7, 1.0]
    y = [1.0, 2.0, 0.5, 0.0]
    s = gs.fit_cubic_spline(x, y, start_slope=0.0, end_slope=-2.0)
    np.testing.assert_allclose(s(np.array(x)), y, atol=1e-14)
    d = s(np.array([0.0, 1.0]), order=1)
    np.testing.assert_allclose(d, [0.0, -2.0], atol=1e-12)
    assert s.coefficients.shape == (3, 4)
    natural = gs.fit_cubic_spline(x, y)
    np.testing.assert_allclose(natural(np.array([0.0, 1.0]), order=2), [0, 0], atol=1e-12)


def test_adapt_to_terrain_end_heights_follow_eqs_2_to_5():
    ph = gs.uniform_phases(101)
    pelvis = np.stack([np.zeros_like(ph), 0.7 * ph, 0.9 + 0.02 * np.cos(2 * np.pi * ph)], axis=1)
    ankle = np.stack([np.full_like(ph, 0.1), -0.7 + 1.4 * ph, 0.08 + 0.1 * np.sin(np.pi * ph)], axis=1)
    h = 0.17
    r = gs.adapt_to_terrain(ph, pelvis, ankle, h)
    assert r["pelvis"].shape == (101, 3)
    assert r["pelvis_rise"] == pytest.approx(0.5 * h, abs=1e-12)
    assert r["pelvis"][-1, 2] == pytest.approx(pelvis[-1, 2] + 0.5 * h, abs=1e-12)
    assert r["ankle"][-1, 2] == pytest.approx(ankle[-1, 2] + h, abs=1e-12)
    # uniform advance: phi' = phi, so z'_A = z_A + g_A(phi) with g_A = -h phi^3 + 2 h phi^2
    g = -h * ph ** 3 + 2 * h * ph ** 2
    np.testing.assert_allclose(r["ankle"][:, 2], ankle[:, 2] + g, atol=1e-12)
    np.testing.assert_allclose(r["ankle_remapped_phase"], ph, atol=1e-12)
    with pytest.raises(asiswalk.ParameterError):
        gs.adapt_to_terrain(ph, pelvis, ankle[:50], h)
    with pytest.raises(asiswalk.ParameterError):
        gs.adapt_to_terrain(ph, pelvis, np.zeros_like(ankle), h)


def test_elevation_angles_knots_and_stairs_contact():
    ph = gs.uniform_phases(101)
    st = np.pi / 2 + 0.3 * (ph - 0.5)
    sw = np.pi / 2 + 0.6 * (ph - 0.3) ** 2 - 0.4
    r = gs.interpolate_elevation_angles(ph, st, sw, 1.2, 1.3, on_stairs=True)
    assert r["phi_min"] == pytest.approx(0.3)
    assert r["stance"][0] == pytest.approx(1.2) and r["swing"][0] == pytest.approx(1.3)
    assert r["swing"][-1] == pytest.approx(np.pi / 2)
    np.testing.assert_allclose(r["stance"][[20, 40, 60, 80]], st[[20, 40, 60, 80]], atol=1e-12)
    assert r["swing"][60] == pytest.approx(sw[60], abs=1e-12)
    assert r["stance_spline"](np.array([1.0]), order=1)[0] == pytest.approx(0.3, abs=1e-9)


def test_stance_angles_through_mid_stance_reference():
    ph = gs.uniform_phases(101)
    ref = np.stack([0.3 - 0.5 * ph, 0.1 + 0.2 * np.sin(np.pi * ph)], axis=1)
    r = gs.interpolate_stance_angles(ph, ref, start_angles=[0.31, 0.12], end_angles=[-0.25, 0.09])
    a = r["angles"]
    assert a.shape == (101, 2)
    np.testing.assert_allclose(a[0], [0.31, 0.12], atol=1e-14)
    np.testing.assert_allclose(a[-1], [-0.25, 0.09], atol=1e-14)
    np.testing.assert_allclose(a[[40, 50, 60]], ref[[40, 50, 60]], atol=1e-12)


def test_nosing_avoidance_lifts_toe_to_the_clearance():
    ph = gs.uniform_phases(101)
    z = 0.08 + 0.34 * ph ** 2 * (3 - 2 * ph)
    toe = np.stack([np.zeros_like(ph), -0.2 + 0.75 * ph, z - 0.06], axis=1)
    nosings = np.array([[0.0, 0.14, 0.17], [0.0, 0.42, 0.34]])
    r = gs.avoid_nosings(ph, z, toe, nosings, clearance=0.01)
    assert r["corrected"]
    assert [c["nosing"] for c in r["crossings"]] == [0, 1]
    assert r["crossings"][0]["phase"] == pytest.approx(0.34 / 0.75, abs=1e-12)
    assert r["min_clearance_before"] < 0
    assert r["min_clearance_after"] == pytest.approx(0.01, abs=1e-9)
    assert r["ankle_height"][0] == pytest.approx(z[0]) and r["ankle_height"][-1] == pytest.approx(z[-1])
    none = gs.avoid_nosings(ph, z, toe, np.zeros((0, 3)))
    assert not none["corrected"]
    np.testing.assert_array_equal(none["ankle_height"], z)


def test_leg_ik_round_trip_for_many_frames():
    rng = np.random.default_rng(7)
    n = 200
    angles = np.stack([rng.uniform(-0.4, 1.0, n), rng.uniform(-0.3, 0.2, n),
                       rng.uniform(-0.4, 0.4, n), rng.uniform(0.05, 1.5, n)], axis=1)
    hips = rng.uniform(-1, 1, (n, 3))
    pelvis = np.stack([_rotation(y, p) for y, p in zip(rng.uniform(-3, 3, n), rng.uniform(-0.2, 0.2, n))])
    for side in ("left", "right"):
        fk = gs.leg_forward_kinematics(hips, pelvis, angles, 0.43, 0.41, side)
        ik = gs.solve_leg_ik(hips, pelvis, fk["ankle"], angles[:, 2], 0.43, 0.41, side)
        assert ik["reached"].all()
        assert np.abs(ik["ankle"] - fk["ankle"]).max() < 1e-9
        np.testing.assert_allclose(ik["angles"], angles, atol=1e-9)
        assert (ik["clamped"] == 0).all()


def test_leg_ik_reports_out_of_reach_and_bad_side():
    r = gs.solve_leg_ik([0, 0, 1.0], np.eye(3), [[0, 0.3, 0.0]], 0.0, 0.4, 0.4)
    assert not r["reached"][0] and r["out_of_reach"][0]
    assert r["distance_short"][0] == pytest.approx(math.hypot(0.3, 1.0) - 0.8, abs=1e-9)
    with pytest.raises(asiswalk.ParameterError):
        gs.solve_leg_ik([0, 0, 1.0], np.eye(3), [[0, 0.1, 0.3]], 0.0, 0.4, 0.4, "middle")
    with pytest.raises(asiswalk.ParameterError):
        gs.solve_leg_ik([0, 0, 1.0], np.eye(3), [[0, 0.1, 0.3]], 0.0, 0.0, 0.4)
    with pytest.raises(asiswalk.ParameterError):
        gs.solve_leg_ik([0, 0, 1.0], 2 * np.eye(3), [[0, 0.1, 0.3]], 0.0, 0.4, 0.4)


def test_ccd_ik_reaches_and_respects_rom():
    offsets = [[0, 0, 0], [0, 0.3, 0], [0, 0.3, 0]]
    axes = [[1, 0, 0]] * 3
    r = gs.solve_ccd_ik(offsets, axes, [-3, -3, -3], [3, 3, 3], [0.1, 0.2, 0.3], [0, 0.5, 0.3],
                        end_offset=[0, 0.3, 0])
    assert r["converged"] and r["error"] <= 1e-3
    lim = math.radians(20)
    t = gs.solve_ccd_ik(offsets, axes, [-lim] * 3, [lim] * 3, [0, 0, 0], [0, -0.5, 0],
                        end_offset=[0, 0.3, 0])
    assert not t["converged"]
    assert np.all(np.abs(t["angles"]) <= lim + 1e-15)


def test_contact_plane_and_toe_transition():
    g = np.arange(-25, 26) * 0.01
    x, y = np.meshgrid(g, g)
    z = 0.1 * x - 0.05 * y + 0.3
    w = np.stack([x.ravel(), y.ravel(), z.ravel()], axis=1).astype(np.float32)
    p = gs.fit_contact_plane(w, [0.05, 0.02, 0.3])
    assert p["found"]
    n = np.array([-0.1, 0.05, 1.0]) / np.linalg.norm([-0.1, 0.05, 1.0])
    np.testing.assert_allclose(p["normal"], n, atol=1e-6)
    on = np.array([0.1, 0.05, 0.1 * 0.1 - 0.05 * 0.05 + 0.3])
    below = gs.update_contact_point([0, 0, 0.3], on - 0.002 * n, p)
    assert below["switched_to_toe"]
    above = gs.update_contact_point([0, 0, 0.3], on + 0.002 * n, p)
    assert not above["switched_to_toe"]
    np.testing.assert_array_equal(above["contact"], [0, 0, 0.3])


def test_footprints_flat_and_stairs():
    g = np.arange(-100, 101) * 0.01
    x, y = np.meshgrid(g, g + 1.0)
    w = np.stack([x.ravel(), y.ravel(), np.zeros(x.size)], axis=1)
    r = gs.find_flat_footprint(w, [0.1, 0.0, 0.0], [0, 1, 0], 0.7)
    assert r["found"] and r["cluster_count"] == 1
    np.testing.assert_allclose(r["footprint"], [0.1, 0.7, 0.0], atol=1e-6)
    assert r["stride"] == pytest.approx(0.7, abs=1e-6)
    assert r["cluster"].dtype == np.int32
    up = gs.find_stair_footprint([0.1, 0, 0], [0, 1, 0], 0.3, [5.0, 0.3, 0.17], [0, 1, 0])
    assert up["ascending"]
    assert up["heel"][1] == pytest.approx(0.3 - 0.26 / 4)
    assert up["on_tread_length"] == pytest.approx(0.195)
    traj = np.array([[0, 0, 0.9], [0, 1, 0.9], [0, 2, 0.9], [1, 3, 1.0], [2, 3, 1.1]])
    t = gs.locomotion_target(traj, [0, 1.2, 0.9])
    assert t["passed_index"] == 1 and t["subgoal_index"] == 3
    with pytest.raises(asiswalk.ParameterError):
        gs.find_flat_footprint(w[:, :2], [0, 0, 0], [0, 1, 0], 0.7)


def test_synthesise_step_on_a_real_clip_flat_and_ramp(shared_data):
    clip = shared_data / "mocap" / "dataset-2_walk_normal_001.bvh"
    if not clip.exists():
        pytest.skip("reference clip absent")
    analysis = asiswalk.analyse_gait(asiswalk.retarget(asiswalk.read_bvh(str(clip))))
    step = analysis.steps[analysis.reference_step]
    flat = gs.synthesise_step(analysis)
    assert flat["dofs"].shape == (len(analysis.phases), 41)
    assert flat["unreached_frames"] == 0
    # same leg model as the DHM: with the reference's own ankles the angles come back exactly
    np.testing.assert_allclose(flat["dofs"], np.asarray(step.dofs).reshape(-1, 41), atol=1e-9)
    ht = step.length * math.tan(math.radians(3.0))
    ramp = gs.synthesise_step(analysis, ht)
    assert ramp["swing_ankle"][-1, 2] - flat["swing_ankle"][-1, 2] == pytest.approx(ht, abs=1e-9)
    assert ramp["reached"].all()  # the heel rises about the toe where the stance leg falls short
    planted = gs.synthesise_step(analysis, ht, heel_rise=False)
    assert planted["heel_rise_frames"] == 0 and planted["reached"][:, 1].all()
    with pytest.raises(asiswalk.ParameterError):
        gs.synthesise_step(analysis, step=len(analysis.steps))


@pytest.mark.parametrize("call", [
    lambda: gs.adapt_to_terrain(gs.uniform_phases(11), np.full((11, 3), np.nan), np.ones((11, 3)), 0.1),
    lambda: gs.adapt_to_terrain(np.linspace(0, 0.9, 11), np.ones((11, 3)), np.ones((11, 3)), 0.1),
    lambda: gs.interpolate_elevation_angles(gs.uniform_phases(101), np.ones(101), np.ones(101), 1.0,
                                            1.0, min_search_end=0.7),
    lambda: gs.avoid_nosings(gs.uniform_phases(11), np.ones(11), np.ones((11, 3)), [[0, 0]]),
    lambda: gs.fit_cubic_spline([0.0, 0.0, 1.0], [1.0, 2.0, 3.0]),
    lambda: gs.fit_cubic_spline([0.0, 1.0], [1.0, 2.0])(np.array([np.nan])),
    lambda: gs.solve_ccd_ik([[0, 0, 0]], [[0, 0, 0]], [-1], [1], [0], [0, 1, 0]),
    lambda: gs.find_stair_footprint([0, 0, 0], [0, 1, 0], 0.3, [0, 0.3, 0.17], [0, 1, 0], foot_length=0),
    lambda: gs.locomotion_target(np.zeros((1, 3)), [0, 0, 0]),
    lambda: gs.fit_contact_plane(np.zeros((3, 3)), [0, 0, np.nan]),
])
def test_bad_input_raises_parameter_error(call):
    with pytest.raises(asiswalk.ParameterError):
        call()


def test_ankle_dorsiflexion_for_elevation_vertical_shank():
    r = gs.ankle_dorsiflexion_for_elevation(np.eye(3), math.pi / 2 + 0.2)
    assert r["reached"]
    assert r["dorsiflexion"] == pytest.approx(0.2, abs=1e-12)
    with pytest.raises(asiswalk.ParameterError):
        gs.ankle_dorsiflexion_for_elevation(2 * np.eye(3), 1.0)
