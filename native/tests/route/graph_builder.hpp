#pragma once
// Navigation graphs and obstacle points with known geometry, made in code for the
// route tests and the route benchmark (no graph builder needed).
#include <cmath>
#include <cstdint>
#include <map>
#include <random>
#include <utility>
#include <vector>

#include "asiswalk/env/nav_graph.hpp"

namespace asiswalk::test {

class GraphBuilder {
 public:
  std::int32_t node(float x, float y, float z, float radius,
                    env::NodeKind kind = env::NodeKind::Floor, float slope_deg = 0, std::int32_t surface = 0) {
    pos_.insert(pos_.end(), {x, y, z});
    radius_.push_back(radius);
    kind_.push_back(static_cast<std::int32_t>(kind));
    slope_.push_back(slope_deg);
    surface_.push_back(surface);
    adj_.emplace_back();
    return static_cast<std::int32_t>(radius_.size()) - 1;
  }
  void edge(std::int32_t a, std::int32_t b) {
    adj_[a].push_back(b);
    adj_[b].push_back(a);
  }
  // A straight chain of nodes from a to b (exclusive of both), each `spacing` apart at most.
  std::vector<std::int32_t> chain(std::int32_t a, std::int32_t b, float spacing, float radius,
                                  env::NodeKind kind = env::NodeKind::Floor, float slope_deg = 0) {
    const float* pa = &pos_[3 * a];
    const float* pb = &pos_[3 * b];
    const float ax = pa[0], ay = pa[1], az = pa[2], bx = pb[0], by = pb[1], bz = pb[2];
    const float len = std::sqrt((bx - ax) * (bx - ax) + (by - ay) * (by - ay));
    const int steps = std::max(1, static_cast<int>(std::ceil(len / spacing)));
    std::vector<std::int32_t> ids;
    std::int32_t prev = a;
    for (int k = 1; k < steps; ++k) {
      const float u = static_cast<float>(k) / steps;
      const std::int32_t id = node(ax + u * (bx - ax), ay + u * (by - ay), az + u * (bz - az), radius, kind, slope_deg);
      edge(prev, id);
      prev = id;
      ids.push_back(id);
    }
    edge(prev, b);
    return ids;
  }
  std::size_t size() const { return radius_.size(); }

  env::NavGraph build() const {
    env::NavGraph g;
    g.node_position = pos_;
    g.node_radius = radius_;
    g.node_step_height.assign(radius_.size(), 0.05f);
    g.node_surface = surface_;
    g.node_kind = kind_;
    g.node_slope_deg = slope_;
    g.indptr.push_back(0);
    for (std::size_t v = 0; v < adj_.size(); ++v) {
      for (std::int32_t w : adj_[v]) {
        g.indices.push_back(w);
        const float* a = &pos_[3 * v];
        const float* b = &pos_[3 * w];
        for (int d = 0; d < 3; ++d) g.edge_region_centroid.push_back(0.5f * (a[d] + b[d]));
        const float dx = b[0] - a[0], dy = b[1] - a[1], dz = b[2] - a[2];
        g.edge_length.push_back(std::sqrt(dx * dx + dy * dy + dz * dz));
        g.edge_rise.push_back(dz);
      }
      g.indptr.push_back(static_cast<std::int32_t>(g.indices.size()));
    }
    return g;
  }

 private:
  std::vector<float> pos_, radius_, slope_;
  std::vector<std::int32_t> kind_, surface_;
  std::vector<std::vector<std::int32_t>> adj_;
};

// nx x ny grid, `spacing` apart, at height z; node id = x + nx * y (+ offset).
inline std::vector<std::int32_t> add_grid(GraphBuilder& b, int nx, int ny, float spacing, float z,
                                          float radius, float x0 = 0, float y0 = 0) {
  std::vector<std::int32_t> ids(nx * ny);
  for (int y = 0; y < ny; ++y)
    for (int x = 0; x < nx; ++x) ids[x + nx * y] = b.node(x0 + x * spacing, y0 + y * spacing, z, radius);
  for (int y = 0; y < ny; ++y)
    for (int x = 0; x < nx; ++x) {
      if (x + 1 < nx) b.edge(ids[x + nx * y], ids[x + 1 + nx * y]);
      if (y + 1 < ny) b.edge(ids[x + nx * y], ids[x + nx * (y + 1)]);
    }
  return ids;
}

// Wall points along the plan segment (x0,y0)-(x1,y1), floor z, every `step` metres,
// from 0.1 m to 2.0 m above the floor.
inline void add_wall(std::vector<float>& pts, float x0, float y0, float x1, float y1, float z, float step = 0.05f) {
  const float len = std::hypot(x1 - x0, y1 - y0);
  const int n = std::max(1, static_cast<int>(std::ceil(len / step)));
  for (int i = 0; i <= n; ++i) {
    const float u = static_cast<float>(i) / n;
    for (float h = 0.1f; h <= 2.0f; h += 0.1f)
      pts.insert(pts.end(), {x0 + u * (x1 - x0), y0 + u * (y1 - y0), z + h});
  }
}

// A box obstacle (a bin) of plan size [x0,x1] x [y0,y1] and height `height` above z:
// points on its four sides.
inline void add_box(std::vector<float>& pts, float x0, float y0, float x1, float y1, float z, float height,
                    float step = 0.05f) {
  for (float h = 0.1f; h <= height; h += 0.1f) {
    for (float x = x0; x <= x1 + 1e-4f; x += step) {
      pts.insert(pts.end(), {x, y0, z + h});
      pts.insert(pts.end(), {x, y1, z + h});
    }
    for (float y = y0; y <= y1 + 1e-4f; y += step) {
      pts.insert(pts.end(), {x0, y, z + h});
      pts.insert(pts.end(), {x1, y, z + h});
    }
  }
}

// L-shaped corridor of width w: along +x from (0,0) to (L1,0), then along +y to (L1,L2);
// medial chain of nodes every `spacing` (radius w/2), walls on both sides. Returns the
// start node (0) and the goal node.
struct Corridor {
  env::NavGraph graph;
  std::vector<float> walls;
  std::int32_t start = 0, goal = 0;
};
inline Corridor l_corridor(float L1, float L2, float w, float spacing = 0.3f) {
  GraphBuilder b;
  const float hw = w / 2;
  const std::int32_t a = b.node(0, 0, 0, hw);
  const std::int32_t corner = b.node(L1, 0, 0, hw);
  const std::int32_t end = b.node(L1, L2, 0, hw);
  b.chain(a, corner, spacing, hw);
  b.chain(corner, end, spacing, hw);
  Corridor c;
  c.graph = b.build();
  c.start = a;
  c.goal = end;
  // Outer wall: y = -hw from x = -hw to L1 + hw, then x = L1 + hw up to L2.
  add_wall(c.walls, -hw, -hw, L1 + hw, -hw, 0);
  add_wall(c.walls, L1 + hw, -hw, L1 + hw, L2, 0);
  // Inner wall: y = +hw from x = -hw to L1 - hw, then x = L1 - hw up to L2.
  add_wall(c.walls, -hw, hw, L1 - hw, hw, 0);
  add_wall(c.walls, L1 - hw, hw, L1 - hw, L2, 0);
  // Back wall at the start.
  add_wall(c.walls, -hw, -hw, -hw, hw, 0);
  return c;
}

}  // namespace asiswalk::test
