#pragma once
// Synthetic labelled clouds with known geometry for the env/ tests: jittered
// (never perfect) samples of floors, treads, ramps, walls and boxes, with the walk
// surface label of each point set by construction (-1 for walls and obstacles).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

namespace asiswalk::test {

struct LabelledCloud {
  std::vector<float> xyz;
  std::vector<std::int32_t> label;
  std::int32_t surfaces = 0;
  std::size_t size() const { return label.size(); }

  void add(float x, float y, float z, std::int32_t l) {
    xyz.insert(xyz.end(), {x, y, z});
    label.push_back(l);
  }
};

class Sampler {
 public:
  explicit Sampler(unsigned seed = 7, float spacing = 0.03f) : rng_(seed), spacing_(spacing) {}

  // Horizontal (or sloped: z = z0 + gx*(x-x0) + gy*(y-y0)) patch [x0,x1]x[y0,y1].
  void patch(LabelledCloud& c, float x0, float y0, float x1, float y1, float z0, std::int32_t l,
             float gx = 0, float gy = 0) {
    std::uniform_real_distribution<float> j(-0.3f * spacing_, 0.3f * spacing_);
    std::normal_distribution<float> n(0.0f, 0.002f);
    for (float y = y0 + 0.5f * spacing_; y < y1; y += spacing_)
      for (float x = x0 + 0.5f * spacing_; x < x1; x += spacing_) {
        float px = std::clamp(x + j(rng_), x0, x1), py = std::clamp(y + j(rng_), y0, y1);
        c.add(px, py, z0 + gx * (px - x0) + gy * (py - y0) + n(rng_), l);
      }
  }
  // Vertical wall from (x0,y0) to (x1,y1), z in [z0, z1].
  void wall(LabelledCloud& c, float x0, float y0, float x1, float y1, float z0, float z1,
            std::int32_t l = -1) {
    std::uniform_real_distribution<float> j(-0.3f * spacing_, 0.3f * spacing_);
    std::normal_distribution<float> n(0.0f, 0.002f);
    float len = std::hypot(x1 - x0, y1 - y0);
    float nx = -(y1 - y0) / len, ny = (x1 - x0) / len;
    for (float s = 0.5f * spacing_; s < len; s += spacing_)
      for (float z = z0 + 0.5f * spacing_; z < z1; z += spacing_) {
        float t = std::clamp(s + j(rng_), 0.0f, len) / len;
        float e = n(rng_);
        c.add(x0 + t * (x1 - x0) + e * nx, y0 + t * (y1 - y0) + e * ny,
              std::clamp(z + j(rng_), z0, z1), l);
      }
  }
  // Closed box [x0,x1]x[y0,y1]x[z0,z1]: four sides and the top, all label l.
  void box(LabelledCloud& c, float x0, float y0, float x1, float y1, float z0, float z1,
           std::int32_t l = -1) {
    wall(c, x0, y0, x1, y0, z0, z1, l);
    wall(c, x1, y0, x1, y1, z0, z1, l);
    wall(c, x1, y1, x0, y1, z0, z1, l);
    wall(c, x0, y1, x0, y0, z0, z1, l);
    patch(c, x0, y0, x1, y1, z1, l);
  }

