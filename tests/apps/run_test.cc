// `ferry run` end to end on the paper's LTL scenario (one cycle of the suffix): every output exists,
// the report says pass, the verifier run on its own agrees, a second run is byte-identical, and bad
// input or an unsatisfiable task fail cleanly.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>

#include "support.h"

namespace ferry::test {
namespace {
namespace fs = std::filesystem;

const std::string kLtlScenario = (fs::path(FERRY_ASSETS_DIR) / "scenarios" / "paper_sec5_ltl.yaml").string();

class RunTwice : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scratch_ = new ScratchFolder("run_twice");
    for (const char* name : {"first", "second"}) {
      results_[name] = run_ferry({"run", kLtlScenario, "--cycles", "1", "--no-video", "--quiet", "-o", (scratch_->path() / name).string()},
                                 scratch_->path());
    }
  }
  static void TearDownTestSuite() { delete scratch_; }
  static fs::path dir(const char* name) { return scratch_->path() / name; }
  static inline ScratchFolder* scratch_ = nullptr;
  static inline std::map<std::string, ProcessResult> results_;
};

TEST_F(RunTwice, SucceedsAndWritesEveryOutput) {
  ASSERT_EQ(results_["first"].exit_code, 0) << results_["first"].out << results_["first"].err;
  std::vector<std::string> files = {"plan.json", "ts.dot", "trajectory.csv", "trajectory.csv.json", "verify.json", "report.md", "timing.json"};
#ifdef FERRY_WITH_RENDERING
  for (const char* figure : {"fig3.png", "fig4.png", "timeseries.png", "fig2_round1.png"}) files.push_back(figure);
#endif
  for (const std::string& file : files) {
    EXPECT_TRUE(fs::is_regular_file(dir("first") / file)) << file;
    EXPECT_GT(fs::file_size(dir("first") / file), 0u) << file;
  }
  const std::string report = slurp(dir("first") / "report.md");
  EXPECT_NE(report.find("**Verdict: PASS**"), std::string::npos) << report;
  EXPECT_NE(report.find("reachable 8"), std::string::npos);  // Fig. 3: 32 -> 16 -> 8 states
  EXPECT_NE(slurp(dir("first") / "verify.json").find("\"verdict\": \"pass\""), std::string::npos);
  // No staging folder is left beside the output.
  for (const auto& entry : fs::directory_iterator(scratch_->path()))
    EXPECT_EQ(entry.path().filename().string().find(".partial"), std::string::npos) << entry.path();
}

TEST_F(RunTwice, IndependentVerifierAgrees) {
  ASSERT_EQ(results_["first"].exit_code, 0);
  const ProcessResult verdict = run_ferry({"verify", kLtlScenario, (dir("first") / "trajectory.csv").string(), "--plan",
                                           (dir("first") / "plan.json").string(), "--strict", "-o",
                                           (scratch_->path() / "verify_again.json").string()},
                                          scratch_->path());
  EXPECT_EQ(verdict.exit_code, 0) << verdict.out << verdict.err;
}

TEST_F(RunTwice, SecondRunIsByteIdentical) {
  ASSERT_EQ(results_["second"].exit_code, 0);
  for (const char* file : {"plan.json", "report.md", "trajectory.csv", "verify.json", "ts.dot"})
    EXPECT_EQ(slurp(dir("first") / file), slurp(dir("second") / file)) << file << " differs between two runs";
}

TEST(RunBadInput, MissingScenarioWritesNothing) {
  ScratchFolder scratch;
  const ProcessResult r = run_ferry({"run", (scratch.path() / "missing.yaml").string(), "-o", (scratch.path() / "out").string()}, scratch.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("missing.yaml: file not found"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::is_empty(scratch.path()));
}

TEST(RunBadInput, UnwritableOutputFolderWritesNothing) {
  ScratchFolder scratch;
  std::ofstream(scratch.path() / "a_file") << "not a folder";
  const ProcessResult r = run_ferry({"run", kLtlScenario, "-o", (scratch.path() / "a_file" / "out").string()}, scratch.path());
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("a_file/out"), std::string::npos) << r.err;
  EXPECT_EQ(std::distance(fs::directory_iterator(scratch.path()), fs::directory_iterator()), 1);  // only a_file
}

