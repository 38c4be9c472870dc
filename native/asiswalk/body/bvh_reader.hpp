#pragma once
// BVH (Biovision hierarchy) reader: any joint names, any rotation-channel order,
// 0-6 channels per joint (3 and 6 in practice), End Sites, several ROOTs.
// Converts to the project's frame at the reader: Z up, metres.
//
// Malformed input -> FormatError(FileKind::Motion, path, byte offset, line, problem).
#include <cstddef>
#include <string>

#include "asiswalk/body/motion.hpp"

namespace asiswalk::body {

struct BvhReadOptions {
  // File length unit: "auto" (guess from the figure's height, see stature_hint_m),
  // "m", "cm", "mm", "inch", "cmu" (CMU/cgspeed units, 1 unit = 0.056444 m).
  std::string units = "auto";
  // Metres per file unit; > 0 overrides `units`. Limits: 0 (unused) or (0, 1e3].
  double metres_per_unit = 0.0;
  // The file's up axis: "auto" (the axis along which the first frame's figure
  // is tallest), "y" (BVH's usual, converted like Blender's importer with
  // forward -Z: (x, y, z) -> (x, -z, y)) or "z" (kept).
  std::string up_axis = "auto";
  // Stature used by the unit guess, metres; the guessed unit is the candidate
  // that makes the figure's joint height span closest to 0.9 of it. (0.5, 2.5].
  double stature_hint_m = 1.70;
  // Accepted frame times, seconds: a frame time outside [min, max] is an error.
  double min_frame_time = 1e-4;  // 10 kHz
  double max_frame_time = 1.0;   // 1 Hz
};

// Reads the file at `path`. Throws FileError when it cannot be read.
Motion read_bvh(const std::string& path, const BvhReadOptions& options = {});

// Parses an in-memory BVH text; `name` is used in error messages and as Motion::source.
Motion parse_bvh(const char* data, std::size_t size, const std::string& name,
                 const BvhReadOptions& options = {});

// Metres per unit of a named unit ("m", "cm", "mm", "inch", "cmu"); ParameterError otherwise.
double unit_metres(const std::string& unit);

}  // namespace asiswalk::body
