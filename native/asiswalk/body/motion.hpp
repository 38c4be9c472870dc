#pragma once
// A skeletal motion clip in the project's frame (Z up, metres, right-handed),
// as the BVH reader produces it and the writer and FK consume it.
//
// The skeleton is a parent-index array in depth-first order (ozz style):
// parents[j] < j for every joint but the roots (-1). End Sites are joints too
// (is_end_site = 1, no channels), so FK gives toe tips and head tops.
// Per frame and joint the pose is a local rotation (unit quaternion w,x,y,z) and
// a local translation (the OFFSET unless the joint has position channels, which
// replace it as in Blender's importer and most BVH writers).
#include <cstdint>
#include <string>
#include <vector>

namespace asiswalk::body {

struct Motion {
  std::string source;                  // file path (or name) the clip came from; for messages
  std::vector<std::string> names;      // J joint names (End Sites: "<parent>_end")
  std::vector<std::int32_t> parents;   // J, depth-first, -1 for roots
  std::vector<std::uint8_t> is_end_site;  // J
  std::vector<double> offsets;         // J x 3, metres, Z up (the BVH OFFSETs)
  std::vector<std::string> channels;   // J channel specs as read, e.g. "XpYpZpZrXrYr" ("" = none)
  std::int64_t frames = 0;             // F
  double frame_time = 0.0;             // seconds per frame
  std::vector<double> rotations;       // F x J x 4 local rotations (w, x, y, z)
  std::vector<double> translations;    // F x J x 3 local translations, metres, Z up
  double metres_per_unit = 1.0;        // the scale the reader applied (file units -> m)
  char up_axis = 'z';                  // the file's up axis the reader converted from ('y'/'z')

  std::size_t joint_count() const { return names.size(); }
  // -1 when absent.
  int find(const std::string& name) const {
    for (std::size_t j = 0; j < names.size(); ++j)
      if (names[j] == name) return static_cast<int>(j);
    return -1;
  }
};

// Throws ParameterError("motion", ...) when the arrays disagree in size, a
// parent is not before its child, or a value is not finite.
void validate_motion(const Motion& motion);

}  // namespace asiswalk::body
