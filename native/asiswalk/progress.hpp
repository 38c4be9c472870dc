#pragma once
// Optional progress and cancel for long jobs (in the manner of OpenVDB's
// interrupter): algorithms take `Progress*` last, nullptr meaning "none", call
// report() now and then, and throw Cancelled when it returns false.
#include <functional>
#include <string>

#include "asiswalk/error.hpp"

namespace asiswalk {

class Progress {
 public:
  // fraction in [0, 1]; stage names the step ("read", "downsample", ...).
  // Return false to ask the job to stop.
  using Callback = std::function<bool(double fraction, const std::string& stage)>;

  Progress() = default;
  explicit Progress(Callback cb) : callback_(std::move(cb)) {}

  // Calls the callback; throws Cancelled when it asks to stop.
  void report(double fraction, const std::string& stage) {
    if (callback_ && !callback_(fraction, stage)) throw Cancelled();
  }

 private:
  Callback callback_;
};

// Null-safe helper so algorithms can write report(progress, f, "stage").
inline void report(Progress* progress, double fraction, const std::string& stage) {
  if (progress) progress->report(fraction, stage);
}

}  // namespace asiswalk
