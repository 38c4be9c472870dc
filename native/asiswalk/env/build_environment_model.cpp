#include "asiswalk/env/build_environment_model.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

#include "asiswalk/error.hpp"

namespace asiswalk::env {

namespace {

// Maps a stage's [0, 1] progress into [lo, hi] of the whole job.
class StageProgress {
 public:
  StageProgress(Progress* parent, double lo, double hi)
      : parent_(parent),
        inner_([this, lo, hi](double f, const std::string& stage) {
          report(parent_, lo + (hi - lo) * std::clamp(f, 0.0, 1.0), stage);
          return true;
        }) {}
  Progress* get() { return parent_ ? &inner_ : nullptr; }

 private:
  Progress* parent_;
  Progress inner_;
};

class Stopwatch {
 public:
  double lap() {
    auto now = std::chrono::steady_clock::now();
    double s = std::chrono::duration<double>(now - last_).count();
    last_ = now;
    return s;
  }

 private:
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

}  // namespace

EnvironmentModel build_environment_model(const float* positions, std::size_t n,
                                         const double origin[3], const float* viewpoints,
                                         std::size_t viewpoint_count,
                                         const std::int32_t* point_viewpoint,
                                         const EnvironmentOptions& o, Progress* progress) {
  if (o.min_points < 1 || o.min_points > 1000000000)
    throw ParameterError("EnvironmentOptions.min_points", "must be in [1, 1e9]");
  // Every stage's options first, so a bad one fails before minutes of work.
  validate(o.nav_graph);
  validate(o.stairs);
  validate(o.ramps);
  if (n > 0 && !positions) throw ParameterError("points", "null data for a non-empty cloud");
  if (viewpoint_count > 0 && !viewpoints)
    throw ParameterError("viewpoints", "null data for a non-empty list");
  EnvironmentModel m;
  if (origin) m.origin = {origin[0], origin[1], origin[2]};
  m.input_points = n;
  if (n == 0) throw ParameterError("points", "the cloud is empty");
  Stopwatch clock;
  report(progress, 0.0, "downsample");

  cloud::VoxelDownsampleResult ds;
  {
    StageProgress sp(progress, 0.0, 0.2);
    ds = cloud::voxel_downsample(positions, n, o.downsample, point_viewpoint, sp.get());
  }
  m.dropped_nonfinite = ds.dropped_nonfinite;
  if (ds.point_count() == 0)
    throw ParameterError("points", "no finite point among the " + std::to_string(n) + " given");
  if (std::int64_t(ds.point_count()) < o.min_points)
    throw ParameterError("points", "too sparse: " + std::to_string(ds.point_count()) +
                                       " points after down-sampling, at least " +
                                       std::to_string(o.min_points) + " are needed");
  m.timings.emplace_back("downsample", clock.lap());

  cloud::NormalEstimationResult ne;
  {
    StageProgress sp(progress, 0.2, 0.45);
    ne = cloud::estimate_normals(ds.positions.data(), ds.point_count(), o.normals, viewpoints,
                                 viewpoint_count,
                                 point_viewpoint ? ds.attribute.data() : nullptr, sp.get());
  }
  m.degenerate_normals = ne.degenerate;
  m.timings.emplace_back("normals", clock.lap());

  WalkSurfaceResult ws;
  {
    StageProgress sp(progress, 0.45, 0.65);
    ws = extract_walk_surfaces(ds.positions.data(), ne.normals.data(), ds.point_count(),
                               o.walk_surface, sp.get());
  }
  m.timings.emplace_back("walk_surface", clock.lap());
  const std::size_t M = ds.point_count();
  const std::int32_t K = std::int32_t(ws.surfaces.size());

  StairFlightsResult st;
  {
    StageProgress sp(progress, 0.65, 0.75);
    st = detect_stair_flights(ds.positions.data(), M, ws.point_surface.data(), K, o.stairs,
                              sp.get());
  }
  m.timings.emplace_back("stairs", clock.lap());
  RampsResult rp;
  {
    StageProgress sp(progress, 0.75, 0.8);
    rp = detect_ramps(ds.positions.data(), M, ws.point_surface.data(), K, o.ramps, sp.get());
  }
  m.timings.emplace_back("ramps", clock.lap());
  NavGraphResult ng;
  {
    StageProgress sp(progress, 0.8, 1.0);
    ng = build_nav_graph(ds.positions.data(), M, ws.point_surface.data(), K,
                         st.surface_is_tread, o.nav_graph, sp.get());
  }
  m.timings.emplace_back("nav_graph", clock.lap());

  m.points = std::move(ds.positions);
  m.normals = std::move(ne.normals);
  m.curvature = std::move(ne.curvature);
  m.point_surface = std::move(ws.point_surface);
  m.surfaces = std::move(ws.surfaces);
  m.surface_links = std::move(ws.links);
  m.nav_graph = std::move(ng.graph);
  m.obstacle_point_indices = std::move(ng.obstacle_point_indices);
  m.flights = std::move(st.flights);
  m.ramps = std::move(rp.ramps);
  report(progress, 1.0, "done");
  return m;
}

}  // namespace asiswalk::env
