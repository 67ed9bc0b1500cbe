#pragma once
// How a round of synchronized actions (Def. 7 (iii)) ended in the physical plant: one enum for the
// simulator that ends rounds, the trajectory sidecar that records them and whoever judges a run.
#include <optional>
#include <string>

namespace ferry {

/// kReached: every moving agent arrived at rest in its goal region; kDone: a round without motion
/// (grasps, releases, idling) finished; the others end the run: kStuck (a local minimum, deadlock or
/// a failed grasp), kCollision (contact), kTimeout (SimulationParams::max_round_time passed).
enum class RoundStatus { kReached, kStuck, kCollision, kTimeout, kDone };

/// "reached", "stuck", "collision", "timeout", "done" (the sidecar's words).
const char* status_name(RoundStatus status);
/// The status named `name`, or none for any other word.
std::optional<RoundStatus> round_status_from_name(const std::string& name);
/// reached or done: the run goes on to the next round.
bool round_succeeded(RoundStatus status);

}  // namespace ferry
