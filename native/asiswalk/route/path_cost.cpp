#include "asiswalk/route/path_cost.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "asiswalk/error.hpp"

namespace asiswalk::route {

void check_preference(const PathPreference& p) {
  if (!(p.beta_distance >= 0 && p.beta_distance <= 1))
    throw ParameterError("beta", "β1 (distance) must be in [0, 1], got " + std::to_string(p.beta_distance));
  if (!(p.beta_narrowness >= 0 && p.beta_narrowness <= 1))
    throw ParameterError("beta", "β2 (narrowness) must be in [0, 1], got " + std::to_string(p.beta_narrowness));
  if (!(p.tight_radius_m >= 0) || !(p.open_radius_m > p.tight_radius_m) || !std::isfinite(p.open_radius_m))
    throw ParameterError("open_radius_m", "must be finite and greater than tight_radius_m >= 0");
}

float node_narrowness(float r, const PathPreference& p) {
  const float n = (p.open_radius_m - r) / (p.open_radius_m - p.tight_radius_m);
  return std::clamp(n, 0.0f, 1.0f);
}

double weighted_cost(const PathCost& c, const PathPreference& p) {
  return p.beta_distance * c.length_m + p.beta_narrowness * c.narrow_length_m + 1e-6 * c.length_m;
}

std::int32_t find_edge(const env::NavGraph& g, std::int32_t a, std::int32_t b) {
  for (std::int32_t j = g.indptr[a]; j < g.indptr[a + 1]; ++j)
    if (g.indices[j] == b) return j;
  return -1;
}

PathCost path_cost(const env::NavGraph& g, const std::int32_t* nodes, std::size_t count,
                   const PathPreference& p) {
  PathCost c;
  const std::int32_t v = static_cast<std::int32_t>(g.node_count());
  for (std::size_t i = 0; i < count; ++i)
    if (nodes[i] < 0 || nodes[i] >= v)
      throw ParameterError("path", "entry " + std::to_string(i) + " is not a node");
  for (std::size_t i = 0; i + 1 < count; ++i) {
    const std::int32_t j = find_edge(g, nodes[i], nodes[i + 1]);
    if (j < 0)
      throw ParameterError("path", "nodes " + std::to_string(nodes[i]) + " and " +
                                       std::to_string(nodes[i + 1]) + " are not adjacent");
    const double l = g.edge_length[j];
    const double n = 0.5 * (node_narrowness(g.node_radius[nodes[i]], p) +
                            node_narrowness(g.node_radius[nodes[i + 1]], p));
    c.length_m += l;
    c.narrow_length_m += l * n;
  }
  return c;
}

void normalise_cost_vectors(std::vector<RankedPath>& paths, double ref) {
  for (auto& path : paths) {
    if (ref > 0)
      path.cost_vector = {static_cast<float>(path.cost.length_m / ref),
                          static_cast<float>(path.cost.narrow_length_m / ref)};
    else
      path.cost_vector = {0, 0};
  }
}

}  // namespace asiswalk::route
