// Tests of geometry/query_io.h: the JSON query batch of `ferry query` — valid batches, every rejection
// naming the query and the field, quaternion normalization, and answers equal to the direct calls.
#include "geometry/query_io.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "common/errors.h"
#include "geometry/pair_queries.h"
#include "geometry/region_queries.h"

namespace ferry::geometry {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

const char* const kEllipsoid =
    R"({"ellipsoid": {"center": [0, 0, 0], "quat_wxyz": [1, 0, 0, 0], "radii": [2, 1, 0.5]}})";
const char* const kBall = R"({"ball": {"center": [3.5, 0, 0], "radius": 1}})";

std::string query(const std::string& op, const std::string& a, const std::string& b, const std::string& extra = "") {
  return R"({"id": "q1", "op": ")" + op + R"(", "a": )" + a + R"(, "b": )" + b + extra + "}";
}

std::string error_of(const std::string& json) {
  try {
    parse_queries(json, "batch.json");
  } catch (const InputError& error) {
    return error.what();
  }
  return "no error";
}

TEST(QueryIoTest, ParsesAndAnswersABatchInOrder) {
  const std::string batch = "[" + query("distance", kEllipsoid, kBall) + "," +
                            R"({"id": "q2", "op": "separated", "a": )" + kBall + R"(, "b": )" + kEllipsoid + "}," +
                            R"({"id": "q3", "op": "inside", "a": )" + kEllipsoid +
                            R"(, "b": {"ball": {"center": [0, 0, 0], "radius": 2.5}}, "margin": 0.4})" + "]";
  const std::vector<Query> queries = parse_queries(batch, "batch.json");
  ASSERT_EQ(queries.size(), 3u);
  EXPECT_EQ(queries[0].id, "q1");
  EXPECT_EQ(queries[2].margin, 0.4);
  std::vector<QueryValue> answers;
  for (const Query& q : queries) answers.push_back(answer_query(q));
  // Along the common x axis: gap = 3.5 − 2 − 1 (aligned vertices, docs/math.md §4.3).
  EXPECT_NEAR(std::get<double>(answers[0]), 0.5, 1e-15);
  EXPECT_TRUE(std::get<bool>(answers[1]));
  EXPECT_TRUE(std::get<bool>(answers[2]));  // farthest point 2 ≤ 2.5 − 0.4
  const Ellipsoid e(Vec3::Zero(), Mat3::Identity(), Vec3(2, 1, 0.5));
  EXPECT_EQ(std::get<double>(answers[0]), distance(e, Ball(Vec3(3.5, 0, 0), 1.0)));
  EXPECT_EQ(std::get<bool>(answers[2]), inside_ball(e, Ball(Vec3::Zero(), 2.5), 0.4));

  const std::string out = format_answers(queries, answers);
  EXPECT_THAT(out, AllOf(HasSubstr(R"("id": "q1")"), HasSubstr(R"("value": 0.5)"), HasSubstr(R"("value": true)")));
  EXPECT_LT(out.find("q1"), out.find("q2"));
  EXPECT_LT(out.find("q2"), out.find("q3"));
}

TEST(QueryIoTest, SeparatedWithMarginAndInsideFailing) {
  const std::string batch =
      "[" + query("separated", kEllipsoid, kBall, R"(, "margin": 0.6)") + "," +
      R"({"id": "q2", "op": "inside", "a": )" + kEllipsoid + R"(, "b": {"ball": {"center": [0, 0, 0], "radius": 2.5}}, "margin": 0.6})" + "]";
  const std::vector<Query> queries = parse_queries(batch, "batch.json");
  EXPECT_FALSE(std::get<bool>(answer_query(queries[0])));  // gap 0.5 ≤ margin 0.6
  EXPECT_FALSE(std::get<bool>(answer_query(queries[1])));  // 2 > 2.5 − 0.6
}

TEST(QueryIoTest, NormalizesSmallQuaternionErrorsAndRejectsLargeOnes) {
  const std::string nearly_unit =
      R"({"ellipsoid": {"center": [0, 0, 0], "quat_wxyz": [1.0000005, 0, 0, 0], "radii": [2, 1, 0.5]}})";
  const std::vector<Query> queries = parse_queries("[" + query("distance", nearly_unit, kBall) + "]", "batch.json");
  EXPECT_TRUE(std::get<Ellipsoid>(queries[0].a).rotation().isIdentity(1e-15));
  const std::string off =
      R"({"ellipsoid": {"center": [0, 0, 0], "quat_wxyz": [1.00001, 0, 0, 0], "radii": [2, 1, 0.5]}})";
  EXPECT_THAT(error_of("[" + query("distance", off, kBall) + "]"),
              AllOf(HasSubstr("batch.json"), HasSubstr("\"q1\""), HasSubstr("a.ellipsoid.quat_wxyz"),
                    HasSubstr("unit quaternion")));
}

TEST(QueryIoTest, RejectionsNameTheQueryAndTheField) {
  struct Case {
    std::string json;
    std::string field;
  };
  const std::string bad_radius = R"({"ellipsoid": {"center": [0, 0, 0], "quat_wxyz": [1, 0, 0, 0], "radii": [2, -1, 0.5]}})";
  const std::string short_center = R"({"ball": {"center": [0, 0], "radius": 1}})";
  const std::string string_radius = R"({"ball": {"center": [0, 0, 0], "radius": "1"}})";
  const std::string zero_radius = R"({"ball": {"center": [0, 0, 0], "radius": 0}})";
  const std::string huge = R"({"ball": {"center": [1e400, 0, 0], "radius": 1}})";
  const std::string two_shapes = R"({"ball": {"center": [0, 0, 0], "radius": 1}, "ellipsoid": {}})";
  const std::string typo = R"({"ball": {"centre": [0, 0, 0], "radius": 1}})";
  const std::vector<Case> cases = {
      {"[" + query("distance", bad_radius, kBall) + "]", "a.ellipsoid.radii[1]"},
      {"[" + query("distance", kEllipsoid, short_center) + "]", "b.ball.center"},
      {"[" + query("distance", kEllipsoid, string_radius) + "]", "b.ball.radius"},
      {"[" + query("distance", kEllipsoid, zero_radius) + "]", "b.ball.radius"},
      {"[" + query("distance", kEllipsoid, two_shapes) + "]", "): b: "},
      {"[" + query("distance", kEllipsoid, typo) + "]", "b.ball.centre"},
      {"[" + query("volume", kEllipsoid, kBall) + "]", "): op: "},
      {"[" + query("inside", kBall, kEllipsoid) + "]", "): b: "},
      {"[" + query("distance", kEllipsoid, kBall, R"(, "margin": 0.1)") + "]", "): margin: "},
      {"[" + query("separated", kEllipsoid, kBall, R"(, "margin": -0.1)") + "]", "): margin: "},
      {"[" + query("separated", kEllipsoid, kBall, R"(, "margin": null)") + "]", "): margin: "},
      {"[" + query("separated", kEllipsoid, kBall, R"(, "extra": 1)") + "]", "): extra: "},
      {R"([{"id": "q1", "op": "distance", "a": )" + std::string(kBall) + "}]", "b: missing"},
      {"[" + query("distance", kEllipsoid, kBall) + "," + query("distance", kEllipsoid, kBall) + "]", "earlier query"},
  };
  for (const Case& c : cases) {
    const std::string message = error_of(c.json);
    EXPECT_THAT(message, AllOf(HasSubstr("batch.json"), HasSubstr("(id \"q1\")"), HasSubstr(c.field))) << c.json;
  }
  // Before the id is known, the index locates the query.
  EXPECT_THAT(error_of(R"([{"op": "distance"}])"), AllOf(HasSubstr("queries[0]"), HasSubstr("id: missing")));
  EXPECT_THAT(error_of(R"([{"id": 7}])"), HasSubstr("id: must be a non-empty string"));
  EXPECT_THAT(error_of("[1, 2]"), HasSubstr("queries[0]: must be an object"));
  EXPECT_THAT(error_of(R"({"id": "q1"})"), HasSubstr("must be a JSON array"));
  EXPECT_THAT(error_of(R"([{"id": "q1", "op": "distance", "a": NaN}])"), HasSubstr("not valid JSON"));
  EXPECT_THAT(error_of("[" + query("distance", kEllipsoid, kBall)), HasSubstr("not valid JSON"));
  // nlohmann rejects numbers beyond the double range while parsing, so no NaN or inf gets through.
  EXPECT_THAT(error_of("[" + query("distance", kEllipsoid, huge) + "]"), AllOf(HasSubstr("not valid JSON"), HasSubstr("1e400")));
}

// Lengths beyond kMaxQueryLength made the predicates overflow: centres at ±1e308 gave distance 0.
TEST(QueryIoTest, LengthsBeyondTheBoundAreRejected) {
  const std::string far_ball = R"({"ball": {"center": [1e308, 0, 0], "radius": 1}})";
  EXPECT_THAT(error_of("[" + query("distance", kEllipsoid, far_ball) + "]"),
              HasSubstr("b.ball.center[0]: must be within ±1e9 m (got 1e+308)"));
  const std::string tiny_ball = R"({"ball": {"center": [0, 0, 0], "radius": 1e-12}})";
  EXPECT_THAT(error_of("[" + query("distance", kEllipsoid, tiny_ball) + "]"), HasSubstr("must be >= 1e-9 m (got 1e-12)"));
}

// 200 KB of brackets: echoing the value used to recurse through it (SIGSEGV); now it is cut.
TEST(QueryIoTest, DeeplyNestedValueIsRejectedWithACutEcho) {
  EXPECT_THAT(error_of(std::string(100000, '[') + std::string(100000, ']')),
              AllOf(HasSubstr("queries[0]: must be an object (got [[[["), HasSubstr("…)")));
}

TEST(QueryIoTest, EmptyBatchGivesAnEmptyArray) {
  const std::vector<Query> queries = parse_queries("[]", "batch.json");
  EXPECT_TRUE(queries.empty());
  EXPECT_EQ(format_answers(queries, {}), "[]\n");
}

}  // namespace
}  // namespace ferry::geometry
