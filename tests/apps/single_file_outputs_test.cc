// Single-file outputs (docs/formats.md, "Single-file outputs"): running a command again replaces what
// it wrote before, but a user's file of the same name is refused (exit 2) and kept byte for byte,
// before the command does its work and with nothing else written.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "support.h"

namespace ferry::test {
namespace {
namespace fs = std::filesystem;

const std::string kLtlScenario = (fs::path(FERRY_ASSETS_DIR) / "scenarios" / "paper_sec5_ltl.yaml").string();
const std::string kUsersContent = "the user's own file, not Ferry's\n";

std::set<std::string> names_in(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) names.insert(entry.path().filename().string());
  return names;
}

// Runs `args` in a folder holding only `name` with the user's content: refused, the file unchanged.
void expect_refused_over_users_file(const std::string& test, const std::string& name, const std::vector<std::string>& args) {
  const ScratchFolder scratch(test);
  std::ofstream(scratch.path() / name) << kUsersContent;
  const ProcessResult r = run_ferry(args, scratch.path());
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find(name + ": exists and is not a file Ferry wrote; Ferry replaces only files it wrote"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(scratch.path() / name), kUsersContent);
  EXPECT_EQ(names_in(scratch.path()), std::set<std::string>{name});
}

TEST(SingleFileOutputs, PlanReplacesItsOwnPlanAndDotButNoOtherFile) {
  const ScratchFolder scratch("single_file_plan");
  for (int run = 0; run < 2; ++run) {
    const ProcessResult r = run_ferry({"plan", kLtlScenario, "--quiet", "-o", "plan.json", "--dot", "ts.dot"}, scratch.path());
    ASSERT_EQ(r.exit_code, 0) << "run " << run << ": " << r.err;
  }
  expect_refused_over_users_file("single_file_plan_users_json", "plan.json", {"plan", kLtlScenario, "--quiet"});
  // A refused --dot leaves no plan.json either.
  expect_refused_over_users_file("single_file_plan_users_dot", "ts.dot", {"plan", kLtlScenario, "--quiet", "--dot", "ts.dot"});
}

TEST(SingleFileOutputs, SimulateRefusesBeforeSimulating) {
  expect_refused_over_users_file("single_file_simulate_csv", "mine.csv", {"simulate", kLtlScenario, "-o", "mine.csv"});
  expect_refused_over_users_file("single_file_simulate_sidecar", "mine.csv.json", {"simulate", kLtlScenario, "-o", "mine.csv"});
}

TEST(SingleFileOutputs, QueryReplacesItsOwnAnswers) {
  const ScratchFolder scratch("single_file_query");
  std::ofstream(scratch.path() / "q.json") << R"([{"id": "q1", "op": "distance", "a": {"ball": {"center": [0, 0, 0], "radius": 1}},)"
                                              R"( "b": {"ball": {"center": [3, 0, 0], "radius": 1}}}])";
  for (int run = 0; run < 2; ++run) {
    const ProcessResult r = run_ferry({"query", "q.json", "-o", "answers.json"}, scratch.path());
    ASSERT_EQ(r.exit_code, 0) << "run " << run << ": " << r.err;
  }
  EXPECT_NE(slurp(scratch.path() / "answers.json").find("\"q1\""), std::string::npos);
  const ScratchFolder users("single_file_query_users");
  fs::copy_file(scratch.path() / "q.json", users.path() / "q.json");
  std::ofstream(users.path() / "answers.json") << kUsersContent;
  const ProcessResult r = run_ferry({"query", "q.json", "-o", "answers.json"}, users.path());
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(slurp(users.path() / "answers.json"), kUsersContent);
}

#ifdef FERRY_WITH_RENDERING
TEST(SingleFileOutputs, RenderReplacesItsOwnFiguresInEveryFormat) {
  const ScratchFolder scratch("single_file_render");
  ASSERT_EQ(run_ferry({"plan", kLtlScenario, "--quiet", "--dot", "ts.dot"}, scratch.path()).exit_code, 0);
  for (const std::string figure : {"fig3.png", "fig3.svg", "fig3.pdf"}) {
    for (int run = 0; run < 2; ++run) {
      const ProcessResult r = run_ferry({"render", kLtlScenario, "--figure", "fig3", "--dot", "ts.dot", "-o", figure}, scratch.path());
      ASSERT_EQ(r.exit_code, 0) << figure << " run " << run << ": " << r.err;
    }
  }
  EXPECT_EQ(slurp(scratch.path() / "fig3.svg").rfind("<?xml", 0), 0u);  // still a well-formed SVG start
  const ScratchFolder users("single_file_render_users");
  fs::copy_file(scratch.path() / "ts.dot", users.path() / "ts.dot");
  std::ofstream(users.path() / "photo.png") << kUsersContent;
  const ProcessResult r = run_ferry({"render", kLtlScenario, "--figure", "fig3", "--dot", "ts.dot", "-o", "photo.png"}, users.path());
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(slurp(users.path() / "photo.png"), kUsersContent);
  EXPECT_EQ(names_in(users.path()), (std::set<std::string>{"photo.png", "ts.dot"}));
}
#endif

}  // namespace
}  // namespace ferry::test
