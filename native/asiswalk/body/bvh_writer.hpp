#pragma once
// BVH writer: the inverse of read_bvh. Roots get 6 channels (position +
// rotation), other joints 3 rotation channels, plus position channels where the
// source joint had them (Bandai-Namco style files). End Sites are written as
// End Site blocks. Euler angles are unwrapped frame to frame (no 360 jumps).
#include <string>

#include "asiswalk/body/motion.hpp"

namespace asiswalk::body {

struct BvhWriteOptions {
  char up_axis = 'y';             // 'y' (BVH's usual; (x, y, z)_Zup -> (x, z, -y)) or 'z'
  double metres_per_unit = 0.01;  // file length unit in metres (0.01 = cm); (0, 1e3]
  std::string rotation_order = "ZXY";  // any permutation of XYZ, first = outermost rotation
  int precision = 6;              // digits after the decimal point, [1, 12]
};

std::string format_bvh(const Motion& motion, const BvhWriteOptions& options = {});
// Throws FileError when the file cannot be written.
void write_bvh(const Motion& motion, const std::string& path, const BvhWriteOptions& options = {});

// Tait-Bryan angles (radians) of rotation q for R = R_a(x0) R_b(x1) R_c(x2), axes
// `order` (e.g. "ZXY"); of the two solutions the one nearest `previous` (which
// may be nullptr), each angle moved by multiples of 2 pi towards it.
void euler_from_quaternion(const double q[4], const char order[3], const double* previous, double out[3]);

}  // namespace asiswalk::body
