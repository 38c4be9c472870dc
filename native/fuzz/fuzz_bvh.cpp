// fuzz-links: asiswalk_body
// libFuzzer target for the BVH reader: any bytes either parse or raise one of
// asiswalk's errors; a crash, a sanitizer report or another exception is a bug.
// A parsed clip also goes through FK and the writer, and the written text must
// parse again.
#include <cstddef>
#include <cstdint>
#include <string>

#include "asiswalk/body/bvh_reader.hpp"
#include "asiswalk/body/bvh_writer.hpp"
#include "asiswalk/body/forward_kinematics.hpp"
#include "asiswalk/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace asiswalk::body;
  Motion m;
  try {
    m = parse_bvh(reinterpret_cast<const char*>(data), size, "fuzz.bvh");
  } catch (const asiswalk::Error&) {
    return 0;
  }
  if (m.frames <= 0 || m.names.empty()) __builtin_trap();
  validate_motion(m);  // the reader's output must always be valid
  FkOptions o;
  o.frame_count = m.frames < 8 ? m.frames : 8;
  FkResult fk = forward_kinematics(m, o);
  if (fk.positions.size() != static_cast<std::size_t>(fk.frames * fk.joints * 3)) __builtin_trap();
  try {
    std::string text = format_bvh(m);
    BvhReadOptions again;
    again.units = "cm";
    again.up_axis = "y";
    Motion back = parse_bvh(text.data(), text.size(), "rewritten.bvh", again);
    if (back.frames != m.frames) __builtin_trap();
  } catch (const asiswalk::ParameterError&) {
    // e.g. an offset too large for the writer's unit is a parameter problem, not a crash
  }
  return 0;
}
