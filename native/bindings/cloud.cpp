// Bindings for native/asiswalk/cloud/ (down-sampling, normals) and the walk-surface stage
// of native/asiswalk/env/ (kept here so that env.cpp stays with the graph helpers).
#include <pybind11/numpy.h>

#include "arrays.hpp"
#include "bindings.hpp"
#include "progress.hpp"

namespace asiswalk::bindings {

namespace py = pybind11;

void bind_cloud(py::module_& m) {}

}  // namespace asiswalk::bindings
