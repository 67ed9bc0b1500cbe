// The one YAML reader of scenario files and campaign specs (common/internal/yaml_reader.h): each
// check once accepting and once refusing, with the whole message, so that a check taken out or a
// message that stops naming file, position, field or value fails here.
#include "common/internal/yaml_reader.h"

#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "common/errors.h"

namespace ferry {
namespace {

const YamlReader kReader("f.yaml");

// The value of `v: TEXT`, which starts at line 1, column 4.
YAML::Node value(const std::string& text) { return YAML::Load("v: " + text)["v"]; }

std::string error_of(const std::function<void()>& read) {
  try {
    read();
  } catch (const InputError& error) {
    return error.what();
  }
  return "(no error)";
}

TEST(YamlReader, FailNamesFilePositionAndField) {
  EXPECT_EQ(error_of([] { kReader.fail(value("3"), "a.b[2]", "is wrong"); }), "f.yaml:1:4: a.b[2]: is wrong");
  // A node under a missing key has no position: the message has none rather than a made-up one.
  EXPECT_EQ(error_of([] { kReader.fail(YAML::Load("a: 1")["absent"], "absent", "is wrong"); }), "f.yaml: absent: is wrong");
}

TEST(YamlReader, ShowsValuesCut) {
  EXPECT_EQ(YamlReader::show(value("word")), "'word'");
  EXPECT_EQ(YamlReader::show(value("[1]")), "a list");
  EXPECT_EQ(YamlReader::show(value("{a: 1}")), "a map");
  EXPECT_EQ(YamlReader::show(value("")), "nothing");
  EXPECT_EQ(YamlReader::show(YAML::Load("a: 1")["absent"]), "nothing");
  EXPECT_NE(YamlReader::show(value(std::string(5000, 'x'))).find("(5000 bytes in all)"), std::string::npos);
}

TEST(YamlReader, LoadsOneDocumentThatIsAMap) {
  EXPECT_EQ(kReader.load_map("a: 1\n", "a thing")["a"].Scalar(), "1");
  // Explicit markers around one document, and a directive before it, are one document.
  EXPECT_TRUE(kReader.load_map("%YAML 1.2\n---\na: 1\n...\n", "a thing").IsMap());
  EXPECT_TRUE(kReader.load_map("--- {a: 1}\n# end\n", "a thing").IsMap());
  EXPECT_EQ(error_of([] { kReader.load_map("a: [1\n", "a thing"); }).rfind("f.yaml:2:1: malformed YAML: ", 0), 0u);
  EXPECT_EQ(error_of([] { kReader.load_map("a: 1\n---\nb: 2\n", "a thing"); }),
            "f.yaml:2:1: a thing file holds one YAML document (a second one starts here)");
  EXPECT_EQ(error_of([] { kReader.load_map("a: 1\n...\nb: 2\n", "a thing"); }),
            "f.yaml:3:1: a thing file holds one YAML document (a second one starts here)");
  EXPECT_EQ(error_of([] { kReader.load_map("[1, 2]\n", "a thing"); }), "f.yaml: a thing must be a YAML map (got a list)");
  EXPECT_EQ(error_of([] { kReader.load_map("", "a thing"); }), "f.yaml: a thing must be a YAML map (got nothing)");
}

TEST(YamlReader, RequiresMapsAndLists) {
  EXPECT_NO_THROW(kReader.require_map(value("{a: 1}"), "v"));
  EXPECT_EQ(error_of([] { kReader.require_map(value("[1]"), "v"); }), "f.yaml:1:4: v: must be a map (got a list)");
  EXPECT_NO_THROW(kReader.require_sequence(value("[1]"), "v"));
  EXPECT_EQ(error_of([] { kReader.require_sequence(value("x"), "v"); }), "f.yaml:1:4: v: must be a list (got 'x')");
}

TEST(YamlReader, RequiresKnownKeysOnceAndTheRequiredOnes) {
  EXPECT_NO_THROW(kReader.require_keys(value("{a: 1, b: 2}"), "v", {"a", "b", "c"}, {"a"}));
  EXPECT_EQ(error_of([] { kReader.require_keys(value("{a: 1, d: 2}"), "v", {"a", "b"}, {}); }),
            "f.yaml:1:11: v.d: unknown key (known keys: a, b)");
  EXPECT_EQ(error_of([] { kReader.require_keys(YAML::Load("a: 1\na: 2\n"), "", {"a"}, {}); }), "f.yaml:2:1: a: key given twice");
  EXPECT_EQ(error_of([] { kReader.require_keys(value("{a: 1}"), "v", {"a", "b"}, {"a", "b"}); }), "f.yaml:1:4: v.b: missing (required)");
  EXPECT_EQ(error_of([] { kReader.require_keys(value("{[1]: 2}"), "v", {"a"}, {}); }), "f.yaml:1:5: v: keys must be plain names (got a list)");
  EXPECT_EQ(error_of([] { kReader.require_keys(YAML::Load("a: 1\n{b: 1}: 2\n"), "", {"a"}, {}); }),
            "f.yaml:2:1: (top level): keys must be plain names (got a map)");
  EXPECT_EQ(error_of([] { kReader.require_keys(value("[1]"), "v", {"a"}, {}); }), "f.yaml:1:4: v: must be a map (got a list)");
}

TEST(YamlReader, ReadsText) {
  EXPECT_EQ(kReader.text(value("'any text: at all'"), "v"), "any text: at all");
  EXPECT_EQ(error_of([] { kReader.text(value("[a]"), "v"); }), "f.yaml:1:4: v: must be a text value (got a list)");
}

TEST(YamlReader, ReadsNamesThatCanBeFileNames) {
  EXPECT_EQ(kReader.name(value("ring_3.a-b"), "v"), "ring_3.a-b");
  EXPECT_EQ(kReader.name(value("_" + std::string(63, 'x')), "v").size(), 64u);
  const std::string problem = "must be a name of 1-64 letters, digits, '_', '-' or '.' that starts with a letter, digit or '_'";
  for (const std::string bad : {"''", ".", "..", ".hidden", "-x", "'a b'", "a/b", "caf\xc3\xa9", "x\\\\y"})
    EXPECT_EQ(error_of([&] { kReader.name(value(bad), "v"); }), "f.yaml:1:4: v: " + problem + " (got " + YamlReader::show(value(bad)) + ")")
        << bad;
  EXPECT_EQ(error_of([] { kReader.name(value(std::string(65, 'x')), "v"); }),
            "f.yaml:1:4: v: " + problem + " (got '" + std::string(65, 'x') + "')");
}

TEST(YamlReader, ReadsFiniteNumbers) {
  EXPECT_EQ(kReader.number(value("1.5"), "v"), 1.5);
  EXPECT_EQ(kReader.number(value("-2e3"), "v"), -2000);
  for (const std::string bad : {"big", "1.5x", "' 1'", "''", "[1]"})
    EXPECT_EQ(error_of([&] { kReader.number(value(bad), "v"); }), "f.yaml:1:4: v: must be a number (got " + YamlReader::show(value(bad)) + ")")
        << bad;
  for (const std::string bad : {".nan", ".NaN", ".inf", "-.inf", "+.INF", "1e400", "nan", "-infinity"})
    EXPECT_EQ(error_of([&] { kReader.number(value(bad), "v"); }), "f.yaml:1:4: v: must be finite (got '" + bad + "')") << bad;
}

TEST(YamlReader, ReadsPositiveNumbers) {
  EXPECT_EQ(kReader.positive(value("1e-9"), "v"), 1e-9);
  EXPECT_EQ(error_of([] { kReader.positive(value("0"), "v"); }), "f.yaml:1:4: v: must be > 0 (got '0')");
  EXPECT_EQ(error_of([] { kReader.positive(value("-1"), "v"); }), "f.yaml:1:4: v: must be > 0 (got '-1')");
  EXPECT_EQ(error_of([] { kReader.positive(value(".inf"), "v"); }), "f.yaml:1:4: v: must be finite (got '.inf')");
}

TEST(YamlReader, ReadsWholeNumbersInARange) {
  EXPECT_EQ(kReader.integer(value("-3"), "v", -5, 5), -3);
  EXPECT_EQ(kReader.integer(value("007"), "v", 0, 10), 7);
  EXPECT_EQ(kReader.integer(value("999999999999999999"), "v", 0, 999999999999999999), 999999999999999999);
  for (const std::string bad : {"6", "-6", "1.0", "1e0", "+1", "'-'", "''", "x", "1000000000000000000"})
    EXPECT_EQ(error_of([&] { kReader.integer(value(bad), "v", -5, 5); }),
              "f.yaml:1:4: v: must be a whole number from -5 to 5 (got " + YamlReader::show(value(bad)) + ")")
        << bad;
}

TEST(YamlReader, ReadsUnsignedWholeNumbers) {
  EXPECT_EQ(kReader.unsigned_integer(value("0"), "v"), 0u);
  EXPECT_EQ(kReader.unsigned_integer(value("9999999999999999999"), "v"), 9999999999999999999ull);
  for (const std::string bad : {"-1", "10000000000000000000", "1.5", "''"})
    EXPECT_EQ(error_of([&] { kReader.unsigned_integer(value(bad), "v"); }),
              "f.yaml:1:4: v: must be a whole number from 0 to 10^19 - 1 (got " + YamlReader::show(value(bad)) + ")")
        << bad;
}

TEST(YamlReader, ReadsBooleansAndChoices) {
  EXPECT_TRUE(kReader.boolean(value("true"), "v"));
  EXPECT_FALSE(kReader.boolean(value("false"), "v"));
  EXPECT_EQ(error_of([] { kReader.boolean(value("yes"), "v"); }), "f.yaml:1:4: v: must be true or false (got 'yes')");
  EXPECT_EQ(error_of([] { kReader.boolean(value("True"), "v"); }), "f.yaml:1:4: v: must be true or false (got 'True')");
  EXPECT_EQ(kReader.choice(value("ring"), "v", {"ring", "grid"}), "ring");
  EXPECT_EQ(error_of([] { kReader.choice(value("line"), "v", {"ring", "grid"}); }), "f.yaml:1:4: v: must be one of grid, ring (got 'line')");
}

TEST(YamlReader, ReadsVectors) {
  EXPECT_EQ(kReader.vec3(value("[1, 2, 3]"), "v"), Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(error_of([] { kReader.vec3(value("[1, 2]"), "v"); }), "f.yaml:1:4: v: must be a list of 3 numbers (got a list)");
  EXPECT_EQ(error_of([] { kReader.vec3(value("[1, 2, 3, 4]"), "v"); }), "f.yaml:1:4: v: must be a list of 3 numbers (got a list)");
  EXPECT_EQ(error_of([] { kReader.vec3(value("[1, x, 3]"), "v"); }), "f.yaml:1:8: v[1]: must be a number (got 'x')");
  EXPECT_EQ(kReader.vector(value("[]"), "v").size(), 0);
  EXPECT_EQ(kReader.vector(value("[0.5, -1]"), "v"), Eigen::Vector2d(0.5, -1));
  EXPECT_EQ(error_of([] { kReader.vector(value("1"), "v"); }), "f.yaml:1:4: v: must be a list (got '1')");
  EXPECT_EQ(error_of([] { kReader.vector(value("[1, .inf]"), "v"); }), "f.yaml:1:8: v[1]: must be finite (got '.inf')");
}

}  // namespace
}  // namespace ferry
