// Bindings for native/asiswalk/body/: BVH read/write, FK, the DHM and retargeting.
#include <pybind11/stl.h>

#include "arrays.hpp"
#include "asiswalk/body/bvh_reader.hpp"
#include "asiswalk/body/bvh_writer.hpp"
#include "asiswalk/body/dhm.hpp"
#include "asiswalk/body/forward_kinematics.hpp"
#include "asiswalk/body/retarget.hpp"
#include "bindings.hpp"

namespace asiswalk::bindings {

namespace py = pybind11;
using namespace asiswalk::body;

namespace {

template <class T>
py::array_t<T> copy_array(const std::vector<T>& v, std::vector<py::ssize_t> shape) {
  std::vector<T> c(v);
  return to_numpy(std::move(c), std::move(shape));
}

py::dict dimensions_dict(const BodyDimensions& d) {
  py::dict r;
#define DIM(n) r[#n] = d.n;
  DIM(stature) DIM(hip_half_width) DIM(thigh) DIM(shank) DIM(ankle_height) DIM(foot_length) DIM(foot_width)
  DIM(heel_back) DIM(toe_joint_forward) DIM(toe_joint_height) DIM(pelvis_to_lumbar) DIM(lumbar_to_thorax)
  DIM(thorax_to_neck) DIM(neck_to_head_top) DIM(shoulder_half_width) DIM(shoulder_drop) DIM(upper_arm)
  DIM(forearm) DIM(hand)
#undef DIM
  return r;
}

BodyDimensions dimensions_from_dict(const py::dict& in) {
  BodyDimensions d;
  for (auto item : in) {
    std::string k = py::str(item.first);
    double v = py::cast<double>(item.second);
#define DIM(n) if (k == #n) { d.n = v; continue; }
    DIM(stature) DIM(hip_half_width) DIM(thigh) DIM(shank) DIM(ankle_height) DIM(foot_length) DIM(foot_width)
    DIM(heel_back) DIM(toe_joint_forward) DIM(toe_joint_height) DIM(pelvis_to_lumbar) DIM(lumbar_to_thorax)
    DIM(thorax_to_neck) DIM(neck_to_head_top) DIM(shoulder_half_width) DIM(shoulder_drop) DIM(upper_arm)
    DIM(forearm) DIM(hand)
#undef DIM
    throw ParameterError("dimensions", "unknown dimension '" + k + "'");
  }
  return d;
}

}  // namespace

void bind_body(py::module_& m) {
  py::class_<Motion>(m, "Motion", "A skeletal clip, Z up, metres (see body/motion.hpp).")
      .def_readonly("source", &Motion::source)
      .def_readonly("names", &Motion::names)
      .def_readonly("channels", &Motion::channels)
      .def_readonly("frames", &Motion::frames)
      .def_readonly("frame_time", &Motion::frame_time)
      .def_readonly("metres_per_unit", &Motion::metres_per_unit)
      .def_property_readonly("up_axis", [](const Motion& x) { return std::string(1, x.up_axis); })
      .def_property_readonly("parents", [](const Motion& x) {
        return copy_array(x.parents, {static_cast<py::ssize_t>(x.parents.size())});
      })
      .def_property_readonly("is_end_site", [](const Motion& x) {
        std::vector<bool> v(x.is_end_site.begin(), x.is_end_site.end());
        py::array_t<bool> a(static_cast<py::ssize_t>(v.size()));
        for (std::size_t i = 0; i < v.size(); ++i) a.mutable_at(i) = v[i];
        return a;
      })
      .def_property_readonly("offsets", [](const Motion& x) {
        return copy_array(x.offsets, {static_cast<py::ssize_t>(x.names.size()), 3});
      })
      .def_property_readonly("rotations", [](const Motion& x) {
        return copy_array(x.rotations, {static_cast<py::ssize_t>(x.frames), static_cast<py::ssize_t>(x.names.size()), 4});
      })
      .def_property_readonly("translations", [](const Motion& x) {
        return copy_array(x.translations, {static_cast<py::ssize_t>(x.frames), static_cast<py::ssize_t>(x.names.size()), 3});
      });

  m.def("make_motion",
        [](std::vector<std::string> names, py::array_t<std::int32_t, py::array::c_style | py::array::forcecast> parents,
           py::array_t<double, py::array::c_style | py::array::forcecast> offsets,
           py::array_t<double, py::array::c_style | py::array::forcecast> rotations,
           py::array_t<double, py::array::c_style | py::array::forcecast> translations, double frame_time,
           std::vector<bool> is_end_site, std::string source) {
          Motion x;
          x.source = source;
          x.names = names;
          std::size_t J = names.size();
          if (static_cast<std::size_t>(parents.size()) != J) throw ParameterError("parents", "one per joint");
          x.parents.assign(parents.data(), parents.data() + J);
          if (static_cast<std::size_t>(offsets.size()) != J * 3) throw ParameterError("offsets", "expected shape (J, 3)");
          x.offsets.assign(offsets.data(), offsets.data() + J * 3);
          if (J == 0 || rotations.size() % static_cast<py::ssize_t>(J * 4) != 0)
            throw ParameterError("rotations", "expected shape (F, J, 4)");
          x.frames = rotations.size() / static_cast<py::ssize_t>(J * 4);
          x.rotations.assign(rotations.data(), rotations.data() + rotations.size());
          if (static_cast<std::size_t>(translations.size()) != static_cast<std::size_t>(x.frames) * J * 3)
            throw ParameterError("translations", "expected shape (F, J, 3)");
          x.translations.assign(translations.data(), translations.data() + translations.size());
          x.frame_time = frame_time;
          x.is_end_site.assign(J, 0);
          if (!is_end_site.empty()) {
            if (is_end_site.size() != J) throw ParameterError("is_end_site", "one per joint");
            for (std::size_t j = 0; j < J; ++j) x.is_end_site[j] = is_end_site[j];
          }
          for (std::size_t j = 0; j < J; ++j)
            x.channels.push_back(x.is_end_site[j] ? "" : (x.parents[j] < 0 ? "XpYpZpZrXrYr" : "ZrXrYr"));
          validate_motion(x);
          return x;
        },
        py::arg("names"), py::arg("parents"), py::arg("offsets"), py::arg("rotations"), py::arg("translations"),
        py::arg("frame_time"), py::arg("is_end_site") = std::vector<bool>{}, py::arg("source") = "motion");

  auto read_opts = [](std::string units, double metres_per_unit, std::string up_axis, double stature_hint_m) {
    BvhReadOptions o;
    o.units = units;
    o.metres_per_unit = metres_per_unit;
    o.up_axis = up_axis;
    o.stature_hint_m = stature_hint_m;
    return o;
  };
  m.def("read_bvh",
        [read_opts](const std::string& path, std::string units, double mpu, std::string up, double hint) {
          BvhReadOptions o = read_opts(units, mpu, up, hint);
          py::gil_scoped_release nogil;
          return read_bvh(path, o);
        },
        py::arg("path"), py::arg("units") = "auto", py::arg("metres_per_unit") = 0.0, py::arg("up_axis") = "auto",
        py::arg("stature_hint_m") = 1.70);
  m.def("parse_bvh",
        [read_opts](py::bytes data, const std::string& name, std::string units, double mpu, std::string up, double hint) {
          std::string s = data;
          return parse_bvh(s.data(), s.size(), name, read_opts(units, mpu, up, hint));
        },
        py::arg("data"), py::arg("name") = "<bytes>", py::arg("units") = "auto", py::arg("metres_per_unit") = 0.0,
        py::arg("up_axis") = "auto", py::arg("stature_hint_m") = 1.70);
  auto write_opts = [](std::string up, double mpu, std::string order, int precision) {
    BvhWriteOptions o;
    if (up.size() != 1) throw ParameterError("up_axis", "must be 'y' or 'z'");
    o.up_axis = up[0];
    o.metres_per_unit = mpu;
    o.rotation_order = order;
    o.precision = precision;
    return o;
  };
  m.def("write_bvh",
        [write_opts](const Motion& x, const std::string& path, std::string up, double mpu, std::string order, int prec) {
          write_bvh(x, path, write_opts(up, mpu, order, prec));
        },
        py::arg("motion"), py::arg("path"), py::arg("up_axis") = "y", py::arg("metres_per_unit") = 0.01,
        py::arg("rotation_order") = "ZXY", py::arg("precision") = 6);
  m.def("format_bvh",
        [write_opts](const Motion& x, std::string up, double mpu, std::string order, int prec) {
          return format_bvh(x, write_opts(up, mpu, order, prec));
        },
        py::arg("motion"), py::arg("up_axis") = "y", py::arg("metres_per_unit") = 0.01,
        py::arg("rotation_order") = "ZXY", py::arg("precision") = 6);
  m.def("forward_kinematics",
        [](const Motion& x, std::int64_t first, std::int64_t count, bool rotations) {
          FkOptions o;
          o.first_frame = first;
          o.frame_count = count;
          o.rotations = rotations;
          FkResult r;
          {
            py::gil_scoped_release nogil;
            r = forward_kinematics(x, o);
          }
          py::object pos = to_numpy(std::move(r.positions), {r.frames, r.joints, 3});
          py::object rot = py::none();
          if (rotations) rot = to_numpy(std::move(r.rotations), {r.frames, r.joints, 4});
          return py::make_tuple(pos, rot);
        },
        py::arg("motion"), py::arg("first_frame") = 0, py::arg("frame_count") = -1, py::arg("rotations") = false);

  // The DHM.
  py::class_<Dhm>(m, "Dhm", "The 41-DOF digital human model (body/dhm.hpp).")
      .def_readonly("sex", &Dhm::sex)
      .def_readonly("pelvis_height", &Dhm::pelvis_height)
      .def_property_readonly("dimensions", [](const Dhm& d) { return dimensions_dict(d.dimensions); })
      .def_property_readonly("offsets", [](const Dhm& d) { return copy_array(d.offsets, {kDhmJointCount, 3}); })
      .def_property_readonly("foot_point_names", [](const Dhm& d) {
        std::vector<std::string> n;
        for (const auto& p : d.foot_points) n.push_back(p.name);
        return n;
      })
      .def_property_readonly("foot_point_joints", [](const Dhm& d) {
        std::vector<std::int32_t> n;
        for (const auto& p : d.foot_points) n.push_back(p.joint);
        return to_numpy(std::move(n), {static_cast<py::ssize_t>(d.foot_points.size())});
      })
      .def_property_readonly("foot_point_local", [](const Dhm& d) {
        std::vector<double> n;
        for (const auto& p : d.foot_points) n.insert(n.end(), p.local.begin(), p.local.end());
        return to_numpy(std::move(n), {static_cast<py::ssize_t>(d.foot_points.size()), 3});
      })
      .def("pose",
           [](const Dhm& d, py::array_t<double, py::array::c_style | py::array::forcecast> dofs, bool rotations) {
             if (dofs.ndim() != 2 || dofs.shape(1) != kDhmDofCount) throw ParameterError("dofs", "expected shape (F, 41)");
             const py::ssize_t F = dofs.shape(0);
             const std::size_t P = d.foot_points.size();
             std::vector<double> jp(static_cast<std::size_t>(F) * kDhmJointCount * 3), fp(static_cast<std::size_t>(F) * P * 3);
             std::vector<double> jr(rotations ? static_cast<std::size_t>(F) * kDhmJointCount * 4 : 0);
             const double* src = dofs.data();
             {
               py::gil_scoped_release nogil;
               for (py::ssize_t f = 0; f < F; ++f)
                 dhm_pose(d, src + f * kDhmDofCount, &jp[static_cast<std::size_t>(f) * kDhmJointCount * 3],
                          rotations ? &jr[static_cast<std::size_t>(f) * kDhmJointCount * 4] : nullptr,
                          &fp[static_cast<std::size_t>(f) * P * 3]);
             }
             py::object rot = py::none();
             if (rotations) rot = to_numpy(std::move(jr), {F, kDhmJointCount, 4});
             return py::make_tuple(to_numpy(std::move(jp), {F, kDhmJointCount, 3}),
                                   to_numpy(std::move(fp), {F, static_cast<py::ssize_t>(P), 3}), rot);
           },
           py::arg("dofs"), py::arg("rotations") = false,
           "World joint positions (F, 23, 3), foot points (F, 12, 3) and optional rotations (F, 23, 4).");
  m.def("dhm_from_stature", &dhm_from_stature, py::arg("stature_m"), py::arg("sex") = "male");
  m.def("make_dhm", [](const py::dict& dims, const std::string& sex) { return make_dhm(dimensions_from_dict(dims), sex); },
        py::arg("dimensions"), py::arg("sex") = "male");
  m.def("dimensions_from_stature",
        [](double s, const std::string& sex) { return dimensions_dict(dimensions_from_stature(s, sex)); },
        py::arg("stature_m"), py::arg("sex") = "male");
  m.def("dhm_joint_names", [] {
    std::vector<std::string> n;
    for (const auto& j : dhm_joints()) n.push_back(j.name);
    return n;
  });
  m.def("dhm_joint_parents", [] {
    std::vector<std::int32_t> n;
    for (const auto& j : dhm_joints()) n.push_back(j.parent);
    return to_numpy(std::move(n), {kDhmJointCount});
  });
  m.def("dof_table", [] {
    py::list out;
    for (const DofInfo& d : dof_table()) {
      py::dict r;
      r["name"] = d.name;
      r["joint"] = dhm_joints()[static_cast<std::size_t>(d.joint)].name;
      r["kind"] = d.translation ? "translation" : "rotation";
      r["axis"] = std::string(d.sign < 0 ? "-" : "+") + "XYZ"[d.axis];
      r["min"] = d.min;
      r["max"] = d.max;
      r["unit"] = d.translation ? "m" : "deg";
      r["positive"] = d.positive;
      r["source"] = d.source;
      out.append(r);
    }
    return out;
  });
  m.def("dhm_motion",
        [](const Dhm& d, py::array_t<double, py::array::c_style | py::array::forcecast> dofs, double frame_time,
           const std::string& source) {
          if (dofs.ndim() != 2 || dofs.shape(1) != kDhmDofCount) throw ParameterError("dofs", "expected shape (F, 41)");
          return dhm_motion(d, dofs.data(), dofs.shape(0), frame_time, source);
        },
        py::arg("dhm"), py::arg("dofs"), py::arg("frame_time"), py::arg("source") = "dhm");

  py::class_<RetargetResult>(m, "RetargetResult")
      .def_readonly("body", &RetargetResult::body)
      .def_readonly("frames", &RetargetResult::frames)
      .def_readonly("frame_time", &RetargetResult::frame_time)
      .def_readonly("rig", &RetargetResult::rig)
      .def_readonly("mapping", &RetargetResult::mapping)
      .def_readonly("unmapped_dhm_joints", &RetargetResult::unmapped_dhm_joints)
      .def_readonly("unmapped_source_joints", &RetargetResult::unmapped_source_joints)
      .def_readonly("floor_shift", &RetargetResult::floor_shift)
      .def_readonly("leg_error_mean", &RetargetResult::leg_error_mean)
      .def_readonly("leg_error_max", &RetargetResult::leg_error_max)
      .def_readonly("source", &RetargetResult::source)
      .def_property_readonly("dofs", [](const RetargetResult& r) { return copy_array(r.dofs, {r.frames, kDhmDofCount}); });
  m.def("rig_names", &rig_names);
  m.def("retarget",
        [](const Motion& x, std::string rig, std::vector<std::pair<std::string, std::string>> map, std::string sex,
           bool ground) {
          RetargetOptions o;
          o.rig = rig;
          o.map = map;
          o.sex = sex;
          o.ground_to_floor = ground;
          py::gil_scoped_release nogil;
          return retarget(x, o);
        },
        py::arg("motion"), py::arg("rig") = "auto", py::arg("map") = std::vector<std::pair<std::string, std::string>>{},
        py::arg("sex") = "male", py::arg("ground_to_floor") = true);
}

}  // namespace asiswalk::bindings
