// Echoed input values (common/echoed.h, common/echoed_json.h): short values whole, long ones cut to a
// bounded length that says how long they were, deep JSON without recursing through it.
#include "common/echoed.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "common/echoed_json.h"

namespace ferry {
namespace {

TEST(Echoed, ShortTextIsWhole) {
  EXPECT_EQ(echoed(""), "");
  EXPECT_EQ(echoed("big"), "big");
  EXPECT_EQ(echoed(std::string(kMaxEchoedBytes, 'x')), std::string(kMaxEchoedBytes, 'x'));
}

TEST(Echoed, LongTextIsCutAndSaysItsLength) {
  const std::string text(60'000'000, '7');
  EXPECT_EQ(echoed(text), std::string(kMaxEchoedBytes, '7') + "… (60000000 bytes in all)");
  EXPECT_EQ(echoed_start(text), std::string(kMaxEchoedBytes, '7') + "…");
}

TEST(Echoed, NeverCutsAUtf8Character) {
  // 99 ASCII bytes, then 'é' (2 bytes) across the cut at byte 100.
  const std::string text = std::string(kMaxEchoedBytes - 1, 'a') + "\xC3\xA9" + std::string(50, 'b');
  EXPECT_EQ(echoed_start(text), std::string(kMaxEchoedBytes - 1, 'a') + "…");
}

TEST(EchoedJson, SmallValuesAsCompactJson) {
  EXPECT_EQ(echoed_json(nlohmann::json::parse(R"({"a": [1, 2.5, "x"], "b": null})")), R"({"a":[1,2.5,"x"],"b":null})");
  EXPECT_EQ(echoed_json(nlohmann::ordered_json::parse(R"({"z": true, "a": 1})")), R"({"z":true,"a":1})");
}

TEST(EchoedJson, DeepNestingIsCutWithoutRecursingThroughIt) {
  // 200 KB of brackets: nlohmann's own dump() recurses once per level and overflows the stack.
  const nlohmann::json deep = nlohmann::json::parse(std::string(100000, '[') + std::string(100000, ']'));
  EXPECT_EQ(echoed_json(deep), std::string(kMaxEchoedBytes, '[') + "…");
}

TEST(EchoedJson, LongStringsAndKeysAreCut) {
  const nlohmann::json value = {{std::string(5000, 'k'), std::string(5000, 'v')}};
  const std::string text = echoed_json(value);
  EXPECT_LE(text.size(), kMaxEchoedBytes + 4);
  EXPECT_EQ(text.substr(0, 3), "{\"k");
}

TEST(JsonErrorText, DropsTheTagAndCutsTheQuotedInput) {
  try {
    [[maybe_unused]] const nlohmann::json parsed = nlohmann::json::parse("[\"" + std::string(5000, 'a') + "\x01\"]");  // a control character ends the string
    FAIL();
  } catch (const nlohmann::json::exception& error) {
    const std::string text = json_error_text(error);
    EXPECT_EQ(text.rfind("parse error at line 1, column ", 0), 0u) << text;
    EXPECT_NE(text.find("last read: '\"aaaa"), std::string::npos) << text;
    EXPECT_NE(text.find("bytes in all)'"), std::string::npos) << text;
    EXPECT_LT(text.size(), 400u) << text;
  }
  try {
    [[maybe_unused]] const nlohmann::json parsed = nlohmann::json::parse("1e400");
    FAIL();
  } catch (const nlohmann::json::exception& error) {
    EXPECT_EQ(json_error_text(error), "number overflow parsing '1e400'");
  }
}

}  // namespace
}  // namespace ferry
