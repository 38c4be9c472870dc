#include "asiswalk/env/build_nav_graph.hpp"
#include "asiswalk/env/surface_members.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <string>

#include "asiswalk/env/kd_index.hpp"
#include "asiswalk/env/plane_fit.hpp"
#include "asiswalk/env/surface_image.hpp"
#include "asiswalk/error.hpp"

namespace asiswalk::env {

namespace {

void check_range(const char* name, float v, float lo, float hi, bool lo_open, bool hi_open) {
  bool ok = std::isfinite(v) && (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  if (!ok)
    throw ParameterError(std::string("NavGraphOptions.") + name,
                         "must be in " + std::string(lo_open ? "(" : "[") + std::to_string(lo) +
                             ", " + std::to_string(hi) + (hi_open ? ")" : "]") + ", got " +
                             std::to_string(v));
}

bool finite3(const float* p) {
  return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
}

// One node while the graph is assembled.
struct Node {
  float x, y, z, radius, slope;
  std::int32_t surface, kind;
};

// What the inter-surface pass needs to know about one surface's image.
struct SurfaceRaster {
  ImageGrid grid;
  std::vector<std::uint8_t> mask;   // free walk cells after filling
  std::vector<float> height;        // z per cell (mean of points, else plane)
  float zmin = 0, zmax = 0;
  std::vector<std::int32_t> nodes;  // global node ids on this surface
  bool used = false;
};

struct Branch {
  int a, b;                 // cluster ids at the ends
  std::vector<int> pixels;  // interior pixels, from a to b
  bool alive = true;
};

// Union-find over cluster ids.
int find_root(std::vector<int>& parent, int i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

const int kDx[8] = {1, 1, 0, -1, -1, -1, 0, 1};
const int kDy[8] = {0, 1, 1, 1, 0, -1, -1, -1};

}  // namespace

void validate(const NavGraphOptions& o) {
  check_range("cell_size", o.cell_size, 0.005f, 1.0f, true, false);
  check_range("max_hole_area", o.max_hole_area, 0.0f, 100.0f, false, false);
  check_range("node_spacing", o.node_spacing, o.cell_size, 10.0f, false, false);
  check_range("body_band_max", o.body_band_max, 0.0f, 5.0f, true, false);
  check_range("body_band_min", o.body_band_min, 0.0f, o.body_band_max, false, true);
  check_range("max_radius", o.max_radius, 0.0f, 1000.0f, true, false);
  check_range("max_step_height", o.max_step_height, 0.0f, 1.0f, false, false);
  check_range("connect_gap", o.connect_gap, 0.0f, 1.0f, false, false);
  check_range("min_passage_width", o.min_passage_width, 0.0f, 10.0f, false, false);
  check_range("min_region_area", o.min_region_area, 0.0f, 1e6f, false, false);
  check_range("prune_factor", o.prune_factor, 0.0f, 10.0f, false, false);
  check_range("slope_radius", o.slope_radius, 0.0f, 5.0f, true, false);
  check_range("ramp_min_slope_deg", o.ramp_min_slope_deg, 0.0f, 45.0f, false, false);
}

NavGraphResult build_nav_graph(const float* points, std::size_t count,
                               const std::int32_t* point_surface, std::int32_t surface_count,
                               const std::vector<std::uint8_t>& surface_is_tread,
                               const NavGraphOptions& o, Progress* progress) {
  validate(o);
  auto members = surface_members(points, point_surface, count, surface_count);
  if (!surface_is_tread.empty() && surface_is_tread.size() != std::size_t(surface_count))
    throw ParameterError("surface_is_tread", "must be empty or have surface_count entries");

  // Points sorted by x, so each surface scans only the slab of Q it can see.
  std::vector<std::int32_t> by_x;
  by_x.reserve(count);
  for (std::size_t i = 0; i < count; ++i)
    if (finite3(points + 3 * i)) by_x.push_back(std::int32_t(i));
  std::stable_sort(by_x.begin(), by_x.end(),
                   [&](std::int32_t a, std::int32_t b) { return points[3 * a] < points[3 * b]; });

  NavGraphResult result;
  std::vector<Node> nodes;
  std::map<std::pair<int, int>, std::array<float, 3>> edges;  // (a<b) -> region centroid
  std::vector<SurfaceRaster> rasters(surface_count);
  std::vector<std::uint8_t> is_obstacle(count, 0);
  const float cell = o.cell_size;
  const float cell2 = cell * cell;

  for (std::int32_t k = 0; k < surface_count; ++k) {
    report(progress, 0.9 * double(k) / std::max(1, surface_count), "nav_graph");
    const auto& idx = members[k];
    if (idx.size() < 3) continue;
    PlaneFit plane = fit_plane(points, idx);
    float xmin = std::numeric_limits<float>::max(), ymin = xmin, zmin = xmin;
    float xmax = -xmin, ymax = -xmin, zmax = -xmin;
    for (auto i : idx) {
      const float* p = points + 3 * i;
      xmin = std::min(xmin, p[0]); xmax = std::max(xmax, p[0]);
      ymin = std::min(ymin, p[1]); ymax = std::max(ymax, p[1]);
      zmin = std::min(zmin, p[2]); zmax = std::max(zmax, p[2]);
    }
    SurfaceRaster& R = rasters[k];
    R.grid = make_image_grid(xmin, ymin, xmax, ymax, cell, 2);
    const ImageGrid& G = R.grid;
    const std::size_t ncell = std::size_t(G.nx) * G.ny;
    if (ncell > 400000000ull)
      throw ParameterError("NavGraphOptions.cell_size",
                           "surface " + std::to_string(k) + " would need an image of " +
                               std::to_string(ncell) + " cells; use a larger cell");
    R.zmin = zmin;
    R.zmax = zmax;
    std::vector<double> zsum(ncell, 0.0);
    std::vector<std::int32_t> zcount(ncell, 0);
    for (auto i : idx) {
      const float* p = points + 3 * i;
      int c = G.index(G.col(p[0]), G.row(p[1]));
      zsum[c] += p[2];
      ++zcount[c];
    }
    R.mask.assign(ncell, 0);
    R.height.assign(ncell, 0.0f);
    for (int y = 0; y < G.ny; ++y)
      for (int x = 0; x < G.nx; ++x) {
        int c = G.index(x, y);
        if (zcount[c]) {
          R.mask[c] = 1;
          R.height[c] = float(zsum[c] / zcount[c]);
        } else {
          R.height[c] = float(plane.z_at(G.cx(x), G.cy(y)));
        }
      }

    // Obstacles: points of Q (any label but k) in the body band above this surface.
    const float reach = std::min(o.max_radius, 0.5f * std::max(xmax - xmin, ymax - ymin) + 2 * cell);
    std::vector<float> obstacle_xy;
    std::vector<std::uint8_t> blocked(ncell, 0);
    auto lo = std::lower_bound(by_x.begin(), by_x.end(), xmin - reach,
                               [&](std::int32_t a, float v) { return points[3 * a] < v; });
    for (auto it = lo; it != by_x.end() && points[3 * *it] <= xmax + reach; ++it) {
      std::int32_t i = *it;
      if (point_surface[i] == k) continue;
      const float* p = points + 3 * i;
      if (p[1] < ymin - reach || p[1] > ymax + reach) continue;
      int x = G.col(p[0]), y = G.row(p[1]);
      float base = G.inside(x, y) ? R.height[G.index(x, y)] : float(plane.z_at(p[0], p[1]));
      float h = p[2] - base;
      if (h < o.body_band_min || h > o.body_band_max) continue;
      obstacle_xy.push_back(p[0]);
      obstacle_xy.push_back(p[1]);
      is_obstacle[i] = 1;
      if (G.inside(x, y)) blocked[G.index(x, y)] = 1;
    }
    // Cells with an obstacle above are not free (the medial axis avoids them), but
    // they stay walk surface for the edge distance: the obstacle distance is exact.
    std::vector<std::uint8_t> under_obstacle(ncell, 0);
    for (std::size_t c = 0; c < ncell; ++c)
      if (blocked[c]) {
        under_obstacle[c] = R.mask[c];
        R.mask[c] = 0;
      }
    result.filled_hole_cells +=
        fill_small_holes(R.mask, G, std::size_t(o.max_hole_area / cell2 + 1e-6), blocked);

    // Drop pieces smaller than min_region_area (8-connected).
    {
      std::vector<std::uint8_t> seen(ncell, 0);
      std::vector<int> comp, stack;
      const std::size_t min_cells = std::size_t(std::ceil(o.min_region_area / cell2 - 1e-6));
      for (std::size_t s = 0; s < ncell; ++s) {
        if (!R.mask[s] || seen[s]) continue;
        comp.clear();
        stack.assign(1, int(s));
        seen[s] = 1;
        while (!stack.empty()) {
          int c = stack.back();
          stack.pop_back();
          comp.push_back(c);
          int x = c % G.nx, y = c / G.nx;
          for (int d = 0; d < 8; ++d) {
            int u = x + kDx[d], v = y + kDy[d];
            if (!G.inside(u, v)) continue;
            int n = G.index(u, v);
            if (R.mask[n] && !seen[n]) {
              seen[n] = 1;
              stack.push_back(n);
            }
          }
        }
        if (comp.size() < min_cells)
          for (int c : comp) R.mask[c] = 0;
      }
    }

    // For the edge distance, the strip between the walk surface and an obstacle (PCA
    // normals tilt where floor meets wall, so W_k stops a few cm short of it) is not an
    // edge: there the obstacle distance is the clearance. Cells within connect_gap of a
    // blocked cell count as walk; a real drop-off (no wall) stays an edge.
    std::vector<std::uint8_t> walk = R.mask;
    {
      const int g = std::max(1, int(std::ceil(o.connect_gap / cell)));
      for (int y = 0; y < G.ny; ++y)
        for (int x = 0; x < G.nx; ++x) {
          if (!blocked[G.index(x, y)]) continue;
          for (int v = std::max(0, y - g); v <= std::min(G.ny - 1, y + g); ++v)
            for (int u = std::max(0, x - g); u <= std::min(G.nx - 1, x + g); ++u)
              walk[G.index(u, v)] = 1;
        }
    }
    for (std::size_t c = 0; c < ncell; ++c) walk[c] |= under_obstacle[c];
    // Cell centre to the nearest empty cell's centre, plus half a cell to its near side.
    std::vector<float> edge_dist = distance_to_edge(walk, G);
    for (float& d : edge_dist) d += 0.5f;
    std::vector<std::uint8_t> skel = thin_zhang_suen(R.mask, G);
    KdIndex<2> obstacle_index(obstacle_xy.data(), obstacle_xy.size() / 2, 2);
    auto pixel_radius = [&](int c) {
      float q[2] = {G.cx(c % G.nx), G.cy(c / G.nx)};
      float r = std::min(edge_dist[c] * cell, o.max_radius);
      return std::min(r, obstacle_index.nearest(q).second);
    };

    // Skeleton graph: key pixels (end points, junctions) clustered, branches between them.
    std::vector<int> nbr_count(ncell, 0);
    std::vector<int> skel_pixels;
    for (int c = 0; c < int(ncell); ++c) {
      if (!skel[c]) continue;
      skel_pixels.push_back(c);
      int x = c % G.nx, y = c / G.nx;
      for (int d = 0; d < 8; ++d) {
        int u = x + kDx[d], v = y + kDy[d];
        if (G.inside(u, v) && skel[G.index(u, v)]) ++nbr_count[c];
      }
    }
    if (skel_pixels.empty()) continue;
    std::vector<int> cluster_of(ncell, -1);
    std::vector<int> parent;
    std::vector<int> key_pixels;
    for (int c : skel_pixels)
      if (nbr_count[c] != 2) {
        cluster_of[c] = int(parent.size());
        parent.push_back(int(parent.size()));
        key_pixels.push_back(c);
      }
    for (int c : key_pixels) {
      int x = c % G.nx, y = c / G.nx;
      for (int d = 0; d < 8; ++d) {
        int u = x + kDx[d], v = y + kDy[d];
        if (!G.inside(u, v)) continue;
        int n = G.index(u, v);
        if (cluster_of[n] >= 0) {
          int a = find_root(parent, cluster_of[c]), b = find_root(parent, cluster_of[n]);
          if (a != b) parent[std::max(a, b)] = std::min(a, b);
        }
      }
    }
    std::vector<Branch> branches;
    std::vector<std::uint8_t> visited(ncell, 0);
    auto trace = [&](int from, int first) {
      Branch br;
      br.a = find_root(parent, cluster_of[from]);
      int prev = from, cur = first;
      while (cluster_of[cur] < 0) {
        visited[cur] = 1;
        br.pixels.push_back(cur);
        int x = cur % G.nx, y = cur / G.nx, next = -1;
        for (int d = 0; d < 8 && next < 0; ++d) {
          int u = x + kDx[d], v = y + kDy[d];
          if (!G.inside(u, v)) continue;
          int n = G.index(u, v);
          if (skel[n] && n != prev && !(cluster_of[n] < 0 && visited[n])) next = n;
        }
        if (next < 0) break;  // closed onto itself
        prev = cur;
        cur = next;
      }
      br.b = cluster_of[cur] >= 0 ? find_root(parent, cluster_of[cur]) : br.a;
      branches.push_back(std::move(br));
    };
    for (int c : key_pixels) {
      int x = c % G.nx, y = c / G.nx;
      for (int d = 0; d < 8; ++d) {
        int u = x + kDx[d], v = y + kDy[d];
        if (!G.inside(u, v)) continue;
        int n = G.index(u, v);
        if (skel[n] && cluster_of[n] < 0 && !visited[n]) trace(c, n);
      }
    }
    // Closed loops with no key pixel: the first pixel becomes one.
    for (int c : skel_pixels) {
      if (cluster_of[c] >= 0 || visited[c]) continue;
      cluster_of[c] = int(parent.size());
      parent.push_back(int(parent.size()));
      key_pixels.push_back(c);
      int x = c % G.nx, y = c / G.nx;
      for (int d = 0; d < 8; ++d) {
        int u = x + kDx[d], v = y + kDy[d];
        if (!G.inside(u, v)) continue;
        int n = G.index(u, v);
        if (skel[n] && cluster_of[n] < 0 && !visited[n]) {
          trace(c, n);
          break;
        }
      }
    }
    // Cluster representative pixel: largest distance to the edge, then lowest index.
    const int nclusters = int(parent.size());
    std::vector<int> rep(nclusters, -1);
    for (int c : key_pixels) {
      int r = find_root(parent, cluster_of[c]);
      if (rep[r] < 0 || edge_dist[c] > edge_dist[rep[r]]) rep[r] = c;
    }
    std::vector<int> degree(nclusters, 0);
    for (const auto& br : branches) {
      ++degree[br.a];
      ++degree[br.b];
    }
    auto branch_length = [&](const Branch& br) {
      double len = 0;
      int prev = rep[br.a];
      auto step = [&](int from, int to) {
        double dx = (from % G.nx) - (to % G.nx), dy = (from / G.nx) - (to / G.nx);
        return std::sqrt(dx * dx + dy * dy) * cell;
      };
      for (int c : br.pixels) {
        len += step(prev, c);
        prev = c;
      }
      return len + step(prev, rep[br.b]);
    };
    // Prune spurs (end point to junction) that are boundary noise.
    std::vector<int> new_degree = degree;
    for (auto& br : branches) {
      if (br.a == br.b) continue;
      int end = -1, junction = -1;
      if (degree[br.a] == 1 && degree[br.b] >= 3) { end = br.a; junction = br.b; }
      if (degree[br.b] == 1 && degree[br.a] >= 3) { end = br.b; junction = br.a; }
      if (end < 0) continue;
      if (branch_length(br) < o.prune_factor * pixel_radius(rep[junction]) + cell) {
        br.alive = false;
        --new_degree[end];
        --new_degree[junction];
      }
    }
    // Node per surviving cluster (kept when it still has a branch, or had none).
    std::vector<int> cluster_node(nclusters, -1);
    std::vector<float> node_r;  // radius of local nodes, for spacing decisions
    std::vector<int> node_pixel;
    auto add_node = [&](int pixel) {
      Node n;
      n.x = G.cx(pixel % G.nx);
      n.y = G.cy(pixel / G.nx);
      n.z = R.height[pixel];
      n.radius = pixel_radius(pixel);
      // The medial pixel is the centre line to within half a cell: move the node within
      // its cell to where the clearance to the obstacle points is largest.
      if (obstacle_index.size() > 0) {
        const float cap = std::min(edge_dist[pixel] * cell, o.max_radius);
        const float here[2] = {n.x, n.y};
        float best = obstacle_index.nearest(here).second, bx = n.x, by = n.y;
        for (int j = -2; j <= 2; ++j)
          for (int i = -2; i <= 2; ++i) {
            float q[2] = {here[0] + 0.25f * i * cell, here[1] + 0.25f * j * cell};
            float d = obstacle_index.nearest(q).second;
            if (d > best + 1e-4f) { best = d; bx = q[0]; by = q[1]; }
          }
        n.x = bx;
        n.y = by;
        n.radius = std::min(best, cap);
      }
      n.slope = 0;
      n.surface = k;
      n.kind = 0;
      nodes.push_back(n);
      R.nodes.push_back(std::int32_t(nodes.size() - 1));
      node_pixel.push_back(pixel);
      return int(nodes.size() - 1);
    };
    for (int c : key_pixels) {
      int r = find_root(parent, cluster_of[c]);
      if (cluster_node[r] >= 0 || rep[r] != c) continue;
      if (degree[r] > 0 && new_degree[r] == 0) continue;
      cluster_node[r] = add_node(c);
    }
    auto add_edge = [&](int a, int b) {
      if (a == b) return;
      const Node &na = nodes[a], &nb = nodes[b];
      float dx = nb.x - na.x, dy = nb.y - na.y;
      float d = std::sqrt(dx * dx + dy * dy);
      // Centre of the common chord of the two cylinders (radical line), on the segment.
      float t = d > 1e-6f ? (d * d + na.radius * na.radius - nb.radius * nb.radius) / (2 * d * d)
                          : 0.5f;
      t = std::clamp(t, 0.0f, 1.0f);
      edges[{std::min(a, b), std::max(a, b)}] = {na.x + t * dx, na.y + t * dy,
                                                 na.z + t * (nb.z - na.z)};
    };
    for (const auto& br : branches) {
      if (!br.alive) continue;
      int last = cluster_node[br.a], end = cluster_node[br.b];
      if (last < 0 || end < 0) continue;
      double arc = 0;
      int prev = rep[br.a];
      std::vector<int> seq = br.pixels;
      seq.push_back(rep[br.b]);
      for (std::size_t s = 0; s < seq.size(); ++s) {
        int c = seq[s];
        double dx = (prev % G.nx) - (c % G.nx), dy = (prev / G.nx) - (c / G.nx);
        double step = std::sqrt(dx * dx + dy * dy) * cell;
        float r_here = s + 1 == seq.size() ? nodes[end].radius : pixel_radius(c);
        double limit = std::min<double>(o.node_spacing, 0.9 * (nodes[last].radius + r_here));
        if (arc + step > limit && s > 0 && seq[s - 1] != node_pixel[last - R.nodes.front()]) {
          // Place a node on the previous pixel: the next one would be too far.
          int nn = add_node(seq[s - 1]);
          add_edge(last, nn);
          last = nn;
          arc = step;
        } else {
          arc += step;
        }
        prev = c;
      }
      add_edge(last, end);
    }
    // Node height and slope from a local plane fit of W_k around the node.
    std::vector<float> surface_xy;
    surface_xy.reserve(2 * idx.size());
    for (auto i : idx) {
      surface_xy.push_back(points[3 * i]);
      surface_xy.push_back(points[3 * i + 1]);
    }
    KdIndex<2> surface_index(surface_xy.data(), idx.size(), 2);
    std::vector<std::pair<std::uint32_t, float>> near;
    std::vector<std::int32_t> local;
    const bool tread = !surface_is_tread.empty() && surface_is_tread[k];
    for (std::int32_t id : R.nodes) {
      Node& n = nodes[id];
      float q[2] = {n.x, n.y};
      surface_index.within(q, o.slope_radius, near);
      PlaneFit fit = plane;
      if (near.size() >= 6) {
        local.clear();
        for (auto& p : near) local.push_back(idx[p.first]);
        fit = fit_plane(points, local);
      }
      n.z = float(fit.z_at(n.x, n.y));
      n.slope = float(fit.slope_deg());
      n.kind = tread ? std::int32_t(NodeKind::StairTread)
                     : (n.slope > o.ramp_min_slope_deg ? std::int32_t(NodeKind::Ramp)
                                                       : std::int32_t(NodeKind::Floor));
    }
    R.used = !R.nodes.empty();
  }
  // The per-node z came from a refit; edge centroids of this pass used cell heights.
  for (auto& [key, centroid] : edges) {
    const Node &na = nodes[key.first], &nb = nodes[key.second];
    float dx = nb.x - na.x, dy = nb.y - na.y, d2 = dx * dx + dy * dy;
    float t = d2 > 1e-12f ? ((centroid[0] - na.x) * dx + (centroid[1] - na.y) * dy) / d2 : 0.5f;
    centroid[2] = na.z + std::clamp(t, 0.0f, 1.0f) * (nb.z - na.z);
  }

  // Surfaces at different heights: join where images touch within the step height.
  report(progress, 0.9, "nav_graph");
  const int reach_cells = int(std::ceil(o.connect_gap / cell)) + 1;
  const float reach_m = o.connect_gap + cell * 1.01f;
  for (std::int32_t i = 0; i < surface_count; ++i) {
    const SurfaceRaster& A = rasters[i];
    if (!A.used) continue;
    for (std::int32_t j = i + 1; j < surface_count; ++j) {
      const SurfaceRaster& B = rasters[j];
      if (!B.used) continue;
      if (A.zmin - o.max_step_height > B.zmax || B.zmin - o.max_step_height > A.zmax) continue;
      const std::int64_t ax1 = A.grid.ix0 + A.grid.nx, ay1 = A.grid.iy0 + A.grid.ny;
      const std::int64_t bx1 = B.grid.ix0 + B.grid.nx, by1 = B.grid.iy0 + B.grid.ny;
      if (A.grid.ix0 > bx1 + reach_cells || B.grid.ix0 > ax1 + reach_cells ||
          A.grid.iy0 > by1 + reach_cells || B.grid.iy0 > ay1 + reach_cells)
        continue;
      // Contact cells of A: boundary cells with a cell of B close by within the step height.
      struct Contact { int x, y; float z; };
      std::vector<Contact> contacts;
      for (int y = 0; y < A.grid.ny; ++y)
        for (int x = 0; x < A.grid.nx; ++x) {
          int c = A.grid.index(x, y);
          if (!A.mask[c]) continue;
          bool boundary = false;
          for (int d = 0; d < 8 && !boundary; ++d) {
            int u = x + kDx[d], v = y + kDy[d];
            boundary = !A.grid.inside(u, v) || !A.mask[A.grid.index(u, v)];
          }
          if (!boundary) continue;
          std::int64_t gx = A.grid.ix0 + x, gy = A.grid.iy0 + y;
          float best = std::numeric_limits<float>::max(), zb = 0;
          for (int dy = -reach_cells; dy <= reach_cells; ++dy)
            for (int dx = -reach_cells; dx <= reach_cells; ++dx) {
              if ((dx * dx + dy * dy) * cell2 > reach_m * reach_m) continue;
              int u = int(gx + dx - B.grid.ix0), v = int(gy + dy - B.grid.iy0);
              if (!B.grid.inside(u, v) || !B.mask[B.grid.index(u, v)]) continue;
              float dz = std::abs(B.height[B.grid.index(u, v)] - A.height[c]);
              if (dz <= o.max_step_height && dz < best) {
                best = dz;
                zb = B.height[B.grid.index(u, v)];
              }
            }
          if (best <= o.max_step_height) contacts.push_back({x, y, 0.5f * (A.height[c] + zb)});
        }
      if (contacts.empty()) continue;
      // Crossings: contact cells grouped with a one-cell tolerance.
      std::vector<int> comp(contacts.size(), -1);
      int ncomp = 0;
      for (std::size_t s = 0; s < contacts.size(); ++s) {
        if (comp[s] >= 0) continue;
        std::vector<std::size_t> stack{s};
        comp[s] = ncomp;
        while (!stack.empty()) {
          std::size_t c = stack.back();
          stack.pop_back();
          for (std::size_t t = 0; t < contacts.size(); ++t)
            if (comp[t] < 0 && std::abs(contacts[t].x - contacts[c].x) <= 2 &&
                std::abs(contacts[t].y - contacts[c].y) <= 2) {
              comp[t] = ncomp;
              stack.push_back(t);
            }
        }
        ++ncomp;
      }
      for (int g = 0; g < ncomp; ++g) {
        std::vector<std::array<float, 3>> cells;
        for (std::size_t s = 0; s < contacts.size(); ++s)
          if (comp[s] == g)
            cells.push_back({A.grid.cx(contacts[s].x), A.grid.cy(contacts[s].y), contacts[s].z});
        // Width of the crossing: extent along its principal plan axis.
        double mx = 0, my = 0;
        for (auto& c : cells) { mx += c[0]; my += c[1]; }
        mx /= cells.size();
        my /= cells.size();
        double sxx = 0, sxy = 0, syy = 0;
        for (auto& c : cells) {
          sxx += (c[0] - mx) * (c[0] - mx);
          sxy += (c[0] - mx) * (c[1] - my);
          syy += (c[1] - my) * (c[1] - my);
        }
        double ang = 0.5 * std::atan2(2 * sxy, sxx - syy);
        double ux = std::cos(ang), uy = std::sin(ang), lo = 1e30, hi = -1e30;
        for (auto& c : cells) {
          double t = (c[0] - mx) * ux + (c[1] - my) * uy;
          lo = std::min(lo, t);
          hi = std::max(hi, t);
        }
        // The body must fit through the crossing; a fragment smaller than that (an
        // occlusion shadow cut a piece off a floor) joins if the whole of it touches.
        const float frag = std::min(
            std::max(A.grid.nx, A.grid.ny) - 4, std::max(B.grid.nx, B.grid.ny) - 4) * cell;
        if (hi - lo + cell < std::min(o.min_passage_width, 0.8f * frag)) continue;
        auto dist_to_cells = [&](const Node& n) {
          float best = std::numeric_limits<float>::max();
          for (auto& c : cells) best = std::min(best, std::hypot(c[0] - n.x, c[1] - n.y));
          return best;
        };
        std::vector<int> near_a, near_b;
        for (int id : A.nodes)
          if (dist_to_cells(nodes[id]) <= nodes[id].radius + o.connect_gap + cell) near_a.push_back(id);
        for (int id : B.nodes)
          if (dist_to_cells(nodes[id]) <= nodes[id].radius + o.connect_gap + cell) near_b.push_back(id);
        auto link = [&](int a, int b) {
          const Node &na = nodes[a], &nb = nodes[b];
          float mxn = 0.5f * (na.x + nb.x), myn = 0.5f * (na.y + nb.y);
          std::size_t best = 0;
          float bd = std::numeric_limits<float>::max();
          for (std::size_t s = 0; s < cells.size(); ++s) {
            float d = std::hypot(cells[s][0] - mxn, cells[s][1] - myn);
            if (d < bd) { bd = d; best = s; }
          }
          auto key = std::make_pair(std::min(a, b), std::max(a, b));
          if (!edges.count(key)) edges[key] = cells[best];
        };
        bool linked = false;
        auto nearest_of = [&](int from, const std::vector<int>& pool) {
          int best = -1;
          float bd = std::numeric_limits<float>::max();
          for (int id : pool) {
            float d = std::hypot(nodes[id].x - nodes[from].x, nodes[id].y - nodes[from].y);
            if (d < bd) { bd = d; best = id; }
          }
          return std::make_pair(best, bd);
        };
        for (int a : near_a) {
          auto [b, d] = nearest_of(a, near_b);
          if (b >= 0 && d <= nodes[a].radius + nodes[b].radius + o.connect_gap + cell) {
            link(a, b);
            linked = true;
          }
        }
        for (int b : near_b) {
          auto [a, d] = nearest_of(b, near_a);
          if (a >= 0 && d <= nodes[a].radius + nodes[b].radius + o.connect_gap + cell) {
            link(a, b);
            linked = true;
          }
        }
        if (!linked) {
          // The pair closest to the crossing, whatever the radii.
          int best_a = -1, best_b = -1;
          float bd = std::numeric_limits<float>::max();
          for (int a : A.nodes) {
            float d = dist_to_cells(nodes[a]);
            if (d < bd) { bd = d; best_a = a; }
          }
          bd = std::numeric_limits<float>::max();
          for (int b : B.nodes) {
            float d = dist_to_cells(nodes[b]);
            if (d < bd) { bd = d; best_b = b; }
          }
          if (best_a >= 0 && best_b >= 0) link(best_a, best_b);
        }
      }
    }
  }

  // Flat CSR, neighbours ascending.
  NavGraph& g = result.graph;
  const std::size_t V = nodes.size();
  for (const Node& n : nodes) {
    g.node_position.insert(g.node_position.end(), {n.x, n.y, n.z});
    g.node_radius.push_back(n.radius);
    g.node_step_height.push_back(o.max_step_height);
    g.node_surface.push_back(n.surface);
    g.node_kind.push_back(n.kind);
    g.node_slope_deg.push_back(n.slope);
  }
  std::vector<std::vector<std::pair<int, std::array<float, 3>>>> adj(V);
  for (const auto& [key, centroid] : edges) {
    adj[key.first].push_back({key.second, centroid});
    adj[key.second].push_back({key.first, centroid});
  }
  g.indptr.assign(V + 1, 0);
  for (std::size_t v = 0; v < V; ++v) {
    auto& list = adj[v];
    std::sort(list.begin(), list.end(), [](auto& a, auto& b) { return a.first < b.first; });
    g.indptr[v + 1] = g.indptr[v] + std::int32_t(list.size());
    for (auto& [w, c] : list) {
      g.indices.push_back(w);
      g.edge_region_centroid.insert(g.edge_region_centroid.end(), c.begin(), c.end());
      const Node &a = nodes[v], &b = nodes[w];
      g.edge_length.push_back(std::sqrt((b.x - a.x) * (b.x - a.x) + (b.y - a.y) * (b.y - a.y) +
                                        (b.z - a.z) * (b.z - a.z)));
      g.edge_rise.push_back(b.z - a.z);
    }
  }
  for (std::size_t i = 0; i < count; ++i)
    if (is_obstacle[i]) result.obstacle_point_indices.push_back(std::int32_t(i));
  report(progress, 1.0, "nav_graph");
  return result;
}

}  // namespace asiswalk::env
