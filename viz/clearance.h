#pragma once
// The smallest gaps at one instant, read off the geometry (the bodies' ellipsoid unions posed by the
// sample): readings for plots, not a verification.
#include "scenario/scenario.h"
#include "scenario/trajectory.h"

namespace ferry::viz {

struct Clearances {
  /// min over pairs of distinct bodies (agent–agent, agent–object, object–object) of the Euclidean
  /// distance between their ellipsoid unions (m); 0 when two overlap. An agent and the object it
  /// holds (sample.grasp) are one body for this purpose. +infinity with fewer than two bodies.
  double between_bodies = 0;
  /// min over the bodies of their margin inside the workspace ball (m): r_0 minus the farthest
  /// distance of a body point from its centre (geometry::containment_margin); negative outside.
  double to_workspace_boundary = 0;
};

Clearances clearances(const scenario::Scenario& scenario, const scenario::TrajectorySample& sample);

}  // namespace ferry::viz
