#include "surface_arrays.hpp"

#include "arrays.hpp"

namespace asiswalk::bindings {

namespace py = pybind11;

py::dict surfaces_to_python(const std::vector<env::WalkSurface>& surfaces,
                            const std::vector<env::SurfaceLink>& links) {
  const auto K = static_cast<py::ssize_t>(surfaces.size());
  std::vector<std::int32_t> count(K), first(K), comp(K);
  std::vector<double> centroid(K * 3);
  std::vector<float> normal(K * 3), slope(K), zmin(K), zmax(K), bbox(K * 4), area(K);
  std::vector<std::uint8_t> reach(K);
  for (py::ssize_t s = 0; s < K; ++s) {
    const auto& w = surfaces[s];
    count[s] = w.point_count;
    first[s] = w.first_point;
    comp[s] = w.component;
    for (int a = 0; a < 3; ++a) centroid[3 * s + a] = w.centroid[a], normal[3 * s + a] = w.normal[a];
    slope[s] = w.slope_deg;
    zmin[s] = w.z_min;
    zmax[s] = w.z_max;
    bbox[4 * s] = w.bbox_min[0], bbox[4 * s + 1] = w.bbox_min[1];
    bbox[4 * s + 2] = w.bbox_max[0], bbox[4 * s + 3] = w.bbox_max[1];
    area[s] = w.area;
    reach[s] = w.reachable;
  }
  const auto L = static_cast<py::ssize_t>(links.size());
  std::vector<std::int32_t> pairs(L * 2);
  std::vector<float> gaps(L);
  for (py::ssize_t l = 0; l < L; ++l)
    pairs[2 * l] = links[l].a, pairs[2 * l + 1] = links[l].b, gaps[l] = links[l].height_gap;
  py::dict d;
  d["point_count"] = to_numpy(std::move(count), {K});
  d["first_point"] = to_numpy(std::move(first), {K});
  d["centroid"] = to_numpy(std::move(centroid), {K, 3});
  d["normal"] = to_numpy(std::move(normal), {K, 3});
  d["slope_deg"] = to_numpy(std::move(slope), {K});
  d["z_min"] = to_numpy(std::move(zmin), {K});
  d["z_max"] = to_numpy(std::move(zmax), {K});
  d["bbox"] = to_numpy(std::move(bbox), {K, 4});
  d["area"] = to_numpy(std::move(area), {K});
  d["component"] = to_numpy(std::move(comp), {K});
  d["reachable"] = to_numpy(std::move(reach), {K});
  d["links"] = to_numpy(std::move(pairs), {L, 2});
  d["link_height_gap"] = to_numpy(std::move(gaps), {L});
  return d;
}

}  // namespace asiswalk::bindings
