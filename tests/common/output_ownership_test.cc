// Ferry replaces a file only if it wrote it, and tells its own files by what they hold.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "common/errors.h"
#include "common/output_ownership.h"
#include "support/scratch_folder.h"

namespace ferry {
namespace {
namespace fs = std::filesystem;

class OutputOwnership : public ::testing::Test {
 protected:
  fs::path file(const std::string& name, const std::string& content) const {
    const fs::path path = dir_ / name;
    std::ofstream(path, std::ios::binary) << content;
    return path;
  }
  test::ScratchFolder scratch_;
  const fs::path& dir_ = scratch_.path();
};

TEST_F(OutputOwnership, FerrysJsonOutputsAreRecognisedByTheirFormat) {
  EXPECT_TRUE(replaceable_by_ferry(file("plan.json", "{\n  \"format\": \"ferry-plan-2\",\n  \"status\": \"satisfied\"\n}\n")));
  EXPECT_TRUE(replaceable_by_ferry(file("v.json", "{\"acceleration_bound_exceeded\": 0, \"format\": \"ferry-verify-1\"}")));
  EXPECT_TRUE(replaceable_by_ferry(file("answers.json", "[\n  {\"id\": \"q1\", \"value\": 0.5},\n  {\"id\": \"q2\", \"value\": true}\n]\n")));
  EXPECT_TRUE(replaceable_by_ferry(file("none.json", "[]\n")));  // no queries answered
  EXPECT_FALSE(replaceable_by_ferry(file("package.json", "{\"name\": \"mine\", \"format\": \"other\"}")));
  EXPECT_FALSE(replaceable_by_ferry(file("nested.json", "{\"data\": {\"format\": \"ferry-plan-2\"}}")));
  EXPECT_FALSE(replaceable_by_ferry(file("list.json", "[{\"id\": 1, \"value\": 2, \"note\": \"mine\"}]")));
  EXPECT_FALSE(replaceable_by_ferry(file("broken.json", "{\"format\": \"ferry-plan-2\"")));  // not JSON
}

TEST_F(OutputOwnership, TrajectoryCsvIsRecognisedByItsHeader) {
  EXPECT_TRUE(replaceable_by_ferry(file("t.csv", "t,round,a1/q0,a1/qd0\n0,0,1,0\n")));
  EXPECT_FALSE(replaceable_by_ferry(file("measurements.csv", "time,round,value\n0,0,1\n")));
}

TEST_F(OutputOwnership, OtherFilesNeedTheMarkNearTheirStartOrEnd) {
  const std::string mark = kWrittenByFerry;
  EXPECT_TRUE(replaceable_by_ferry(file("ts.dot", "// " + mark + ": the transition system\ndigraph ts {}\n")));
  EXPECT_TRUE(replaceable_by_ferry(file("late.pdf", std::string(3 << 20, 'x') + "%" + mark + "\n")));
  EXPECT_FALSE(replaceable_by_ferry(file("middle.bin", std::string(2 << 20, 'x') + mark + std::string(2 << 20, 'x'))));
  EXPECT_FALSE(replaceable_by_ferry(file("photo.png", "\x89PNG\r\n\x1a\n and the user's pixels")));
  EXPECT_FALSE(replaceable_by_ferry(file("notes.md", "written by me")));
}

TEST_F(OutputOwnership, AnEmptyFileHoldsNothingToLose) { EXPECT_TRUE(replaceable_by_ferry(file("mktemp.json", ""))); }

TEST_F(OutputOwnership, RequireReplaceableNamesThePathAndWhy) {
  EXPECT_NO_THROW(require_replaceable(dir_ / "missing.json"));
  auto message = [](const fs::path& path) {
    try {
      require_replaceable(path);
    } catch (const InputError& error) {
      return std::string(error.what());
    }
    return std::string("accepted");
  };
  const fs::path mine = file("mine.yaml", "name: mine\n");
  EXPECT_EQ(message(mine), mine.string() + ": exists and is not a file Ferry wrote; Ferry replaces only files it wrote: choose another name or move it away");
  fs::create_directory(dir_ / "folder.png");
  EXPECT_NE(message(dir_ / "folder.png").find("exists and is not a regular file"), std::string::npos);
  const fs::path plan = file("plan.json", "{\"format\": \"ferry-plan-2\"}");
  fs::create_symlink(plan, dir_ / "link.json");
  EXPECT_NE(message(dir_ / "link.json").find("is a symbolic link"), std::string::npos);  // the link would be replaced
  EXPECT_EQ(message(plan), "accepted");
}

}  // namespace
}  // namespace ferry
