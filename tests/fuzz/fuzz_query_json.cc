// Any text as a `ferry query` batch: parsed and answered, or rejected with an InputError.
#include <cstdint>
#include <string_view>

#include "common/errors.h"
#include "geometry/query_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const auto queries = ferry::geometry::parse_queries(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.json");
    std::vector<ferry::geometry::QueryValue> answers;
    for (const auto& query : queries) answers.push_back(ferry::geometry::answer_query(query));
    ferry::geometry::format_answers(queries, answers);
  } catch (const ferry::InputError&) {
  }
  return 0;
}
