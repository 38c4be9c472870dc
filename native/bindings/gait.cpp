// Bindings for native/asiswalk/gait/.
#include "arrays.hpp"
#include "bindings.hpp"

namespace asiswalk::bindings {

void bind_gait(pybind11::module_& m) {}

}  // namespace asiswalk::bindings
