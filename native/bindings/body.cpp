// Bindings for native/asiswalk/body/.
#include "arrays.hpp"
#include "bindings.hpp"

namespace asiswalk::bindings {

void bind_body(pybind11::module_& m) {}

}  // namespace asiswalk::bindings
