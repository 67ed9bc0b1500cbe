#include "geometry/query_io.h"

#include <cmath>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "common/echoed_json.h"
#include "common/json_fields.h"
#include "common/errors.h"
#include "geometry/pair_queries.h"
#include "geometry/region_queries.h"

namespace ferry::geometry {
namespace {

using nlohmann::json;

// Validates the fields of one query with JsonFields; every message names the source, the query (by
// index, and by id once known) and the field path: "FILE: queries[0] (id "q1"): a.ball.radius: …".
class QueryReader {
 public:
  QueryReader(const std::string& source_name, std::size_t index)
      : source_(source_name), index_(index), fields_(label("")) {}

  void set_id(const std::string& id) {
    id_ = id;
    fields_ = JsonFields<json>(label(id));
  }

  /// `field` "" names the query itself.
  [[noreturn]] void fail(const std::string& field, const std::string& problem) const {
    if (field.empty()) throw InputError(label_of_fields() + ": " + problem);
    fields_.fail(field, problem);
  }

  void require_object(const json& value, const std::string& field, std::initializer_list<const char*> allowed) const {
    if (!value.is_object()) fail(field, "must be an object (got " + echoed_json(value) + ")");
    fields_.require_known_keys(value, field, allowed);
  }

  const json& member(const json& object, const std::string& field, const char* key) const { return fields_.member(object, key, field); }

  double number(const json& value, const std::string& field) const { return fields_.number(value, field); }

  double length(const json& value, const std::string& field) const {
    const double x = number(value, field);
    if (std::abs(x) > kMaxQueryLength) fail(field, "must be within ±1e9 m (got " + full_precision(x) + ")");
    return x;
  }

  template <int N>
  Eigen::Matrix<double, N, 1> vector(const json& value, const std::string& field) const {
    if (!value.is_array() || value.size() != N) {
      fail(field, "must be an array of " + std::to_string(N) + " numbers (got " + echoed_json(value) + ")");
    }
    Eigen::Matrix<double, N, 1> v;
    for (int i = 0; i < N; ++i) v[i] = number(value[static_cast<std::size_t>(i)], field + "[" + std::to_string(i) + "]");
    return v;
  }

  double radius(const json& value, const std::string& field) const {
    const double x = length(value, field);
    if (!(x >= kMinQueryRadius)) fail(field, "must be >= 1e-9 m (got " + full_precision(x) + ")");
    return x;
  }

  Vec3 point(const json& value, const std::string& field) const {
    Vec3 p = vector<3>(value, field);
    for (int i = 0; i < 3; ++i) length(value[static_cast<std::size_t>(i)], field + "[" + std::to_string(i) + "]");
    return p;
  }

  Shape shape(const json& value, const std::string& field) const {
    require_object(value, field, {"ellipsoid", "ball"});
    if (value.size() != 1) fail(field, "must hold exactly one of \"ellipsoid\" or \"ball\"");
    if (value.contains("ball")) {
      const std::string path = join(field, "ball");
      const json& ball = value["ball"];
      require_object(ball, path, {"center", "radius"});
      return Ball(point(member(ball, path, "center"), join(path, "center")),
                  radius(member(ball, path, "radius"), join(path, "radius")));
    }
    const std::string path = join(field, "ellipsoid");
    const json& ellipsoid = value["ellipsoid"];
    require_object(ellipsoid, path, {"center", "quat_wxyz", "radii"});
    const Vec3 center = point(member(ellipsoid, path, "center"), join(path, "center"));
    const std::string quat_field = join(path, "quat_wxyz");
    const Eigen::Vector4d wxyz = vector<4>(member(ellipsoid, path, "quat_wxyz"), quat_field);
    if (std::abs(wxyz.norm() - 1.0) > kQuaternionNormTolerance) {
      fail(quat_field, "must be a unit quaternion to 1e-6 (norm " + full_precision(wxyz.norm()) + ")");
    }
    const Eigen::Quaterniond q(wxyz[0], wxyz[1], wxyz[2], wxyz[3]);
    const std::string radii_field = join(path, "radii");
    const json& radii_value = member(ellipsoid, path, "radii");
    const Vec3 radii = vector<3>(radii_value, radii_field);
    for (int i = 0; i < 3; ++i) radius(radii_value[static_cast<std::size_t>(i)], radii_field + "[" + std::to_string(i) + "]");
    return Ellipsoid(center, q.normalized().toRotationMatrix(), radii);
  }

