// Bindings for native/asiswalk/route/.
#include "arrays.hpp"
#include "bindings.hpp"

namespace asiswalk::bindings {

void bind_route(pybind11::module_& m) {}

}  // namespace asiswalk::bindings
