#include "common/action_type.h"

namespace ferry {

const char* action_name(ActionType type) {
  switch (type) {
    case ActionType::kGoto: return "goto";
    case ActionType::kTransport: return "transport";
    case ActionType::kGrasp: return "grasp";
    case ActionType::kRelease: return "release";
    case ActionType::kIdle: return "idle";
  }
  return "idle";
}

}  // namespace ferry
