#pragma once
// RouteError: the documented outcome "no route" of find_route (method §4.2 needs a
// start node v_s and a goal node v_g joined by the navigation graph). The reason
// says which of the expected failures it is; the message names the point or the
// components (node counts, bounding boxes, centroids). Python: asiswalk.RouteError.
#include <cstdint>
#include <string>

#include "asiswalk/error.hpp"

namespace asiswalk::route {

enum class RouteFailure : std::int32_t {
  None = 0,
  StartOffSurface,   // start more than SnapOptions::max_distance_m from every graph node
  GoalOffSurface,
  StartInObstacle,   // every nearby node is behind wall/obstacle points (start inside a wall)
  GoalInObstacle,
  StartExcluded,     // only nodes the constraints exclude are near the start (a stair, a slope)
  GoalExcluded,
  Disconnected,      // start and goal nodes lie in different components (of the allowed graph)
};

// snake_case name of a failure ("start_off_surface", ...), as Python sees it.
const char* failure_name(RouteFailure failure);

class RouteError : public Error {
 public:
  RouteError(RouteFailure reason, const std::string& message) : Error(message), reason_(reason) {}
  RouteFailure reason() const { return reason_; }

 private:
  RouteFailure reason_;
};

}  // namespace asiswalk::route
