// Bindings for native/asiswalk/gait/ (gait-cycle analysis).
#include <pybind11/stl.h>

#include "arrays.hpp"
#include "asiswalk/gait/gait_analysis.hpp"
#include "bindings.hpp"

namespace asiswalk::bindings {

namespace py = pybind11;
using namespace asiswalk::gait;

namespace {

template <class T>
py::array_t<T> copy_array(const std::vector<T>& v, std::vector<py::ssize_t> shape) {
  std::vector<T> c(v);
  return to_numpy(std::move(c), std::move(shape));
}

}  // namespace

void bind_gait(py::module_& m) {
  py::class_<GaitStride>(m, "GaitStride")
      .def_readonly("foot", &GaitStride::foot)
      .def_readonly("start_frame", &GaitStride::start_frame)
      .def_readonly("end_frame", &GaitStride::end_frame)
      .def_readonly("duration", &GaitStride::duration)
      .def_readonly("length", &GaitStride::length)
      .def_readonly("double_support", &GaitStride::double_support);

  py::class_<GaitStep>(m, "GaitStep")
      .def_readonly("stance_foot", &GaitStep::stance_foot)
      .def_readonly("start_frame", &GaitStep::start_frame)
      .def_readonly("end_frame", &GaitStep::end_frame)
      .def_readonly("swing_toe_off_phase", &GaitStep::swing_toe_off_phase)
      .def_readonly("duration", &GaitStep::duration)
      .def_readonly("length", &GaitStep::length)
      .def_readonly("heading", &GaitStep::heading)
      .def_property_readonly("origin", [](const GaitStep& s) { return std::vector<double>(s.origin, s.origin + 3); })
#define ROWS(field, cols)                                                                       \
  .def_property_readonly(#field, [](const GaitStep& s) {                                        \
    return copy_array(s.field, {static_cast<py::ssize_t>(s.field.size() / (cols)), (cols)});    \
  })
      ROWS(dofs, 41) ROWS(stance_angles, 7) ROWS(swing_angles, 7) ROWS(pelvis, 3) ROWS(swing_ankle, 3)
      ROWS(stance_ankle, 3) ROWS(stance_heel, 3) ROWS(swing_heel, 3) ROWS(swing_toe, 3)
#undef ROWS
      .def_property_readonly("elevation_stance", [](const GaitStep& s) {
        return copy_array(s.elevation_stance, {static_cast<py::ssize_t>(s.elevation_stance.size())});
      })
      .def_property_readonly("elevation_swing", [](const GaitStep& s) {
        return copy_array(s.elevation_swing, {static_cast<py::ssize_t>(s.elevation_swing.size())});
      })
      .def_property_readonly("initial_posture", [](const GaitStep& s) {
        return copy_array(s.initial_posture, {static_cast<py::ssize_t>(s.initial_posture.size())});
      });

  py::class_<GaitAnalysisResult>(m, "GaitAnalysisResult")
      .def_readonly("frames", &GaitAnalysisResult::frames)
      .def_readonly("frame_time", &GaitAnalysisResult::frame_time)
      .def_readonly("strides", &GaitAnalysisResult::strides)
      .def_readonly("steps", &GaitAnalysisResult::steps)
      .def_readonly("reference_step", &GaitAnalysisResult::reference_step)
      .def_readonly("stride_length", &GaitAnalysisResult::stride_length)
      .def_readonly("stride_time", &GaitAnalysisResult::stride_time)
      .def_readonly("cadence", &GaitAnalysisResult::cadence)
      .def_readonly("speed", &GaitAnalysisResult::speed)
      .def_readonly("double_support", &GaitAnalysisResult::double_support)
      .def_property_readonly("phases", [](const GaitAnalysisResult& r) {
        return copy_array(r.phases, {static_cast<py::ssize_t>(r.phases.size())});
      })
      .def_property_readonly("contact", [](const GaitAnalysisResult& r) {
        py::array_t<bool> a({static_cast<py::ssize_t>(r.frames), py::ssize_t(2)});
        auto v = a.mutable_unchecked<2>();
        for (py::ssize_t f = 0; f < r.frames; ++f)
          for (py::ssize_t s = 0; s < 2; ++s) v(f, s) = r.contact[static_cast<std::size_t>(f * 2 + s)] != 0;
        return a;
      })
      .def_property_readonly("heel", [](const GaitAnalysisResult& r) { return copy_array(r.heel, {r.frames, 2, 3}); })
      .def_property_readonly("toe", [](const GaitAnalysisResult& r) { return copy_array(r.toe, {r.frames, 2, 3}); })
      .def_property_readonly("heel_strikes", [](const GaitAnalysisResult& r) {
        return py::make_tuple(r.heel_strikes[0], r.heel_strikes[1]);
      })
      .def_property_readonly("toe_offs", [](const GaitAnalysisResult& r) {
        return py::make_tuple(r.toe_offs[0], r.toe_offs[1]);
      });

  m.def("analyse_gait",
        [](const body::Dhm& dhm, py::array_t<double, py::array::c_style | py::array::forcecast> dofs, double frame_time,
           const std::string& source, double contact_height, double contact_speed, double min_contact_time,
           double min_gap_time, double min_step_time, double max_step_time, int phase_samples) {
          if (dofs.ndim() != 2 || dofs.shape(1) != body::kDhmDofCount)
            throw ParameterError("dofs", "expected shape (F, 41)");
          GaitAnalysisOptions o;
          o.contact_height = contact_height;
          o.contact_speed = contact_speed;
          o.min_contact_time = min_contact_time;
          o.min_gap_time = min_gap_time;
          o.min_step_time = min_step_time;
          o.max_step_time = max_step_time;
          o.phase_samples = phase_samples;
          const double* d = dofs.data();
          std::int64_t n = dofs.shape(0);
          py::gil_scoped_release nogil;
          return analyse_gait(dhm, d, n, frame_time, source, o);
        },
        py::arg("dhm"), py::arg("dofs"), py::arg("frame_time"), py::arg("source") = "motion",
        py::arg("contact_height") = 0.04, py::arg("contact_speed") = 0.6, py::arg("min_contact_time") = 0.1,
        py::arg("min_gap_time") = 0.12, py::arg("min_step_time") = 0.25, py::arg("max_step_time") = 1.5,
        py::arg("phase_samples") = 101);
}

}  // namespace asiswalk::bindings