// The output-folder contract end to end (docs/formats.md): a rerun replaces the run folder; a file
// the user added to it makes the next run refuse (exit 2) until --force, which keeps the file.
TEST(RunOutputFolder, ReplacesItsOwnRunAndNeverDeletesTheUsersFiles) {
  ScratchFolder scratch;
  const fs::path out = scratch.path() / "out";
  const std::vector<std::string> run = {"run", kLtlScenario, "--cycles", "1", "--no-figures", "--quiet", "-o", out.string()};
  ASSERT_EQ(run_ferry(run, scratch.path()).exit_code, 0);
  ASSERT_EQ(run_ferry(run, scratch.path()).exit_code, 0);
  EXPECT_EQ(std::distance(fs::directory_iterator(scratch.path()), fs::directory_iterator()), 1);  // no staging, lock or old folder
  std::ofstream(out / "notes.md") << "my notes";
  const ProcessResult refused = run_ferry(run, scratch.path());
  EXPECT_EQ(refused.exit_code, 2) << refused.err;
  EXPECT_NE(refused.err.find("holds files Ferry did not write (notes.md)"), std::string::npos) << refused.err;
  std::vector<std::string> forced = run;
  forced.push_back("--force");
  ASSERT_EQ(run_ferry(forced, scratch.path()).exit_code, 0);
  EXPECT_EQ(slurp(out / "notes.md"), "my notes");
  EXPECT_TRUE(fs::is_regular_file(out / "report.md"));
  EXPECT_EQ(std::distance(fs::directory_iterator(scratch.path()), fs::directory_iterator()), 1);
}

// Writes the LTL scenario with `from` (which must occur) replaced by `to` into `folder`, with the
// model paths made absolute; returns its path.
fs::path scenario_variant(const fs::path& folder, const std::string& from, const std::string& to) {
  std::string yaml = slurp(kLtlScenario);
  const std::size_t at = yaml.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  yaml.replace(at, from.size(), to);
  const std::string models = "../models/";
  for (std::size_t m = yaml.find(models); m != std::string::npos; m = yaml.find(models, m))
    yaml.replace(m, models.size(), (fs::path(FERRY_ASSETS_DIR) / "models").string() + "/");
  const fs::path path = folder / "variant.yaml";
  std::ofstream(path) << yaml;
  return path;
}

TEST(RunUnsatisfiable, ReportsTheFormulasAndExitsOne) {
  ScratchFolder scratch;
  // a1 must stay in pi1 yet reach pi2.
  const fs::path unsat = scenario_variant(scratch.path(), "task: \"G F (red & F blue)\"", "task: \"G red & F blue\"");
  const ProcessResult r = run_ferry({"run", unsat.string(), "--quiet", "-o", (scratch.path() / "out").string()},
                                    scratch.path());
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("unsatisfiable"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("G red & F blue"), std::string::npos) << "the message must name the formula: " << r.out;
  const std::string report = slurp(scratch.path() / "out" / "report.md");
  EXPECT_NE(report.find("**What to try:** No run of the transition system satisfies all tasks together"), std::string::npos) << report;
}

// A scenario with only names, regions, models, starts, labels and tasks (docs/scenario.md, "Derived
// configurations") runs end to end and verifies (about 10 s: one cycle, no figures).
TEST(RunDerivedConfigurations, RunsAndVerifies) {
  ScratchFolder scratch;
  const fs::path scenario = fs::path(FERRY_ASSETS_DIR) / "scenarios" / "derived_configurations.yaml";
  const ProcessResult r = run_ferry({"run", scenario.string(), "--cycles", "1", "--no-figures", "--quiet", "-o",
                                     (scratch.path() / "out").string()}, scratch.path());
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(slurp(scratch.path() / "out" / "report.md").find("**Verdict: PASS**"), std::string::npos);
}

// A round that cannot finish in time stops the run: everything produced so far is written, the
// report says which round ended how, and the exit code is 1.
TEST(RunTimeout, StopsCleanlyWritesWhatItHasAndExitsOne) {
  ScratchFolder scratch;
  // 0.2 s of simulated time is far too short for the first round (each takes seconds).
  const fs::path hurried = scenario_variant(scratch.path(), "max_round_time: 60", "max_round_time: 0.2");
  const fs::path out = scratch.path() / "out";
  const ProcessResult r = run_ferry({"run", hurried.string(), "--no-video", "--quiet", "-o", out.string()}, scratch.path());
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  for (const char* file : {"plan.json", "trajectory.csv", "verify.json", "report.md"})
    EXPECT_TRUE(fs::is_regular_file(out / file)) << file;
  const std::string report = slurp(out / "report.md");
  EXPECT_NE(report.find("**Verdict: FAILED**"), std::string::npos) << report;
  EXPECT_NE(report.find("ended timeout"), std::string::npos) << report;
  EXPECT_NE(report.find("the run stopped there"), std::string::npos) << report;
  EXPECT_NE(report.find("**What to try:** The round did not reach its goals within simulation.max_round_time"), std::string::npos) << report;
}

}  // namespace
}  // namespace ferry::test
