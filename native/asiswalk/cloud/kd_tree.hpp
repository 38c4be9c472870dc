#pragma once
// The project's only use of nanoflann (Debian ships 1.4.3, whose API changed at 1.5):
// a kd-tree over the CALLER's float rows (no copy), optionally over a subset of them, in
// 2-D (x, y of 3-D rows) or 3-D. Distances given and returned here are in METRES;
// nanoflann itself works in squared distances, converted in this file only.
#include <nanoflann.hpp>

#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

namespace asiswalk::cloud {

template <int DIM>
class KdTree {
 public:
  // rows: n rows of `stride` floats (x, y, z, ...); subset: optional n_subset row indices
  // (the tree then holds only those rows and returns positions in `subset`).
  KdTree(const float* rows, std::size_t n, std::size_t stride = 3,
         const std::uint32_t* subset = nullptr, std::size_t leaf_size = 12)
      : adaptor_{rows, n, stride, subset},
        index_(DIM, adaptor_, nanoflann::KDTreeSingleIndexAdaptorParams(leaf_size)) {
    if (n > 0) index_.buildIndex();
  }
  KdTree(const KdTree&) = delete;
  KdTree& operator=(const KdTree&) = delete;

  std::size_t size() const { return adaptor_.n; }
  // Row of tree item i (an index into `rows`).
  std::uint32_t row(std::uint32_t i) const {
    return adaptor_.subset ? adaptor_.subset[i] : i;
  }

  // Up to k nearest items to q (DIM floats), nearest first; `dist` gets distances in
  // metres. Only items within max_radius (metres, <= 0: no limit) are kept. Returns the
  // count kept. Thread-safe (const).
  std::size_t knn(const float* q, std::size_t k, std::uint32_t* index, float* dist,
                  float max_radius = 0) const {
    if (adaptor_.n == 0 || k == 0) return 0;
    std::size_t found = index_.knnSearch(q, k, index, dist);
    const float r2 = max_radius * max_radius;
    std::size_t kept = 0;
    for (; kept < found; ++kept) {
      if (max_radius > 0 && dist[kept] > r2) break;
      dist[kept] = std::sqrt(dist[kept]);
    }
    return kept;
  }

  // All items within `radius` metres of q, as (item, distance in metres), sorted by
  // distance when `sorted`.
  std::size_t radius(const float* q, float radius,
                     std::vector<std::pair<std::uint32_t, float>>& out, bool sorted = true) const {
    out.clear();
    if (adaptor_.n == 0) return 0;
    nanoflann::SearchParams params;
    params.sorted = sorted;
    index_.radiusSearch(q, radius * radius, out, params);
    for (auto& p : out) p.second = std::sqrt(p.second);
    return out.size();
  }

 private:
  struct Adaptor {
    const float* rows;
    std::size_t n, stride;
    const std::uint32_t* subset;
    std::size_t kdtree_get_point_count() const { return n; }
    float kdtree_get_pt(std::size_t i, std::size_t d) const {
      return rows[stride * (subset ? subset[i] : i) + d];
    }
    template <class BBox>
    bool kdtree_get_bbox(BBox&) const { return false; }
  };
  using Index = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, Adaptor>,
                                                    Adaptor, DIM, std::uint32_t>;
  Adaptor adaptor_;
  Index index_;
};

}  // namespace asiswalk::cloud
