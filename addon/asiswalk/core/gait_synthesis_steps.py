"""The gait-synthesis building blocks of method §4.3 (steps A7-A12), Blender-free.

Thin numpy wrappers over the native core (``native/asiswalk/gait/*.hpp``): each
converts its arrays once (float64 trajectories and angles, float32 walk-surface
points), calls the C++ function of the same name and returns a dict of numpy
arrays and numbers. Units: metres, radians for angle arrays, degrees in options;
Z up. Phases are the normalised step phase phi in [0, 1] (first 0, last 1).

=========================  ======  ====================================================
function                   step    what
=========================  ======  ====================================================
locomotion_target          A7      subgoal x_t = s_{k+2} and locomotion vector v
find_flat_footprint        A7      centroid of the largest walk-surface cluster in C_F
find_stair_footprint       A7      heel so that 3/4 of the foot length is on the tread
solve_ccd_ik               A8      CCD IK with ROM limits (F_i -> F_t for stride w')
interpolate_stance_angles  A8      stance angles by spline through the reference at .4/.5/.6
adapt_to_terrain           A9      Eqs. 2-5: f'_P, f'_A for the terrain height h_t
interpolate_elevation_angles A10   stance/swing foot elevation angles by cubic splines
avoid_nosings              A11     swing ankle height z''_A clear of stair nosings
solve_leg_ik               A12     analytic leg IK (hip 3 DOF + knee) per frame
leg_forward_kinematics     A12     the same leg model forwards
ankle_dorsiflexion_for_elevation   A10->A12: ankle angle giving a foot elevation angle
fit_contact_plane          A12     least-squares local terrain plane P
update_contact_point       A12     heel-to-toe transition: p_c = toe below P
fit_cubic_spline                   natural / clamped cubic spline (CubicSpline, callable)
synthesise_step            A9+A12  one step on flat/sloped ground from a GaitAnalysis
=========================  ======  ====================================================

Bad arguments raise :class:`asiswalk.ParameterError` naming the argument; expected
outcomes (a target out of reach, no walkable point in C_F, IK not converged) are
result fields.
"""
from __future__ import annotations

import math
from typing import Optional, Sequence

import numpy as np

from .errors import ParameterError

__all__ = [
    "adapt_to_terrain", "ankle_dorsiflexion_for_elevation", "avoid_nosings", "find_flat_footprint", "find_stair_footprint",
    "fit_contact_plane", "fit_cubic_spline", "interpolate_elevation_angles",
    "interpolate_stance_angles", "leg_forward_kinematics", "locomotion_target",
    "solve_ccd_ik", "solve_leg_ik", "synthesise_step", "update_contact_point", "uniform_phases",
]


def _native():
    from .native import native  # here, so that importing asiswalk never needs the build
    return native


