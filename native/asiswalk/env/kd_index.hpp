#pragma once
// The one place env/ talks to nanoflann (Debian ships 1.4.3, the pre-1.5 API):
// a kd-tree over the caller's float rows (no copy), in 2-D (plan, x y) or 3-D.
// Distances in and out are in metres (nanoflann's squared distances stay inside).
#include <nanoflann.hpp>

#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <utility>
#include <vector>

namespace asiswalk::env {

template <int Dim>
class KdIndex {
 public:
  // `count` rows of `stride` floats starting at `data`; the first Dim of each row are
  // the coordinates. The memory must outlive the index.
  KdIndex(const float* data, std::size_t count, std::size_t stride)
      : adaptor_{data, count, stride} {
    if (count > 0)
      tree_ = std::make_unique<Tree>(Dim, adaptor_, nanoflann::KDTreeSingleIndexAdaptorParams(16));
  }

  // The tree refers to adaptor_, so the index stays where it was built.
  KdIndex(const KdIndex&) = delete;
  KdIndex& operator=(const KdIndex&) = delete;

  std::size_t size() const { return adaptor_.count; }

  // The nearest row and its distance; {-1, +inf} when the index is empty.
  std::pair<std::int32_t, float> nearest(const float* query) const {
    if (!tree_) return {-1, std::numeric_limits<float>::infinity()};
    std::uint32_t index = 0;
    float d2 = 0;
    nanoflann::KNNResultSet<float, std::uint32_t> result(1);
    result.init(&index, &d2);
    tree_->findNeighbors(result, query, nanoflann::SearchParams());
    return {static_cast<std::int32_t>(index), std::sqrt(d2)};
  }

  // Up to k nearest rows, nearest first; distances in metres.
  void knn(const float* query, std::size_t k, std::vector<std::uint32_t>& indices,
           std::vector<float>& distances) const {
    indices.clear();
    distances.clear();
    if (!tree_ || k == 0) return;
    indices.resize(k);
    distances.resize(k);
    std::size_t found = tree_->knnSearch(query, k, indices.data(), distances.data());
    indices.resize(found);
    distances.resize(found);
    for (float& d : distances) d = std::sqrt(d);
  }

  // All rows within `radius` metres, sorted nearest first (index, distance in metres).
  void within(const float* query, float radius,
              std::vector<std::pair<std::uint32_t, float>>& out) const {
    out.clear();
    if (!tree_) return;
    tree_->radiusSearch(query, radius * radius, out, nanoflann::SearchParams(32, 0, true));
    for (auto& p : out) p.second = std::sqrt(p.second);
  }

 private:
  struct Adaptor {
    const float* data;
    std::size_t count;
    std::size_t stride;
    std::size_t kdtree_get_point_count() const { return count; }
    float kdtree_get_pt(std::size_t i, std::size_t d) const { return data[i * stride + d]; }
    template <class BBox>
    bool kdtree_get_bbox(BBox&) const { return false; }
  };
  using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, Adaptor, float>,
                                                   Adaptor, Dim, std::uint32_t>;
  Adaptor adaptor_;
  std::unique_ptr<Tree> tree_;
};

}  // namespace asiswalk::env
