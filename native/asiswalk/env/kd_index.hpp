#pragma once
// The env stages' view of the project's kd-tree (cloud/kd_tree.hpp, the one wrapper of
// nanoflann 1.4.3): a tree over the caller's float rows (no copy), in 2-D (plan, x y)
// or 3-D, with the three queries the graph, stair and ramp stages use. Distances in
// and out are in metres.
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include "asiswalk/cloud/kd_tree.hpp"

namespace asiswalk::env {

template <int Dim>
class KdIndex {
 public:
  // `count` rows of `stride` floats starting at `data`; the first Dim of each row are
  // the coordinates. The memory must outlive the index.
  KdIndex(const float* data, std::size_t count, std::size_t stride) : tree_(data, count, stride) {}
  KdIndex(const KdIndex&) = delete;
  KdIndex& operator=(const KdIndex&) = delete;

  std::size_t size() const { return tree_.size(); }

  // The nearest row and its distance; {-1, +inf} when the index is empty.
  std::pair<std::int32_t, float> nearest(const float* query) const {
    std::uint32_t index = 0;
    float d = 0;
    if (tree_.knn(query, 1, &index, &d) == 0) return {-1, std::numeric_limits<float>::infinity()};
    return {static_cast<std::int32_t>(tree_.row(index)), d};
  }

  // Up to k nearest rows, nearest first; distances in metres.
  void knn(const float* query, std::size_t k, std::vector<std::uint32_t>& indices,
           std::vector<float>& distances) const {
    indices.resize(k);
    distances.resize(k);
    std::size_t found = k ? tree_.knn(query, k, indices.data(), distances.data()) : 0;
    indices.resize(found);
    distances.resize(found);
  }

  // All rows within `radius` metres, sorted nearest first (index, distance in metres).
  void within(const float* query, float radius,
              std::vector<std::pair<std::uint32_t, float>>& out) const {
    tree_.radius(query, radius, out, true);
  }

 private:
  cloud::KdTree<Dim> tree_;
};

}  // namespace asiswalk::env
