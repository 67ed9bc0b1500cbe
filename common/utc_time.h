#pragma once
// The wall-clock time as written into manifests and reports.
#include <string>

namespace ferry {

/// Now in UTC, ISO 8601 to the second: "2026-12-17T07:55:00Z".
std::string utc_now();

}  // namespace ferry