 private:
  std::mt19937 rng_;
  float spacing_;
};

// L corridor: leg 1 along +x (x in [0, 6], y in [0, 1.2]), leg 2 along +y
// (x in [4.8, 6], y in [1.2, 5.2]); a 0.35 m square bin 0.6 m tall at x 2.0..2.35,
// 0.1 m off the y = 0 wall; a 2 cm threshold strip (surface 1, 0.1 m deep) across
// leg 2 at y in [3.0, 3.1], floor beyond it is surface 2. Walls 2.4 m high.
struct LCorridor {
  LabelledCloud cloud;
  float width = 1.2f;
  float bin_x0 = 2.0f, bin_x1 = 2.35f, bin_y0 = 0.1f, bin_y1 = 0.45f;
};

inline LCorridor make_l_corridor(unsigned seed = 3) {
  LCorridor s;
  Sampler sm(seed);
  auto& c = s.cloud;
  // Floor 0: leg 1 and the first part of leg 2 up to the threshold, minus the bin footprint.
  LabelledCloud floor;
  sm.patch(floor, 0, 0, 6, 1.2f, 0, 0);
  sm.patch(floor, 4.8f, 1.2f, 6, 3.0f, 0, 0);
  for (std::size_t i = 0; i < floor.size(); ++i) {
    float x = floor.xyz[3 * i], y = floor.xyz[3 * i + 1];
    if (x > s.bin_x0 && x < s.bin_x1 && y > s.bin_y0 && y < s.bin_y1) continue;
    c.add(x, y, floor.xyz[3 * i + 2], 0);
  }
  sm.patch(c, 4.8f, 3.0f, 6, 3.1f, 0.02f, 1);  // the threshold
  sm.patch(c, 4.8f, 3.1f, 6, 5.2f, 0, 2);
  const float H = 2.4f;
  sm.wall(c, 0, 0, 6, 0, 0, H);
  sm.wall(c, 6, 0, 6, 5.2f, 0, H);
  sm.wall(c, 6, 5.2f, 4.8f, 5.2f, 0, H);
  sm.wall(c, 4.8f, 5.2f, 4.8f, 1.2f, 0, H);
  sm.wall(c, 4.8f, 1.2f, 0, 1.2f, 0, H);
  sm.wall(c, 0, 1.2f, 0, 0, 0, H);
  sm.box(c, s.bin_x0, s.bin_y0, s.bin_x1, s.bin_y1, 0, 0.6f);
  // The threshold's front and back faces (2 cm).
  sm.wall(c, 4.8f, 3.0f, 6, 3.0f, 0, 0.02f);
  c.surfaces = 3;
  return s;
}

// Straight stairs up +x between walls at y = 0 and y = width: lower floor
// (surface 0) x in [-2, 0], `steps` risers of `riser`, `steps - 1` treads of
// `tread` (surfaces 1..steps-1), upper landing (surface `steps`) 2 m long.
struct Stairs {
  LabelledCloud cloud;
  int steps;
  float riser, tread, width;
};

inline Stairs make_stairs(int steps = 10, float riser = 0.17f, float tread = 0.28f,
                          float width = 1.0f, unsigned seed = 5) {
  Stairs s{{}, steps, riser, tread, width};
  Sampler sm(seed);
  auto& c = s.cloud;
  sm.patch(c, -2.0f, 0, 0, width, 0, 0);
  for (int n = 1; n < steps; ++n)
    sm.patch(c, (n - 1) * tread, 0, n * tread, width, n * riser, n);
  float top_x = (steps - 1) * tread;
  sm.patch(c, top_x, 0, top_x + 2.0f, width, steps * riser, steps);
  for (int n = 1; n <= steps; ++n)
    sm.wall(c, (n - 1) * tread, width, (n - 1) * tread, 0, (n - 1) * riser, n * riser);
  float top = steps * riser + 2.4f;
  sm.wall(c, -2.0f, 0, top_x + 2.0f, 0, 0, top);
  sm.wall(c, top_x + 2.0f, width, -2.0f, width, 0, top);
  c.surfaces = steps + 1;
  return s;
}

// Ramp up +x at `angle_deg` between a lower landing (surface 0, x in [-2, 0]) and an
// upper landing (surface 2); the ramp is surface 1; walls at y = 0 and y = width.
struct RampScene {
  LabelledCloud cloud;
  float angle_deg, run, width, rise;
};

inline RampScene make_ramp(float angle_deg = 6.0f, float run = 4.0f, float width = 1.5f,
                      unsigned seed = 9) {
  float g = std::tan(angle_deg * 3.14159265f / 180.0f);
  RampScene r{{}, angle_deg, run, width, run * g};
  Sampler sm(seed);
  auto& c = r.cloud;
  sm.patch(c, -2.0f, 0, 0, width, 0, 0);
  sm.patch(c, 0, 0, run, width, 0, 1, g, 0);
  sm.patch(c, run, 0, run + 2.0f, width, r.rise, 2);
  sm.wall(c, -2.0f, 0, run + 2.0f, 0, 0, 2.4f + r.rise);
  sm.wall(c, run + 2.0f, width, -2.0f, width, 0, 2.4f + r.rise);
  c.surfaces = 3;
  return r;
}

}  // namespace asiswalk::test
