#include "common/round_status.h"

namespace ferry {

namespace {
constexpr RoundStatus kAllStatuses[] = {RoundStatus::kReached, RoundStatus::kStuck, RoundStatus::kCollision, RoundStatus::kTimeout,
                                        RoundStatus::kDone};
}  // namespace

const char* status_name(RoundStatus status) {
  switch (status) {
    case RoundStatus::kReached: return "reached";
    case RoundStatus::kStuck: return "stuck";
    case RoundStatus::kCollision: return "collision";
    case RoundStatus::kTimeout: return "timeout";
    case RoundStatus::kDone: return "done";
  }
  return "unknown";
}

std::optional<RoundStatus> round_status_from_name(const std::string& name) {
  for (RoundStatus status : kAllStatuses)
    if (name == status_name(status)) return status;
  return std::nullopt;
}

bool round_succeeded(RoundStatus status) { return status == RoundStatus::kReached || status == RoundStatus::kDone; }

}  // namespace ferry
