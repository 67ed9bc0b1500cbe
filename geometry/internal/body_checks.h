#pragma once

#include <string>
#include <vector>

#include "common/errors.h"
#include "geometry/ellipsoid.h"

namespace ferry::geometry::internal {

// Every query on a body (a union of ellipsoids, Def. 1's agent and object models) needs at least one
// ellipsoid: the empty union has no distance, margin or farthest point.
inline void require_nonempty(const std::vector<Ellipsoid>& body, const char* query) {
  require_input(!body.empty(), std::string(query) + ": the body has no ellipsoids");
}

}  // namespace ferry::geometry::internal
