// Bindings for native/asiswalk/io/.
#include "arrays.hpp"
#include "bindings.hpp"

namespace asiswalk::bindings {

void bind_io(pybind11::module_& m) {}

}  // namespace asiswalk::bindings