def _f64(name: str, value, ndim: Optional[int] = None, cols: Optional[int] = None) -> np.ndarray:
    try:
        arr = np.ascontiguousarray(value, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise ParameterError(f"{name}: not a numeric array ({exc})", parameter=name) from None
    if ndim is not None and arr.ndim != ndim:
        raise ParameterError(f"{name}: expected {ndim}-D, got shape {arr.shape}", parameter=name)
    if cols is not None and (arr.ndim != 2 or arr.shape[1] != cols):
        raise ParameterError(f"{name}: expected shape (N, {cols}), got {arr.shape}", parameter=name)
    return arr


def _vec3(name: str, value) -> tuple:
    arr = _f64(name, value).reshape(-1)
    if arr.shape != (3,):
        raise ParameterError(f"{name}: expected 3 numbers, got {arr.size}", parameter=name)
    return tuple(float(v) for v in arr)


def _vec2(name: str, value) -> tuple:
    arr = _f64(name, value).reshape(-1)
    if arr.shape not in ((2,), (3,)):
        raise ParameterError(f"{name}: expected a horizontal direction (2 numbers)", parameter=name)
    return float(arr[0]), float(arr[1])


def _points(name: str, value) -> np.ndarray:
    arr = np.ascontiguousarray(value, dtype=np.float32)
    if arr.ndim != 2 or arr.shape[1] != 3:
        raise ParameterError(f"{name}: expected shape (N, 3), got {arr.shape}", parameter=name)
    return arr


def uniform_phases(frame_count: int = 101) -> np.ndarray:
    """0, 1/(n-1), ..., 1 (n = frame_count >= 2)."""
    if int(frame_count) < 2:
        raise ParameterError("frame_count: needs at least 2 phases", parameter="frame_count")
    phases = np.linspace(0.0, 1.0, int(frame_count))
    phases[-1] = 1.0
    return phases


def fit_cubic_spline(knots, values, start_slope: Optional[float] = None,
                     end_slope: Optional[float] = None):
    """Cubic spline through (knots, values); a given end slope clamps that end, None = natural.

    Returns a callable ``CubicSpline``: ``s(xs, order=0)`` -> S, S' or S'' at xs.
    """
    return _native().fit_cubic_spline(_f64("knots", knots, 1), _f64("values", values, 1),
                                      start_slope, end_slope)


def adapt_to_terrain(phases, pelvis, ankle, terrain_height: float, *,
                     ankle_start_velocity: float = 0.0,
                     ankle_end_velocity: Optional[float] = None,
                     forward: Sequence[float] = (0.0, 1.0)) -> dict:
    """A9, Eqs. 2-5: adapt f_P (pelvis, (N, 3)) and f_A (swing ankle, (N, 3)) to h_t (metres).

    ``forward`` is the step's locomotion direction in plan (the paper's y axis);
    ``ankle_end_velocity`` None means v_A2 = h_t (the paper). Returns pelvis, ankle
    ((N, 3)), pelvis_remapped_phase, ankle_remapped_phase (phi'), pelvis_rise (g_P(1)),
    clamped_phases.
    """
    v2 = math.nan if ankle_end_velocity is None else float(ankle_end_velocity)
    return _native().adapt_to_terrain(_f64("phases", phases, 1), _f64("pelvis", pelvis, cols=3),
                                      _f64("ankle", ankle, cols=3), float(terrain_height),
                                      float(ankle_start_velocity), v2, _vec2("forward", forward))


def interpolate_elevation_angles(phases, stance_flat, swing_flat, stance_current: float,
                                 swing_current: float, *, on_stairs: bool = False,
                                 velocity_window: float = 0.1, min_search_begin: float = 0.1,
                                 min_search_end: float = 0.5, swing_knot: float = 0.6,
                                 stairs_contact_angle_deg: float = 90.0) -> dict:
    """A10: stance and swing foot elevation angles (radians) by the section's cubic splines.

    Returns stance, swing ((N,) at ``phases``), phi_min, the four end velocities and the
    two splines (callable on other phases).
    """
    return _native().interpolate_elevation_angles(
        _f64("phases", phases, 1), _f64("stance_flat", stance_flat, 1),
        _f64("swing_flat", swing_flat, 1), float(stance_current), float(swing_current),
        bool(on_stairs), float(velocity_window), float(min_search_begin), float(min_search_end),
        float(swing_knot), float(stairs_contact_angle_deg))


def interpolate_stance_angles(phases, reference, start_angles=None, end_angles=None, *,
                              clamped_ends: bool = True, velocity_window: float = 0.1,
                              reference_phases: Sequence[float] = (0.4, 0.5, 0.6)) -> dict:
    """A8: stance-leg angles (N, J) by spline through the reference (N, J) at 0.4/0.5/0.6.

    start_angles / end_angles (J,): the DHM's current angles and the target posture F_t;
    None uses the reference's own at phi = 0 / 1.
    """
    ref = _f64("reference", reference)
    if ref.ndim == 1:
        ref = ref.reshape(-1, 1)
    if ref.ndim != 2:
        raise ParameterError("reference: expected shape (N, J)", parameter="reference")
    start = None if start_angles is None else _f64("start_angles", start_angles).reshape(-1)
    end = None if end_angles is None else _f64("end_angles", end_angles).reshape(-1)
    rp = tuple(float(v) for v in reference_phases)
    if len(rp) != 3:
        raise ParameterError("reference_phases: expected 3 phases", parameter="reference_phases")
    return _native().interpolate_stance_angles(_f64("phases", phases, 1), ref, start, end,
                                               bool(clamped_ends), float(velocity_window), rp)


def avoid_nosings(phases, ankle_height, toe, nosings, *, clearance: float = 0.0,
                  start_velocity: float = 0.0, end_velocity: Optional[float] = None,
                  forward: Sequence[float] = (0.0, 1.0)) -> dict:
    """A11: raise the swing ankle height z'_A (N,) so the toe (N, 3) clears the nosings (M, 3).

    Returns ankle_height (z''_A), crossings (list of dicts: nosing, phase, toe_height,
    depth), corrected, end_velocity (v1 used), min_clearance_before/after (metres).
    """
    n = _f64("nosings", nosings)
    if n.size == 0:
        n = np.zeros((0, 3))
    if n.ndim != 2 or n.shape[1] != 3:
        raise ParameterError(f"nosings: expected shape (M, 3), got {n.shape}", parameter="nosings")
    v1 = math.nan if end_velocity is None else float(end_velocity)
    return _native().avoid_nosings(_f64("phases", phases, 1), _f64("ankle_height", ankle_height, 1),
                                   _f64("toe", toe, cols=3), n, float(clearance),
                                   float(start_velocity), v1, _vec2("forward", forward))


def _frames(name: str, value, n: Optional[int], cols: int) -> np.ndarray:
    arr = _f64(name, value)
    if cols == 9 and arr.shape == (3, 3):
        arr = arr.reshape(1, 9)
    elif cols == 9 and arr.ndim == 3 and arr.shape[1:] == (3, 3):
        arr = arr.reshape(-1, 9)
    elif arr.ndim == 1 and arr.shape == (cols,):
        arr = arr.reshape(1, cols)
    if arr.ndim != 2 or arr.shape[1] != cols:
        raise ParameterError(f"{name}: expected shape (N, {cols}), got {arr.shape}", parameter=name)
    if n is not None and arr.shape[0] == 1 and n > 1:
        arr = np.ascontiguousarray(np.repeat(arr, n, axis=0))
    return arr


def solve_leg_ik(hips, pelvis, targets, internal_rotation, thigh_length: float,
                 shank_length: float, side: str = "right", *,
                 hip_flexion_deg: Sequence[float] = (-30.0, 125.0),
                 hip_adduction_deg: Sequence[float] = (-45.0, 30.0),
                 hip_internal_rotation_deg: Sequence[float] = (-45.0, 45.0),
                 knee_flexion_deg: Sequence[float] = (0.0, 150.0),
                 tolerance: float = 1e-6) -> dict:
    """A12: analytic leg IK for N frames (see leg_ik.hpp for the leg model).

    hips (N, 3) hip centres; pelvis (N, 3, 3) pelvis frames (columns right, forward, up);
    targets (N, 3) ankle targets; internal_rotation scalar or (N,) radians. A single
    hip/pelvis is broadcast over the targets. ROM limits are (min, max) degrees.
    Returns angles (N, 4: hip flexion, adduction, internal rotation, knee flexion,
    radians), knee, ankle (N, 3 achieved), reached, out_of_reach (bool), distance_short
    (metres), clamped (bit flags 1 flexion, 2 adduction, 4 rotation, 8 knee).
    """
    t = _frames("targets", targets, None, 3)
    n = t.shape[0]
    h = _frames("hips", hips, n, 3)
    p = _frames("pelvis", pelvis, n, 9)
    r = _f64("internal_rotation", internal_rotation).reshape(-1)
    if r.size == 1 and n > 1:
        r = np.full(n, float(r[0]))
    rom = tuple(float(v) for pair in (hip_flexion_deg, hip_adduction_deg,
                                      hip_internal_rotation_deg, knee_flexion_deg) for v in pair)
    if len(rom) != 8:
        raise ParameterError("rom: each limit is a (min, max) pair of degrees", parameter="rom")
    return _native().solve_leg_ik(h, p, t, np.ascontiguousarray(r), float(thigh_length),
                                  float(shank_length), str(side), rom, float(tolerance))


def leg_forward_kinematics(hips, pelvis, angles, thigh_length: float, shank_length: float,
                           side: str = "right") -> dict:
    """Knee and ankle positions (N, 3) of the leg model for angles (N, 4) (radians)."""
    a = _frames("angles", angles, None, 4)
    n = a.shape[0]
    return _native().leg_forward_kinematics(_frames("hips", hips, n, 3),
                                            _frames("pelvis", pelvis, n, 9), a,
                                            float(thigh_length), float(shank_length), str(side))


def ankle_dorsiflexion_for_elevation(shank, elevation: float, hint: float = 0.0) -> dict:
    """A10 -> A12: dorsiflexion (radians) that gives the foot the elevation angle (radians).

    shank: (3, 3) world rotation of the shank (columns x, y, z); the root nearest ``hint``
    is taken. Returns dorsiflexion, elevation (achieved), reached.
    """
    return _native().ankle_dorsiflexion_for_elevation(_f64("shank", shank, cols=3),
                                                      float(elevation), float(hint))


def solve_ccd_ik(offsets, axes, min_angles, max_angles, initial_angles, target, *,
                 base_position=(0.0, 0.0, 0.0), base_rotation=None, end_offset=(0.0, 0.0, 0.0),
                 max_iterations: int = 200, tolerance: float = 0.001,
                 max_step_deg: float = 30.0) -> dict:
    """A8: CCD IK over a serial chain of J revolute joints with ROM limits (radians).

    offsets (J, 3): joint origins in the parent's frame; axes (J, 3) unit axes in the
    joint frames. Returns angles (J,), end_position, error (m), iterations, converged,
    initial_clamped.
    """
    rot = None if base_rotation is None else _f64("base_rotation", base_rotation, cols=3)
    return _native().solve_ccd_ik(
        _f64("offsets", offsets, cols=3), _f64("axes", axes, cols=3),
        _f64("min_angles", min_angles, 1), _f64("max_angles", max_angles, 1),
        _f64("initial_angles", initial_angles, 1), _vec3("target", target),
        _vec3("base_position", base_position), rot, _vec3("end_offset", end_offset),
        int(max_iterations), float(tolerance), float(max_step_deg))


def fit_contact_plane(walk_surface, query, *, radius: float = 0.10, height_band: float = 0.10,
                      min_points: int = 3) -> dict:
    """A12: least-squares plane of the walk-surface points (N, 3) within radius of query."""
    return _native().fit_contact_plane(_points("walk_surface", walk_surface), _vec3("query", query),
                                       float(radius), float(height_band), int(min_points))


def update_contact_point(contact, toe, plane: dict, *, tolerance: float = 0.0) -> dict:
    """A12: p_c = toe when the toe is below the plane (a fit_contact_plane result)."""
    return _native().update_contact_point(_vec3("contact", contact), _vec3("toe", toe),
                                          _vec3("plane_point", plane["point"]),
                                          _vec3("plane_normal", plane["normal"]),
                                          bool(plane["found"]), float(tolerance))


def locomotion_target(trajectory, pelvis, from_index: int = 0, *, lookahead: int = 2) -> dict:
    """A7: subgoal x_t = s_{k+2} of the trajectory S^O (K, 3) and the locomotion vector v."""
    if int(from_index) < 0 or int(lookahead) < 1:
        raise ParameterError("from_index/lookahead: must be >= 0 / >= 1", parameter="lookahead")
    return _native().locomotion_target(_f64("trajectory", trajectory, cols=3),
                                       _vec3("pelvis", pelvis), int(from_index), int(lookahead))


def find_flat_footprint(walk_surface, heel, direction, stride: float, *, radius: float = 0.08,
                        height_below: float = 0.25, height_above: float = 0.25,
                        link_distance: float = 0.03, min_points: int = 1) -> dict:
    """A7 (flat, sloping, bumpy): footprint x_f in C_F at stride w ahead of the heel."""
    return _native().find_flat_footprint(_points("walk_surface", walk_surface), _vec3("heel", heel),
                                         _vec3("direction", direction), float(stride),
                                         float(radius), float(height_below), float(height_above),
                                         float(link_distance), int(min_points))


def find_stair_footprint(heel, direction, stride: float, nosing_point, into_tread, *,
                         foot_length: float = 0.26, on_tread_fraction: float = 0.75,
                         min_crossing_cos: float = 0.2) -> dict:
    """A7 (stairs): heel x_f so that on_tread_fraction of the foot length lies on the tread."""
    return _native().find_stair_footprint(_vec3("heel", heel), _vec3("direction", direction),
                                          float(stride), _vec3("nosing_point", nosing_point),
                                          _vec3("into_tread", into_tread), float(foot_length),
                                          float(on_tread_fraction), float(min_crossing_cos))


def synthesise_step(analysis, terrain_height: float = 0.0, *, step: Optional[int] = None,
                    remap_reference_height: bool = False, ik_tolerance: float = 1e-6,
                    heel_rise: bool = True, keep_stance_elevation: bool = True,
                    max_heel_rise_deg: float = 60.0) -> dict:
    """One step on flat or sloped ground from a reference gait analysis (A9 + A12).

    ``analysis``: an :func:`asiswalk.analyse_gait` result; ``step``: index into its
    steps (default: its reference step); ``terrain_height``: h_t in metres (a ramp of
    angle a: step length * tan(a)). Returns dofs (N, 41), pelvis, swing_ankle,
    stance_ankle ((N, 3) world), reached ((N, 2) stance, swing), unreached_frames,
    clamped_frames, heel_rise_frames, max_ankle_error (m). ``heel_rise``: the stance foot
    turns about its toe where the stance leg would fall short; ``keep_stance_elevation``:
    the stance ankle angle keeps the foot's reference elevation angle. See
    native/asiswalk/gait/synth_step.hpp.
    """
    steps = analysis.steps
    index = analysis.reference_step if step is None else int(step)
    if not 0 <= index < len(steps):
        raise ParameterError(f"step: {index} is not a step of the analysis ({len(steps)} steps)",
                             parameter="step")
    dhm = analysis.motion.body._d
    return _native().synthesise_step(dhm, steps[index], _f64("phases", analysis.phases, 1),
                                     float(terrain_height), bool(remap_reference_height),
                                     float(ik_tolerance), bool(heel_rise),
                                     bool(keep_stance_elevation), float(max_heel_rise_deg))
