#pragma once
// Batches of pairwise geometric queries as JSON, the input of `ferry query`. The reader validates
// every field where it enters and is callable from a fuzzer (no I/O, no global state).
//
// Input: a JSON array of
//   {"id": "q1", "op": "distance" | "separated" | "inside", "a": SHAPE, "b": SHAPE, "margin": 0.0}
// with SHAPE {"ellipsoid": {"center": [x,y,z], "quat_wxyz": [w,x,y,z], "radii": [a,b,c]}} or
//            {"ball": {"center": [x,y,z], "radius": r}}     (lengths in m).
// Output: a JSON array of {"id": "q1", "value": number | bool}, one per query, in input order.
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "geometry/ellipsoid.h"

namespace ferry::geometry {

using Shape = std::variant<Ellipsoid, Ball>;

enum class QueryOp {
  kDistance,   ///< Euclidean gap between the solids a and b (in m), 0 if they overlap
  kSeparated,  ///< true iff the gap exceeds `margin` (margin 0: the solids are disjoint)
  kInside,     ///< true iff solid a lies inside ball b with margin (Defs. 1–2 of the paper)
};

struct Query {
  std::string id;
  QueryOp op;
  Shape a;
  Shape b;
  double margin = 0.0;  ///< in m, finite and ≥ 0
};

/// A quaternion whose norm differs from 1 by at most this is normalized; a larger error is rejected
/// (it is more likely a wrong field than rounding).
inline constexpr double kQuaternionNormTolerance = 1e-6;

/// Largest magnitude of a length in a query (a centre coordinate, a radius, a margin; in m). Beyond
/// it the squared distances the predicates form would lose their precision and, near 1e154, overflow
/// (a centre at 1e308 gave distance 0); 1e9 m is far beyond any workspace.
inline constexpr double kMaxQueryLength = 1e9;

/// Smallest radius of a query shape (in m): below it the squared radius (1e-18 m²) leaves too few
/// bits beside a metre-sized coordinate.
inline constexpr double kMinQueryRadius = 1e-9;

/// Parses and validates a query batch. Throws ferry::InputError naming `source_name`, the query (its
/// index and id) and the field, for: malformed JSON, a missing, unknown or wrongly typed field, a
/// non-finite number, a length beyond kMaxQueryLength, a radius below kMinQueryRadius, a quaternion norm off by more than 1e-6, an unknown op,
/// a duplicate id, `inside` with b not a ball, and a non-zero margin on `distance`.
std::vector<Query> parse_queries(std::string_view json, const std::string& source_name);

using QueryValue = std::variant<double, bool>;

/// Answers one query with the exact predicates of pair_queries.h and region_queries.h.
QueryValue answer_query(const Query& query);

/// The output array, `{"id", "value"}` per query, numbers with round-trip precision.
std::string format_answers(const std::vector<Query>& queries, const std::vector<QueryValue>& answers);

}  // namespace ferry::geometry
