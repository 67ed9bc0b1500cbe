#pragma once
// The smallest gap between any two distinct bodies at one instant, read off the geometry (the
// bodies' ellipsoid unions posed by the sample); a reading for plots, not a verification.
#include "scenario/scenario.h"
#include "scenario/trajectory.h"

namespace ferry::viz {

/// min over pairs of distinct bodies (agent–agent, agent–object, object–object) of the Euclidean
/// distance between their ellipsoid unions (m); 0 when two overlap. An agent and the object it holds
/// (sample.grasp) are one body for this purpose. +infinity with fewer than two bodies.
double min_body_clearance(const scenario::Scenario& scenario, const scenario::TrajectorySample& sample);

}  // namespace ferry::viz
