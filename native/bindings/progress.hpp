#pragma once
// A Python callable(fraction: float, stage: str) -> bool | None as a core
// Progress. The job runs with the GIL released; the callback takes it back.
// Returning False asks the job to stop (it raises asiswalk.CancelledError).
#include <pybind11/pybind11.h>

#include <memory>

#include "asiswalk/progress.hpp"

namespace asiswalk::bindings {

inline std::unique_ptr<Progress> make_progress(const pybind11::object& callback) {
  if (callback.is_none()) return nullptr;
  return std::make_unique<Progress>([callback](double fraction, const std::string& stage) {
    pybind11::gil_scoped_acquire gil;
    pybind11::object r = callback(fraction, stage);
    return r.is_none() || r.cast<bool>();
  });
}

}  // namespace asiswalk::bindings
