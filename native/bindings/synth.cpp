// Bindings for the gait-synthesis building blocks of method §4.3 (A7-A12),
// native/asiswalk/gait/{cubic_spline,terrain_adaptation,elevation_angles,
// nosing_avoidance,leg_ik,ccd_ik,footprint,stance_interpolation,contact_plane}.hpp.
// Arrays arrive as exact-dtype C-contiguous numpy arrays (the Python layer,
// asiswalk.core.gait_synthesis_steps, converts); results are dicts of numpy arrays.
#include <pybind11/stl.h>

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <limits>
#include <optional>

#include "arrays.hpp"
#include "asiswalk/gait/ccd_ik.hpp"
#include "asiswalk/gait/contact_plane.hpp"
#include "asiswalk/gait/cubic_spline.hpp"
#include "asiswalk/gait/elevation_angles.hpp"
#include "asiswalk/gait/footprint.hpp"
#include "asiswalk/gait/leg_ik.hpp"
#include "asiswalk/gait/nosing_avoidance.hpp"
#include "asiswalk/gait/stance_interpolation.hpp"
#include "asiswalk/gait/synth_step.hpp"
#include "asiswalk/gait/terrain_adaptation.hpp"
#include "bindings.hpp"

namespace asiswalk::bindings {

namespace py = pybind11;
using namespace asiswalk::gait;

namespace {

using Vec3 = std::array<double, 3>;
const double kNaN = std::numeric_limits<double>::quiet_NaN();

Eigen::Vector3d ev(const Vec3& v) { return {v[0], v[1], v[2]}; }
py::array_t<double> pv(const Eigen::Vector3d& v) {
  return to_numpy(std::vector<double>{v.x(), v.y(), v.z()}, {3});
}

ConstDoubles doubles(const py::handle& obj, const char* name) {
  auto v = view_rows<double>(obj, 0, name);
  return {v.data, v.rows};
}
ConstDoubles rows(const py::handle& obj, std::size_t cols, const char* name, std::size_t* n) {
  auto v = view_rows<double>(obj, cols, name);
  *n = v.rows;
  return {v.data, v.rows * cols};
}
ConstPoints points(const py::handle& obj, const char* name) {
  auto v = view_rows<float>(obj, 3, name);
  return {v.data, v.rows};
}
py::array_t<double> arr(std::vector<double>&& v, std::vector<py::ssize_t> shape) {
  return to_numpy(std::move(v), std::move(shape));
}
py::array_t<double> arr1(std::vector<double>&& v) {
  const auto n = static_cast<py::ssize_t>(v.size());
  return to_numpy(std::move(v), {n});
}

CubicSplineOptions spline_ends(std::optional<double> start, std::optional<double> end) {
  CubicSplineOptions o;
  if (start) o.start = SplineEnd::clamped(*start);
  if (end) o.end = SplineEnd::clamped(*end);
  return o;
}

py::dict leg_pose_dict(const std::vector<double>& knee, const std::vector<double>& ankle,
                       py::ssize_t n) {
  py::dict d;
  d["knee"] = arr(std::vector<double>(knee), {n, 3});
  d["ankle"] = arr(std::vector<double>(ankle), {n, 3});
  return d;
}

}  // namespace

void bind_synth(py::module_& m) {
  // --- cubic spline -------------------------------------------------------
  py::class_<CubicSpline>(m, "CubicSpline",
                          "Interpolating cubic spline (gait/cubic_spline.hpp); call it on phases.")
      .def_property_readonly("knots", [](const CubicSpline& s) { return arr1(std::vector<double>(s.knots)); })
      .def_property_readonly("coefficients", [](const CubicSpline& s) {
        return arr(std::vector<double>(s.coefficients),
                   {static_cast<py::ssize_t>(s.knots.size() - 1), 4});
      })
      .def("__call__", [](const CubicSpline& s, py::handle xs, int order) {
        auto x = doubles(xs, "xs");
        std::vector<double> out(x.size);
        evaluate_cubic_spline(s, x, out.data(), order);
        return arr1(std::move(out));
      }, py::arg("xs"), py::arg("order") = 0,
         "S (order 0), S' (1) or S'' (2) at the float64 array xs.");
  m.def("fit_cubic_spline", [](py::handle knots, py::handle values, std::optional<double> start_slope,
                               std::optional<double> end_slope) {
    return fit_cubic_spline(doubles(knots, "knots"), doubles(values, "values"),
                            spline_ends(start_slope, end_slope));
  }, py::arg("knots"), py::arg("values"), py::arg("start_slope") = py::none(),
     py::arg("end_slope") = py::none(),
     "Cubic spline through (knots, values); an end slope given = clamped end, None = natural.");

  // --- A9 -------------------------------------------------------------------
  m.def("adapt_to_terrain", [](py::handle phases, py::handle pelvis, py::handle ankle,
                               double terrain_height, double ankle_start_velocity,
                               double ankle_end_velocity, std::array<double, 2> forward) {
    std::size_t np = 0, na = 0;
    auto ph = doubles(phases, "phases");
    auto p = rows(pelvis, 3, "pelvis", &np);
    auto a = rows(ankle, 3, "ankle", &na);
    TerrainAdaptationOptions o;
    o.ankle_start_velocity = ankle_start_velocity;
    o.ankle_end_velocity = ankle_end_velocity;
    o.forward = forward;
    auto r = adapt_to_terrain(ph, p, a, terrain_height, o);
    const auto n = static_cast<py::ssize_t>(ph.size);
    py::dict d;
    d["pelvis"] = arr(std::move(r.pelvis), {n, 3});
    d["ankle"] = arr(std::move(r.ankle), {n, 3});
    d["pelvis_remapped_phase"] = arr1(std::move(r.pelvis_remapped_phase));
    d["ankle_remapped_phase"] = arr1(std::move(r.ankle_remapped_phase));
    d["pelvis_rise"] = r.pelvis_rise;
    d["clamped_phases"] = r.clamped_phases;
    return d;
  }, py::arg("phases"), py::arg("pelvis"), py::arg("ankle"), py::arg("terrain_height"),
     py::arg("ankle_start_velocity") = 0.0, py::arg("ankle_end_velocity") = kNaN,
     py::arg("forward") = std::array<double, 2>{0.0, 1.0},
     "A9, Eqs. 2-5: f'_P and f'_A for terrain height change h_t (see terrain_adaptation.hpp).");

  // --- A10 ------------------------------------------------------------------
  m.def("interpolate_elevation_angles", [](py::handle phases, py::handle stance_flat,
                                           py::handle swing_flat, double stance_current,
                                           double swing_current, bool on_stairs,
                                           double velocity_window, double min_search_begin,
                                           double min_search_end, double swing_knot,
                                           double stairs_contact_angle_deg) {
    ElevationAngleOptions o;
    o.on_stairs = on_stairs;
    o.velocity_window = velocity_window;
    o.min_search_begin = min_search_begin;
    o.min_search_end = min_search_end;
    o.swing_knot = swing_knot;
    o.stairs_contact_angle_deg = stairs_contact_angle_deg;
    auto r = interpolate_elevation_angles(doubles(phases, "phases"), doubles(stance_flat, "stance_flat"),
                                          doubles(swing_flat, "swing_flat"), stance_current,
                                          swing_current, o);
    py::dict d;
    d["stance"] = arr1(std::move(r.stance));
    d["swing"] = arr1(std::move(r.swing));
    d["phi_min"] = r.phi_min;
    d["stance_start_velocity"] = r.stance_start_velocity;
    d["stance_end_velocity"] = r.stance_end_velocity;
    d["swing_start_velocity"] = r.swing_start_velocity;
    d["swing_end_velocity"] = r.swing_end_velocity;
    d["stance_spline"] = r.stance_spline;
    d["swing_spline"] = r.swing_spline;
    return d;
  }, py::arg("phases"), py::arg("stance_flat"), py::arg("swing_flat"), py::arg("stance_current"),
     py::arg("swing_current"), py::arg("on_stairs") = false, py::arg("velocity_window") = 0.1,
     py::arg("min_search_begin") = 0.1, py::arg("min_search_end") = 0.5,
     py::arg("swing_knot") = 0.6, py::arg("stairs_contact_angle_deg") = 90.0,
     "A10: stance/swing foot elevation angles by cubic splines (see elevation_angles.hpp).");

  // --- A8 stance ------------------------------------------------------------
  m.def("interpolate_stance_angles", [](py::handle phases, py::handle reference, py::object start,
                                        py::object end, bool clamped_ends, double velocity_window,
                                        std::array<double, 3> reference_phases) {
    auto ref = py::reinterpret_borrow<py::array>(reference);
    if (!py::isinstance<py::array>(reference) || ref.ndim() != 2)
      throw ParameterError("reference", "expected a (N, J) float64 array");
    const std::size_t j = static_cast<std::size_t>(ref.shape(1));
    std::size_t n = 0;
    auto rv = rows(reference, j, "reference", &n);
    ConstDoubles s = start.is_none() ? ConstDoubles{} : doubles(start, "start_angles");
    ConstDoubles e = end.is_none() ? ConstDoubles{} : doubles(end, "end_angles");
    StanceInterpolationOptions o;
    o.clamped_ends = clamped_ends;
    o.velocity_window = velocity_window;
    o.reference_phases = reference_phases;
    auto r = interpolate_stance_angles(doubles(phases, "phases"), rv, j, s, e, o);
    py::dict d;
    d["angles"] = arr(std::move(r.angles), {static_cast<py::ssize_t>(n), static_cast<py::ssize_t>(j)});
    d["start_velocity"] = arr1(std::move(r.start_velocity));
    d["end_velocity"] = arr1(std::move(r.end_velocity));
    return d;
  }, py::arg("phases"), py::arg("reference"), py::arg("start_angles") = py::none(),
     py::arg("end_angles") = py::none(), py::arg("clamped_ends") = true,
     py::arg("velocity_window") = 0.1,
     py::arg("reference_phases") = std::array<double, 3>{0.4, 0.5, 0.6},
     "A8: stance-leg angles by cubic spline through the reference at 0.4/0.5/0.6.");

  // --- A11 ------------------------------------------------------------------
  m.def("avoid_nosings", [](py::handle phases, py::handle ankle_height, py::handle toe,
                            py::handle nosings, double clearance, double start_velocity,
                            double end_velocity, std::array<double, 2> forward) {
    std::size_t nt = 0, nn = 0;
    NosingAvoidanceOptions o;
    o.clearance = clearance;
    o.start_velocity = start_velocity;
    o.end_velocity = end_velocity;
    o.forward = forward;
    auto r = avoid_nosings(doubles(phases, "phases"), doubles(ankle_height, "ankle_height"),
                           rows(toe, 3, "toe", &nt), rows(nosings, 3, "nosings", &nn), o);
    py::list crossings;
    for (const auto& c : r.crossings) {
      py::dict x;
      x["nosing"] = c.nosing;
      x["phase"] = c.phase;
      x["toe_height"] = c.toe_height;
      x["depth"] = c.depth;
      crossings.append(x);
    }
    py::dict d;
    d["ankle_height"] = arr1(std::move(r.ankle_height));
    d["crossings"] = crossings;
    d["corrected"] = r.corrected;
    d["end_velocity"] = r.end_velocity;
    d["min_clearance_before"] = r.min_clearance_before;
    d["min_clearance_after"] = r.min_clearance_after;
    return d;
  }, py::arg("phases"), py::arg("ankle_height"), py::arg("toe"), py::arg("nosings"),
     py::arg("clearance") = 0.0, py::arg("start_velocity") = 0.0, py::arg("end_velocity") = kNaN,
     py::arg("forward") = std::array<double, 2>{0.0, 1.0},
     "A11: collision-free swing ankle height z''_A (see nosing_avoidance.hpp).");

  // --- A12 leg IK (batched over frames) -------------------------------------
  m.def("solve_leg_ik", [](py::handle hips, py::handle pelvis, py::handle targets,
                           py::handle internal_rotation, double thigh_length, double shank_length,
                           const std::string& side, std::array<double, 8> rom_deg,
                           double tolerance) {
    std::size_t nh = 0, np = 0, nt = 0;
    auto h = rows(hips, 3, "hips", &nh);
    auto p = rows(pelvis, 9, "pelvis", &np);
    auto t = rows(targets, 3, "targets", &nt);
    auto ir = doubles(internal_rotation, "internal_rotation");
    if (np != nh || nt != nh || ir.size != nh)
      throw ParameterError("targets", "hips, pelvis, targets and internal_rotation need the same N");
    if (side != "left" && side != "right") throw ParameterError("side", "must be 'left' or 'right'");
    LegGeometry g{thigh_length, shank_length, side == "left" ? LegSide::Left : LegSide::Right};
    LegIkOptions o;
    o.hip_flexion_min_deg = rom_deg[0]; o.hip_flexion_max_deg = rom_deg[1];
    o.hip_adduction_min_deg = rom_deg[2]; o.hip_adduction_max_deg = rom_deg[3];
    o.hip_internal_rotation_min_deg = rom_deg[4]; o.hip_internal_rotation_max_deg = rom_deg[5];
    o.knee_flexion_min_deg = rom_deg[6]; o.knee_flexion_max_deg = rom_deg[7];
    o.tolerance = tolerance;
    std::vector<double> angles(4 * nh), knee(3 * nh), ankle(3 * nh), short_by(nh);
    std::vector<std::uint8_t> reached(nh), out_of_reach(nh);
    std::vector<std::int32_t> clamped(nh);
    for (std::size_t i = 0; i < nh; ++i) {
      Eigen::Matrix3d R;
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) R(a, b) = p[9 * i + 3 * a + b];
      auto r = solve_leg_ik(Eigen::Vector3d(h[3 * i], h[3 * i + 1], h[3 * i + 2]), R,
                            Eigen::Vector3d(t[3 * i], t[3 * i + 1], t[3 * i + 2]), ir[i], g, o);
      angles[4 * i] = r.angles.hip_flexion;
      angles[4 * i + 1] = r.angles.hip_adduction;
      angles[4 * i + 2] = r.angles.hip_internal_rotation;
      angles[4 * i + 3] = r.angles.knee_flexion;
      for (int c = 0; c < 3; ++c) {
        knee[3 * i + c] = r.pose.knee[c];
        ankle[3 * i + c] = r.pose.ankle[c];
      }
      short_by[i] = r.distance_short;
      reached[i] = r.reached;
      out_of_reach[i] = r.out_of_reach;
      clamped[i] = static_cast<std::int32_t>(r.clamped);
    }
    const auto n = static_cast<py::ssize_t>(nh);
    py::dict d = leg_pose_dict(knee, ankle, n);
    d["angles"] = arr(std::move(angles), {n, 4});
    d["distance_short"] = arr1(std::move(short_by));
    d["reached"] = to_numpy(std::move(reached), {n}).attr("astype")("bool");
    d["out_of_reach"] = to_numpy(std::move(out_of_reach), {n}).attr("astype")("bool");
    d["clamped"] = to_numpy(std::move(clamped), {n});
    return d;
  }, py::arg("hips"), py::arg("pelvis"), py::arg("targets"), py::arg("internal_rotation"),
     py::arg("thigh_length"), py::arg("shank_length"), py::arg("side"), py::arg("rom_deg"),
     py::arg("tolerance") = 1e-6,
     "A12: analytic leg IK per frame; angles columns: hip flexion, adduction, internal "
     "rotation, knee flexion (radians). rom_deg: min/max pairs in that order (degrees).");
  m.def("leg_forward_kinematics", [](py::handle hips, py::handle pelvis, py::handle angles,
                                     double thigh_length, double shank_length,
                                     const std::string& side) {
    std::size_t nh = 0, np = 0, na = 0;
    auto h = rows(hips, 3, "hips", &nh);
    auto p = rows(pelvis, 9, "pelvis", &np);
    auto q = rows(angles, 4, "angles", &na);
    if (np != nh || na != nh) throw ParameterError("angles", "hips, pelvis and angles need the same N");
    if (side != "left" && side != "right") throw ParameterError("side", "must be 'left' or 'right'");
    if (!(thigh_length > 0.0) || !(shank_length > 0.0))
      throw ParameterError("thigh_length", "leg lengths must be > 0");
    LegGeometry g{thigh_length, shank_length, side == "left" ? LegSide::Left : LegSide::Right};
    std::vector<double> knee(3 * nh), ankle(3 * nh);
    for (std::size_t i = 0; i < nh; ++i) {
      Eigen::Matrix3d R;
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) R(a, b) = p[9 * i + 3 * a + b];
      auto r = leg_forward_kinematics(Eigen::Vector3d(h[3 * i], h[3 * i + 1], h[3 * i + 2]), R,
                                      {q[4 * i], q[4 * i + 1], q[4 * i + 2], q[4 * i + 3]}, g);
      for (int c = 0; c < 3; ++c) {
        knee[3 * i + c] = r.knee[c];
        ankle[3 * i + c] = r.ankle[c];
      }
    }
    return leg_pose_dict(knee, ankle, static_cast<py::ssize_t>(nh));
  }, py::arg("hips"), py::arg("pelvis"), py::arg("angles"), py::arg("thigh_length"),
     py::arg("shank_length"), py::arg("side"), "Forward kinematics of the leg model of solve_leg_ik.");

  m.def("ankle_dorsiflexion_for_elevation", [](py::handle shank, double elevation, double hint) {
    std::size_t nr = 0;
    auto v = rows(shank, 3, "shank", &nr);
    if (nr != 3) throw ParameterError("shank", "expected shape (3, 3)");
    Eigen::Matrix3d S;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) S(a, b) = v[3 * a + b];
    auto r = ankle_dorsiflexion_for_elevation(S, elevation, hint);
    py::dict d;
    d["dorsiflexion"] = r.dorsiflexion;
    d["elevation"] = r.elevation;
    d["reached"] = r.reached;
    return d;
  }, py::arg("shank"), py::arg("elevation"), py::arg("hint") = 0.0,
     "A10->A12: ankle dorsiflexion (radians) giving the foot the elevation angle (radians).");

  // --- A8 CCD IK -------------------------------------------------------------
  m.def("solve_ccd_ik", [](py::handle offsets, py::handle axes, py::handle min_angles,
                           py::handle max_angles, py::handle initial_angles, Vec3 target,
                           Vec3 base_position, py::object base_rotation, Vec3 end_offset,
                           std::size_t max_iterations, double tolerance, double max_step_deg) {
    std::size_t no = 0, na = 0;
    auto off = rows(offsets, 3, "offsets", &no);
    auto ax = rows(axes, 3, "axes", &na);
    auto lo = doubles(min_angles, "min_angles");
    auto hi = doubles(max_angles, "max_angles");
    if (na != no || lo.size != no || hi.size != no)
      throw ParameterError("axes", "offsets, axes, min_angles and max_angles need the same J");
    CcdChain c;
    c.base_position = ev(base_position);
    if (!base_rotation.is_none()) {
      std::size_t nr = 0;
      auto br = rows(base_rotation, 3, "base_rotation", &nr);
      if (nr != 3) throw ParameterError("base_rotation", "expected shape (3, 3)");
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) c.base_rotation(a, b) = br[3 * a + b];
    }
    c.end_offset = ev(end_offset);
    for (std::size_t i = 0; i < no; ++i) {
      CcdJoint j;
      j.offset = Eigen::Vector3d(off[3 * i], off[3 * i + 1], off[3 * i + 2]);
      j.axis = Eigen::Vector3d(ax[3 * i], ax[3 * i + 1], ax[3 * i + 2]);
      j.min_angle = lo[i];
      j.max_angle = hi[i];
      c.joints.push_back(j);
    }
    CcdIkOptions o;
    o.max_iterations = max_iterations;
    o.tolerance = tolerance;
    o.max_step_deg = max_step_deg;
    auto r = solve_ccd_ik(c, doubles(initial_angles, "initial_angles"), ev(target), o);
    py::dict d;
    d["angles"] = arr1(std::move(r.angles));
    d["end_position"] = pv(r.end_position);
    d["error"] = r.error;
    d["iterations"] = r.iterations;
    d["converged"] = r.converged;
    d["initial_clamped"] = r.initial_clamped;
    return d;
  }, py::arg("offsets"), py::arg("axes"), py::arg("min_angles"), py::arg("max_angles"),
     py::arg("initial_angles"), py::arg("target"), py::arg("base_position") = Vec3{0, 0, 0},
     py::arg("base_rotation") = py::none(), py::arg("end_offset") = Vec3{0, 0, 0},
     py::arg("max_iterations") = 200, py::arg("tolerance") = 0.001, py::arg("max_step_deg") = 30.0,
     "A8: CCD IK over a serial chain with ROM limits (see ccd_ik.hpp).");

  // --- A12 contact plane -------------------------------------------------------
  m.def("fit_contact_plane", [](py::handle walk_surface, Vec3 query, double radius,
                                double height_band, std::size_t min_points) {
    ContactPlaneOptions o;
    o.radius = radius;
    o.height_band = height_band;
    o.min_points = min_points;
    auto p = fit_contact_plane(points(walk_surface, "walk_surface"), ev(query), o);
    py::dict d;
    d["found"] = p.found;
    d["point"] = pv(p.point);
    d["normal"] = pv(p.normal);
    d["point_count"] = p.point_count;
    d["rms_residual"] = p.rms_residual;
    d["slope_deg"] = p.slope_deg;
    return d;
  }, py::arg("walk_surface"), py::arg("query"), py::arg("radius") = 0.10,
     py::arg("height_band") = 0.10, py::arg("min_points") = 3,
     "A12: least-squares local plane P of the walk-surface points near query.");
  m.def("update_contact_point", [](Vec3 contact, Vec3 toe, Vec3 plane_point, Vec3 plane_normal,
                                   bool plane_found, double tolerance) {
    ContactPlane p;
    p.found = plane_found;
    p.point = ev(plane_point);
    p.normal = ev(plane_normal);
    if (plane_found) {
      if (!p.normal.allFinite() || p.normal.norm() < 1e-12)
        throw ParameterError("plane_normal", "must be a finite non-zero vector");
      p.normal.normalize();
    }
    ContactTransitionOptions o;
    o.tolerance = tolerance;
    auto r = update_contact_point(ev(contact), ev(toe), p, o);
    py::dict d;
    d["contact"] = pv(r.contact);
    d["switched_to_toe"] = r.switched_to_toe;
    d["toe_height"] = r.toe_height;
    return d;
  }, py::arg("contact"), py::arg("toe"), py::arg("plane_point"), py::arg("plane_normal"),
     py::arg("plane_found") = true, py::arg("tolerance") = 0.0,
     "A12: heel-to-toe transition: p_c = toe when the toe is below the plane.");

  // --- one step on flat / sloped ground (synth_step.hpp) -------------------------
  m.def("synthesise_step", [](const body::Dhm& dhm, const GaitStep& step, py::handle phases,
                              double terrain_height, bool remap_reference_height,
                              double ik_tolerance, bool heel_rise, bool keep_stance_elevation,
                              double max_heel_rise_deg) {
    auto ph = doubles(phases, "phases");
    SynthStepOptions o;
    o.heel_rise = heel_rise;
    o.keep_stance_elevation = keep_stance_elevation;
    o.max_heel_rise_deg = max_heel_rise_deg;
    o.terrain_height = terrain_height;
    o.remap_reference_height = remap_reference_height;
    o.ik_tolerance = ik_tolerance;
    SynthStepResult r;
    {
      py::gil_scoped_release release;
      r = synthesise_step(dhm, step, std::vector<double>(ph.data, ph.data + ph.size), o);
    }
    const auto n = static_cast<py::ssize_t>(ph.size);
    py::dict d;
    d["dofs"] = arr(std::move(r.dofs), {n, static_cast<py::ssize_t>(body::kDhmDofCount)});
    d["pelvis"] = arr(std::move(r.pelvis), {n, 3});
    d["swing_ankle"] = arr(std::move(r.swing_ankle), {n, 3});
    d["stance_ankle"] = arr(std::move(r.stance_ankle), {n, 3});
    d["reached"] = to_numpy(std::move(r.reached), {n, 2}).attr("astype")("bool");
    d["unreached_frames"] = r.unreached_frames;
    d["clamped_frames"] = r.clamped_frames;
    d["max_ankle_error"] = r.max_ankle_error;
    d["heel_rise_frames"] = r.heel_rise_frames;
    return d;
  }, py::arg("dhm"), py::arg("step"), py::arg("phases"), py::arg("terrain_height") = 0.0,
     py::arg("remap_reference_height") = false, py::arg("ik_tolerance") = 1e-6,
     py::arg("heel_rise") = true, py::arg("keep_stance_elevation") = true,
     py::arg("max_heel_rise_deg") = 60.0,
     "One step on flat/sloped ground from a reference GaitStep (see synth_step.hpp).");

  // --- A7 ---------------------------------------------------------------------
  m.def("locomotion_target", [](py::handle trajectory, Vec3 pelvis, std::size_t from_index,
                                std::size_t lookahead) {
    std::size_t k = 0;
    LocomotionTargetOptions o;
    o.lookahead = lookahead;
    auto r = locomotion_target(rows(trajectory, 3, "trajectory", &k), ev(pelvis), from_index, o);
    py::dict d;
    d["passed_index"] = r.passed_index;
    d["subgoal_index"] = r.subgoal_index;
    d["subgoal"] = pv(r.subgoal);
    d["direction"] = pv(r.direction);
    d["horizontal_direction"] = pv(r.horizontal_direction);
    d["at_goal"] = r.at_goal;
    return d;
  }, py::arg("trajectory"), py::arg("pelvis"), py::arg("from_index") = 0, py::arg("lookahead") = 2,
     "A7: subgoal x_t = s_{k+2} and locomotion vector v.");
  m.def("find_flat_footprint", [](py::handle walk_surface, Vec3 heel, Vec3 direction, double stride,
                                  double radius, double height_below, double height_above,
                                  double link_distance, std::size_t min_points) {
    FootprintSearchOptions o;
    o.radius = radius;
    o.height_below = height_below;
    o.height_above = height_above;
    o.link_distance = link_distance;
    o.min_points = min_points;
    auto r = find_flat_footprint(points(walk_surface, "walk_surface"), ev(heel), ev(direction), stride, o);
    py::dict d;
    d["found"] = r.found;
    d["footprint"] = pv(r.footprint);
    d["search_centre"] = pv(r.search_centre);
    d["points_in_search"] = r.points_in_search;
    d["cluster_count"] = r.cluster_count;
    const auto cn = static_cast<py::ssize_t>(r.cluster.size());
    d["cluster"] = to_numpy(std::move(r.cluster), {cn});
    d["stride"] = r.stride;
    return d;
  }, py::arg("walk_surface"), py::arg("heel"), py::arg("direction"), py::arg("stride"),
     py::arg("radius") = 0.08, py::arg("height_below") = 0.25, py::arg("height_above") = 0.25,
     py::arg("link_distance") = 0.03, py::arg("min_points") = 1,
     "A7 (flat, sloping, bumpy): centroid of the largest walk-surface cluster in C_F.");
  m.def("find_stair_footprint", [](Vec3 heel, Vec3 direction, double stride, Vec3 nosing_point,
                                   Vec3 into_tread, double foot_length, double on_tread_fraction,
                                   double min_crossing_cos) {
    StairFootprintOptions o;
    o.foot_length = foot_length;
    o.on_tread_fraction = on_tread_fraction;
    o.min_crossing_cos = min_crossing_cos;
    auto r = find_stair_footprint(ev(heel), ev(direction), stride, ev(nosing_point), ev(into_tread), o);
    py::dict d;
    d["found"] = r.found;
    d["ascending"] = r.ascending;
    d["heel"] = pv(r.heel);
    d["toe"] = pv(r.toe);
    d["on_tread_length"] = r.on_tread_length;
    d["stride"] = r.stride;
    return d;
  }, py::arg("heel"), py::arg("direction"), py::arg("stride"), py::arg("nosing_point"),
     py::arg("into_tread"), py::arg("foot_length") = 0.26, py::arg("on_tread_fraction") = 0.75,
     py::arg("min_crossing_cos") = 0.2,
     "A7 (stairs): heel placed so that 3/4 of the foot length is on the tread.");
}

}  // namespace asiswalk::bindings
