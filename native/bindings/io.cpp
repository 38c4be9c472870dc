// Bindings for native/asiswalk/io/: read_scan and read_scan_memory return a
// dict of numpy arrays (zero-copy from the core's vectors); the Python layer
// (asiswalk.core.scan) wraps it in a PointCloud.
#include <pybind11/stl.h>

#include <memory>
#include <optional>

#include "arrays.hpp"
#include "asiswalk/io/read_scan.hpp"
#include "bindings.hpp"
#include "progress.hpp"

namespace asiswalk::bindings {

namespace py = pybind11;

namespace {

io::ReadScanOptions make_options(const std::string& units, const py::object& origin) {
  io::ReadScanOptions o;
  o.units = io::parse_units(units);
  if (!origin.is_none()) {
    auto v = origin.cast<std::vector<double>>();
    if (v.size() != 3) throw ParameterError("origin", "expected (x, y, z)");
    o.origin = std::array<double, 3>{v[0], v[1], v[2]};
  }
  return o;
}

py::dict to_dict(cloud::PointCloud&& c) {
  py::dict d;
  const auto n = static_cast<py::ssize_t>(c.size());
  d["positions"] = to_numpy(std::move(c.positions), {n, 3});
  d["origin"] = to_numpy(std::vector<double>(c.origin.begin(), c.origin.end()), {3});
  d["normals"] = c.normals.empty() ? py::object(py::none()) : py::object(to_numpy(std::move(c.normals), {n, 3}));
  d["colors"] = c.colors.empty() ? py::object(py::none()) : py::object(to_numpy(std::move(c.colors), {n, 3}));
  d["intensity"] = c.intensity.empty() ? py::object(py::none()) : py::object(to_numpy(std::move(c.intensity), {n}));
  d["classification"] = c.classification.empty() ? py::object(py::none())
                                                 : py::object(to_numpy(std::move(c.classification), {n}));
  const auto s = static_cast<py::ssize_t>(c.viewpoints.size() / 3);
  d["viewpoints"] = to_numpy(std::move(c.viewpoints), {s, 3});
  d["units"] = c.units;
  d["source_units"] = c.source_units;
  d["dropped_nonfinite"] = c.dropped_nonfinite;
  d["sources"] = c.sources;
  return d;
}

io::ScanFormat parse_format(const std::string& f) {
  if (f.empty() || f == "auto") return io::ScanFormat::Unknown;
  if (f == "ply") return io::ScanFormat::Ply;
  if (f == "pcd") return io::ScanFormat::Pcd;
  if (f == "text") return io::ScanFormat::Text;
  if (f == "las") return io::ScanFormat::Las;
  throw ParameterError("format", "expected \"auto\", \"ply\", \"pcd\", \"text\" or \"las\"");
}

}  // namespace

void bind_io(py::module_& m) {
  m.def(
      "read_scan",
      [](const std::vector<std::string>& paths, const std::string& units, const py::object& origin,
         const py::object& progress) {
        auto options = make_options(units, origin);
        auto prog = make_progress(progress);
        cloud::PointCloud c;
        {
          py::gil_scoped_release release;
          c = io::read_scan(paths, options, prog.get());
        }
        return to_dict(std::move(c));
      },
      py::arg("paths"), py::arg("units") = "auto", py::arg("origin") = py::none(),
      py::arg("progress") = py::none(),
      "Reads and merges scan files (PLY, PCD, XYZ/PTS/TXT/CSV, LAS) into a dict of arrays.");
  m.def(
      "read_scan_memory",
      [](const py::bytes& data, const std::string& name, const std::string& format,
         const std::string& units, const py::object& origin) {
        auto options = make_options(units, origin);
        std::string_view bytes = data;
        auto c = io::read_scan_memory(bytes.data(), bytes.size(), name, parse_format(format), options);
        return to_dict(std::move(c));
      },
      py::arg("data"), py::arg("name"), py::arg("format") = "auto", py::arg("units") = "auto",
      py::arg("origin") = py::none(), "Reads one scan held in memory (bytes).");
}

}  // namespace asiswalk::bindings
