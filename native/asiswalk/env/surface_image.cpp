#include "asiswalk/env/surface_image.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace asiswalk::env {

int ImageGrid::col(float x) const {
  return static_cast<int>(static_cast<std::int64_t>(std::floor(x / cell)) - ix0);
}
int ImageGrid::row(float y) const {
  return static_cast<int>(static_cast<std::int64_t>(std::floor(y / cell)) - iy0);
}

ImageGrid make_image_grid(float xmin, float ymin, float xmax, float ymax, float cell, int margin) {
  ImageGrid g;
  g.cell = cell;
  g.ix0 = static_cast<std::int64_t>(std::floor(xmin / cell)) - margin;
  g.iy0 = static_cast<std::int64_t>(std::floor(ymin / cell)) - margin;
  g.nx = static_cast<int>(static_cast<std::int64_t>(std::floor(xmax / cell)) + margin + 1 - g.ix0);
  g.ny = static_cast<int>(static_cast<std::int64_t>(std::floor(ymax / cell)) + margin + 1 - g.iy0);
  return g;
}

std::size_t fill_small_holes(std::vector<std::uint8_t>& mask, const ImageGrid& grid,
                             std::size_t max_area_cells,
                             const std::vector<std::uint8_t>& keep_open) {
  const int nx = grid.nx, ny = grid.ny;
  std::vector<std::uint8_t> seen(mask.size(), 0);
  std::vector<int> component, stack;
  std::size_t filled = 0;
  for (int start = 0; start < nx * ny; ++start) {
    if (mask[start] || seen[start]) continue;
    component.clear();
    stack.assign(1, start);
    seen[start] = 1;
    bool border = false, blocked = false;
    while (!stack.empty()) {
      int c = stack.back();
      stack.pop_back();
      component.push_back(c);
      int x = c % nx, y = c / nx;
      if (x == 0 || y == 0 || x == nx - 1 || y == ny - 1) border = true;
      if (!keep_open.empty() && keep_open[c]) blocked = true;
      const int dx[4] = {1, -1, 0, 0}, dy[4] = {0, 0, 1, -1};
      for (int k = 0; k < 4; ++k) {
        int u = x + dx[k], v = y + dy[k];
        if (!grid.inside(u, v)) continue;
        int n = grid.index(u, v);
        if (!mask[n] && !seen[n]) {
          seen[n] = 1;
          stack.push_back(n);
        }
      }
    }
    if (!border && !blocked && component.size() <= max_area_cells) {
      for (int c : component) mask[c] = 1;
      filled += component.size();
    }
  }
  return filled;
}

namespace {

// 1-D squared distance transform of f (Felzenszwalb & Huttenlocher 2012).
void dt1d(const std::vector<float>& f, std::vector<float>& d, std::vector<int>& v,
          std::vector<float>& z, int n) {
  const float inf = std::numeric_limits<float>::infinity();
  int k = 0;
  v[0] = 0;
  z[0] = -inf;
  z[1] = inf;
  for (int q = 1; q < n; ++q) {
    if (f[q] == inf) continue;
    if (f[v[k]] == inf) {
      v[k] = q;
      continue;
    }
    float s;
    while (true) {
      s = ((f[q] + float(q) * q) - (f[v[k]] + float(v[k]) * v[k])) / (2.0f * q - 2.0f * v[k]);
      if (s <= z[k] && k > 0) {
        --k;
      } else {
        break;
      }
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = inf;
  }
  if (f[v[0]] == inf) {
    for (int q = 0; q < n; ++q) d[q] = inf;
    return;
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    float dq = float(q - v[k]);
    d[q] = dq * dq + f[v[k]];
  }
}

}  // namespace

std::vector<float> distance_to_edge(const std::vector<std::uint8_t>& mask, const ImageGrid& grid) {
  // Pad by one cell of background so the image border is an edge.
  const int nx = grid.nx + 2, ny = grid.ny + 2;
  const float inf = std::numeric_limits<float>::infinity();
  std::vector<float> g(static_cast<std::size_t>(nx) * ny, 0.0f);
  for (int y = 0; y < grid.ny; ++y)
    for (int x = 0; x < grid.nx; ++x)
      g[(y + 1) * nx + (x + 1)] = mask[grid.index(x, y)] ? inf : 0.0f;
  const int n = std::max(nx, ny);
  std::vector<float> f(n), d(n), z(n + 1);
  std::vector<int> v(n);
  for (int x = 0; x < nx; ++x) {
    for (int y = 0; y < ny; ++y) f[y] = g[y * nx + x];
    dt1d(f, d, v, z, ny);
    for (int y = 0; y < ny; ++y) g[y * nx + x] = d[y];
  }
  for (int y = 0; y < ny; ++y) {
    for (int x = 0; x < nx; ++x) f[x] = g[y * nx + x];
    dt1d(f, d, v, z, nx);
    for (int x = 0; x < nx; ++x) g[y * nx + x] = d[x];
  }
  std::vector<float> out(mask.size());
  for (int y = 0; y < grid.ny; ++y)
    for (int x = 0; x < grid.nx; ++x)
      out[grid.index(x, y)] = std::sqrt(g[(y + 1) * nx + (x + 1)]);
  return out;
}

std::vector<std::uint8_t> thin_zhang_suen(const std::vector<std::uint8_t>& mask,
                                          const ImageGrid& grid) {
  const int nx = grid.nx, ny = grid.ny;
  std::vector<std::uint8_t> img(mask.size());
  for (std::size_t i = 0; i < mask.size(); ++i) img[i] = mask[i] ? 1 : 0;
  auto at = [&](int x, int y) -> int { return grid.inside(x, y) ? img[grid.index(x, y)] : 0; };
  std::vector<int> candidates, removal;
  for (int i = 0; i < nx * ny; ++i)
    if (img[i]) candidates.push_back(i);
  bool changed = true;
  while (changed) {
    changed = false;
    for (int pass = 0; pass < 2; ++pass) {
      removal.clear();
      for (int c : candidates) {
        if (!img[c]) continue;
        int x = c % nx, y = c / nx;
        // P2..P9 clockwise from north (y+1 is north).
        int p[8] = {at(x, y + 1), at(x + 1, y + 1), at(x + 1, y), at(x + 1, y - 1),
                    at(x, y - 1), at(x - 1, y - 1), at(x - 1, y), at(x - 1, y + 1)};
        int b = 0, a = 0;
        for (int k = 0; k < 8; ++k) {
          b += p[k];
          if (p[k] == 0 && p[(k + 1) % 8] == 1) ++a;
        }
        if (b < 2 || b > 6 || a != 1) continue;
        if (pass == 0) {
          if (p[0] * p[2] * p[4] != 0 || p[2] * p[4] * p[6] != 0) continue;
        } else {
          if (p[0] * p[2] * p[6] != 0 || p[0] * p[4] * p[6] != 0) continue;
        }
        removal.push_back(c);
      }
      for (int c : removal) img[c] = 0;
      if (!removal.empty()) changed = true;
    }
    candidates.erase(std::remove_if(candidates.begin(), candidates.end(),
                                    [&](int c) { return !img[c]; }),
                     candidates.end());
  }
  return img;
}

}  // namespace asiswalk::env
