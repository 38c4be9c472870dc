#include "asiswalk/route/components.hpp"

#include <algorithm>
#include <limits>

namespace asiswalk::route {

GraphComponents connected_components(const env::NavGraph& g, const std::uint8_t* node_ok,
                                     const std::uint8_t* edge_ok) {
  const std::int32_t v = static_cast<std::int32_t>(g.node_count());
  GraphComponents out;
  out.node_component.assign(v, -1);
  std::vector<std::int32_t> stack;
  for (std::int32_t seed = 0; seed < v; ++seed) {
    if (out.node_component[seed] >= 0 || (node_ok && !node_ok[seed])) continue;
    const std::int32_t id = out.count++;
    out.node_component[seed] = id;
    stack.assign(1, seed);
    while (!stack.empty()) {
      const std::int32_t a = stack.back();
      stack.pop_back();
      for (std::int32_t j = g.indptr[a]; j < g.indptr[a + 1]; ++j) {
        const std::int32_t b = g.indices[j];
        if (out.node_component[b] >= 0 || (node_ok && !node_ok[b]) || (edge_ok && !edge_ok[j]))
          continue;
        out.node_component[b] = id;
        stack.push_back(b);
      }
    }
  }
  return out;
}

ComponentSummary summarise_component(const env::NavGraph& g, const GraphComponents& c,
                                     std::int32_t id) {
  ComponentSummary s;
  s.id = id;
  if (id < 0) return s;
  const float inf = std::numeric_limits<float>::infinity();
  s.bbox_min = {inf, inf, inf};
  s.bbox_max = {-inf, -inf, -inf};
  double sum[3] = {0, 0, 0};
  for (std::size_t i = 0; i < c.node_component.size(); ++i) {
    if (c.node_component[i] != id) continue;
    ++s.node_count;
    for (int d = 0; d < 3; ++d) {
      const float x = g.node_position[3 * i + d];
      s.bbox_min[d] = std::min(s.bbox_min[d], x);
      s.bbox_max[d] = std::max(s.bbox_max[d], x);
      sum[d] += x;
    }
  }
  if (s.node_count > 0)
    for (int d = 0; d < 3; ++d) s.centroid[d] = static_cast<float>(sum[d] / s.node_count);
  return s;
}

}  // namespace asiswalk::route
