#pragma once
// Connected components of the (allowed part of the) navigation graph, so that an
// unreachable goal can be explained: which component each end is in, how many
// nodes it has and where it is.
#include <array>
#include <cstdint>
#include <vector>

#include "asiswalk/env/nav_graph.hpp"

namespace asiswalk::route {

struct GraphComponents {
  std::vector<std::int32_t> node_component;  // V, component id, -1 for excluded nodes
  std::int32_t count = 0;                    // ids 0..count-1, numbered by their smallest node
};

// node_ok / edge_ok may be null (everything allowed).
GraphComponents connected_components(const env::NavGraph& graph, const std::uint8_t* node_ok,
                                     const std::uint8_t* edge_ok);

struct ComponentSummary {
  std::int32_t id = -1;
  std::int32_t node_count = 0;
  std::array<float, 3> bbox_min{0, 0, 0}, bbox_max{0, 0, 0}, centroid{0, 0, 0};  // metres
};

ComponentSummary summarise_component(const env::NavGraph& graph, const GraphComponents& components,
                                     std::int32_t id);

}  // namespace asiswalk::route
