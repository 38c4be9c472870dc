// Bindings for native/asiswalk/env/.
#include "arrays.hpp"
#include "bindings.hpp"

namespace asiswalk::bindings {

void bind_env(pybind11::module_& m) {}

}  // namespace asiswalk::bindings
