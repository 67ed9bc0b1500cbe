// `ferry query FILE.json [--output OUT.json]`: answer a batch of pairwise geometric queries
// (distance, separation, containment of ellipsoids and balls) with Ferry's exact predicates.
#include <CLI/CLI.hpp>

#include <iostream>
#include <memory>

#include "apps/command_registry.h"
#include "common/atomic_file.h"
#include "common/read_file.h"
#include "geometry/query_io.h"

namespace ferry::app {
namespace {

const CommandRegistration registration{
    "query",
    "Answer a JSON batch of geometric queries (distance, separated, inside) on ellipsoids and balls",
    70,
    [](CLI::App& command) {
      auto input = std::make_shared<std::string>();
      auto output = std::make_shared<std::string>();
      command.add_option("FILE", *input, "JSON array of queries (see below)")->required();
      command.add_option("-o,--output", *output, "Write the answers to this file (atomically) instead of stdout");
      command.footer(
          "Input: a JSON array of queries\n"
          "  {\"id\": \"q1\", \"op\": \"distance\" | \"separated\" | \"inside\", \"a\": SHAPE, \"b\": SHAPE,\n"
          "   \"margin\": 0.0}\n"
          "with SHAPE one of\n"
          "  {\"ellipsoid\": {\"center\": [x, y, z], \"quat_wxyz\": [w, x, y, z], \"radii\": [a, b, c]}}\n"
          "  {\"ball\": {\"center\": [x, y, z], \"radius\": r}}\n"
          "Lengths in m, each within ±1e9 m; radii >= 1e-9 m. ids must be unique; margin is optional (default 0,\n"
          "must be >= 0).\n"
          "  distance   Euclidean gap between the solids a and b (0 if they overlap); margin must be 0\n"
          "  separated  true iff the solids are disjoint (margin 0) or their gap exceeds margin\n"
          "  inside     true iff solid a lies inside ball b with margin (Defs. 1-2 of the paper); b must\n"
          "             be a ball\n"
          "Quaternions whose norm is within 1e-6 of 1 are normalized; others are rejected.\n"
          "Output: a JSON array {\"id\": \"q1\", \"value\": number | bool}, one per query, in input order.\n"
          "Exit codes: 0 answered, 2 bad input (the message names the file, the query id and the field).\n"
          "Example: ferry query queries.json");
      return [=]() {
        const std::vector<geometry::Query> queries = geometry::parse_queries(read_input_file(*input, "query FILE", kMaxTextInputBytes), *input);
        std::vector<geometry::QueryValue> answers;
        answers.reserve(queries.size());
        for (const geometry::Query& query : queries) answers.push_back(geometry::answer_query(query));
        const std::string text = geometry::format_answers(queries, answers);
        if (output->empty()) {
          std::cout << text;
        } else {
          write_file_atomically(*output, text);
        }
        return kSuccess;
      };
    }};

}  // namespace
}  // namespace ferry::app
