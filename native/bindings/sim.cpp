// Bindings for native/asiswalk/sim/ (scanner simulator).
#include <pybind11/numpy.h>

#include "arrays.hpp"
#include "bindings.hpp"
#include "progress.hpp"
#include "asiswalk/sim/scanner_sim.hpp"

namespace asiswalk::bindings {

namespace py = pybind11;

void bind_sim(py::module_& m) {
  m.def(
      "simulate_scan",
      [](py::handle box_center, py::handle box_half, py::handle box_axes, py::handle stations,
         double horizontal_step_deg, double vertical_step_deg, double min_elevation_deg,
         double max_elevation_deg, double min_range, double max_range, double range_noise_sigma,
         double angular_jitter, std::uint64_t seed, int threads, py::object progress) {
        auto c = view_rows<float>(box_center, 3, "box_center");
        auto h = view_rows<float>(box_half, 3, "box_half");
        auto r = view_rows<float>(box_axes, 9, "box_axes");
        auto s = view_rows<float>(stations, 3, "stations");
        if (h.rows != c.rows || r.rows != c.rows)
          throw ParameterError("box_half", "box arrays must have the same number of rows");
        sim::ScanOptions o;
        o.horizontal_step_deg = horizontal_step_deg;
        o.vertical_step_deg = vertical_step_deg;
        o.min_elevation_deg = min_elevation_deg;
        o.max_elevation_deg = max_elevation_deg;
        o.min_range = min_range;
        o.max_range = max_range;
        o.range_noise_sigma = range_noise_sigma;
        o.angular_jitter = angular_jitter;
        o.seed = seed;
        o.threads = threads;
        auto prog = make_progress(progress);
        sim::ScanResult res;
        {
          py::gil_scoped_release release;
          res = sim::simulate_scan(sim::SceneView{c.data, h.data, r.data, c.rows}, s.data, s.rows,
                                   o, prog.get());
        }
        const auto n = static_cast<py::ssize_t>(res.point_count());
        return py::make_tuple(to_numpy(std::move(res.positions), {n, 3}),
                              to_numpy(std::move(res.station), {n}), res.rays_cast);
      },
      py::arg("box_center"), py::arg("box_half"), py::arg("box_axes"), py::arg("stations"),
      py::arg("horizontal_step_deg") = 0.2, py::arg("vertical_step_deg") = 0.2,
      py::arg("min_elevation_deg") = -89.0, py::arg("max_elevation_deg") = 89.0,
      py::arg("min_range") = 0.3, py::arg("max_range") = 40.0,
      py::arg("range_noise_sigma") = 0.0025, py::arg("angular_jitter") = 0.1,
      py::arg("seed") = 1, py::arg("threads") = 0, py::arg("progress") = py::none(),
      "Simulated terrestrial scan of oriented boxes: (positions (N,3) float32, station (N,) "
      "int32, rays_cast). See asiswalk/sim/scanner_sim.hpp.");
}

}  // namespace asiswalk::bindings