 private:
  static std::string join(const std::string& field, const std::string& key) { return JsonFields<json>::path(field, key); }

  std::string label(const std::string& id) const {
    return source_ + ": queries[" + std::to_string(index_) + "]" + (id.empty() ? "" : " (id \"" + echoed(id) + "\")");
  }
  std::string label_of_fields() const { return label(id_); }

  std::string source_;
  std::size_t index_;
  std::string id_;
  JsonFields<json> fields_;
};

QueryOp parse_op(const QueryReader& reader, const json& value) {
  if (value.is_string()) {
    const std::string op = value.get<std::string>();
    if (op == "distance") return QueryOp::kDistance;
    if (op == "separated") return QueryOp::kSeparated;
    if (op == "inside") return QueryOp::kInside;
  }
  reader.fail("op", "must be one of \"distance\", \"separated\", \"inside\" (got " + echoed_json(value) + ")");
}

Ellipsoid as_ellipsoid(const Shape& shape) {
  if (const Ball* ball = std::get_if<Ball>(&shape)) return Ellipsoid::sphere(ball->center, ball->radius);
  return std::get<Ellipsoid>(shape);
}

}  // namespace

std::vector<Query> parse_queries(std::string_view text, const std::string& source_name) {
  const json document = JsonFields<json>(source_name).parse(std::string(text));
  if (!document.is_array()) throw InputError(source_name + ": must be a JSON array of queries");

  std::vector<Query> queries;
  std::set<std::string> ids;
  for (std::size_t index = 0; index < document.size(); ++index) {
    QueryReader reader(source_name, index);
    const json& item = document[index];
    if (!item.is_object()) reader.fail("", "must be an object (got " + echoed_json(item) + ")");
    const json& id = reader.member(item, "", "id");
    if (!id.is_string() || id.get<std::string>().empty()) {
      reader.fail("id", "must be a non-empty string (got " + echoed_json(id) + ")");
    }
    reader.set_id(id.get<std::string>());  // from here on, messages name the query by its id too
    reader.require_object(item, "", {"id", "op", "a", "b", "margin"});
    if (!ids.insert(id.get<std::string>()).second) reader.fail("id", "is used by an earlier query");
    const QueryOp op = parse_op(reader, reader.member(item, "", "op"));
    Shape a = reader.shape(reader.member(item, "", "a"), "a");
    Shape b = reader.shape(reader.member(item, "", "b"), "b");
    double margin = 0.0;
    if (item.contains("margin")) {
      margin = reader.length(item["margin"], "margin");
      if (margin < 0.0) reader.fail("margin", "must be >= 0 (got " + full_precision(margin) + ")");
    }
    if (op == QueryOp::kInside && !std::holds_alternative<Ball>(b)) {
      reader.fail("b", "must be a ball for op \"inside\" (solid a inside ball b)");
    }
    if (op == QueryOp::kDistance && margin != 0.0) {
      reader.fail("margin", "is not used by op \"distance\" (got " + full_precision(margin) + "); omit it or give 0");
    }
    queries.push_back({id.get<std::string>(), op, std::move(a), std::move(b), margin});
  }
  return queries;
}

QueryValue answer_query(const Query& query) {
  switch (query.op) {
    case QueryOp::kDistance:
      return std::visit([](const auto& a, const auto& b) { return distance(a, b); }, query.a, query.b);
    case QueryOp::kSeparated:
      return std::visit(
          [&](const auto& a, const auto& b) {
            return query.margin == 0.0 ? separated(a, b) : distance(a, b) > query.margin;
          },
          query.a, query.b);
    case QueryOp::kInside:
      return inside_ball(as_ellipsoid(query.a), std::get<Ball>(query.b), query.margin);
  }
  FERRY_CHECK(false);
}

std::string format_answers(const std::vector<Query>& queries, const std::vector<QueryValue>& answers) {
  FERRY_CHECK(queries.size() == answers.size());
  json out = json::array();
  for (std::size_t i = 0; i < queries.size(); ++i) {
    json value;
    std::visit([&](const auto& v) { value = v; }, answers[i]);
    out.push_back({{"id", queries[i].id}, {"value", value}});
  }
  return out.dump(2) + "\n";
}

}  // namespace ferry::geometry
