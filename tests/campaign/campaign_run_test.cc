// Running campaigns with stand-in runners: the same records whatever -j or sharding, crash and limit
// isolation, resume after kill -9, merge of shards and the folder's refusals.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <sstream>
#include <thread>

#include "campaign/execute.h"
#include "campaign/results.h"
#include "common/errors.h"
#include "support/scratch_folder.h"
#include "support_runners.h"

namespace {
namespace fs = std::filesystem;
using ferry::InputError;
using ferry::campaign::Campaign;
using ferry::campaign::ExecuteOptions;
using ferry::test::Misbehaviour;
using ferry::test::StandInRunner;

fs::path write_spec(const fs::path& dir, const std::string& extra = "") {
  fs::create_directories(dir);
  std::ofstream(dir / "spec.yaml") << "name: t\ngenerator:\n  layout: {shape: ring, regions: 3}\n  agents: {count: 1, model: "
                                   << FERRY_ASSETS_DIR
                                   << "/models/paper_agent.urdf, park: [-0.17, 0.0, 1.5707963267948966]}\n  goals: permutation\n"
                                      "sweep:\n  control.kappa: [5, 7]\nseeds: {from: 1, to: 4}\nkeep: failures\n"
                                   << extra;
  return dir / "spec.yaml";
}

std::string slurp(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// campaign.csv without the wall_* columns (the last five): what must be identical run to run.
std::string deterministic_csv(const fs::path& folder) {
  std::istringstream lines(slurp(folder / "campaign.csv"));
  std::string out;
  for (std::string line; std::getline(lines, line);) {
    for (int i = 0; i < 5; ++i) line = line.substr(0, line.rfind(','));
    out += line + "\n";
  }
  return out;
}

ferry::campaign::CampaignCounts run(const Campaign& c, const fs::path& out, int jobs, const StandInRunner& runner, int shard = 1, int of = 1) {
  ExecuteOptions options;
  options.output_dir = out;
  options.jobs = jobs;
  options.quiet = true;
  options.shard_index = shard;
  options.shard_count = of;
  return ferry::campaign::run_local(c, options, runner);
}

TEST(CampaignRun, RecordsAreTheSameWhateverTheNumberOfWorkers) {
  ferry::test::ScratchFolder dir;
  const Campaign c = ferry::campaign::load_campaign(write_spec(dir.path()));
  const StandInRunner runner;
  const auto one = run(c, dir / "j1", 1, runner);
  const auto three = run(c, dir / "j3", 3, runner);
  EXPECT_EQ(one.total, 8);
  EXPECT_EQ(one.pass + one.fail, 8);
  EXPECT_EQ(three.pass, one.pass);
  EXPECT_EQ(deterministic_csv(dir / "j1"), deterministic_csv(dir / "j3"));
  // (seed + kappa) % 3 == 0 fails: seeds 1 and 4 with kappa 5, seed 2 with kappa 7.
  EXPECT_EQ(one.fail, 3);
  for (const char* id : {"0000", "0003", "0005"}) {
    EXPECT_TRUE(fs::exists(dir / "j1" / "failures" / id / "repro.txt")) << id;
    EXPECT_TRUE(fs::exists(dir / "j1" / "failures" / id / "scenario.yaml")) << id;
  }
  EXPECT_FALSE(fs::exists(dir / "j1" / "work" / "0001")) << "a passing instance's folder is removed with keep: failures";
  EXPECT_TRUE(fs::exists(dir / "j1" / "scenarios" / "0007.yaml"));

  // The summary's statistics, computed by hand: 5 of 8 pass (2 of 4 with kappa 5, 3 of 4 with 7);
  // Wilson (p̂ + z²/2n ± z √(p̂(1 − p̂)/n + z²/4n²)) / (1 + z²/n) with z = 1.959964.
  const std::string summary = slurp(dir / "j1" / "summary.md");
  EXPECT_NE(summary.find("| all | 8 | 5 | 62.5 % | 30.6 % – 86.3 % |"), std::string::npos) << summary;
  EXPECT_NE(summary.find("| 5 | 4 | 2 | 50.0 % | 15.0 % – 85.0 % |"), std::string::npos) << summary;
  EXPECT_NE(summary.find("| 7 | 4 | 3 | 75.0 % | 30.1 % – 95.4 % |"), std::string::npos) << summary;
  // Simulated times seed × kappa: 5 7 10 14 15 20 21 28; type-7 quantiles h = 7 q: 5 % → 5 + 0.35 · 2,
  // 25 % → 7 + 0.75 · 3, median → (14 + 15) / 2, 75 % → 20 + 0.25 · 1, 95 % → 21 + 0.65 · 7.
  EXPECT_NE(summary.find("| simulated | 8 | 5.000 | 5.700 | 9.250 | 14.500 | 20.250 | 25.550 | 28.000 |"), std::string::npos) << summary;
}

TEST(CampaignRun, ACrashingHangingOrMemoryHungryInstanceIsAnErrorAndTheCampaignGoesOn) {
  ferry::test::ScratchFolder dir;
  const Campaign c = ferry::campaign::load_campaign(write_spec(dir.path(), "limits: {time: 1, memory: 2048}\n"));
  for (const auto& [misbehaviour, expected] : {std::pair{Misbehaviour::kCrash, std::string("the worker was killed by signal 6")},
                                               std::pair{Misbehaviour::kHang, std::string("exceeded the time limit of 1 s")},
                                               std::pair{Misbehaviour::kMemory, std::string("out of memory (the limit is 2048 MiB")}}) {
    const fs::path out = dir / ("m" + std::to_string(static_cast<int>(misbehaviour)));
    const auto counts = run(c, out, 2, StandInRunner(misbehaviour));
    EXPECT_EQ(counts.error, 2) << expected;  // seed 2, with both kappas
    EXPECT_EQ(counts.pass + counts.fail, 6) << expected;
    std::istringstream lines(slurp(out / "results.jsonl"));
    int errors = 0;
    for (std::string line; std::getline(lines, line);) {
      const ferry::campaign::InstanceResult r = ferry::campaign::parse_result_line(line, "test");
      if (r.seed != 2) continue;
      ++errors;
      EXPECT_EQ(r.status, ferry::campaign::InstanceStatus::kError);
      EXPECT_EQ(r.failure.rfind(expected, 0), 0u) << r.failure;
      EXPECT_NE(r.stderr_tail.find("stand-in: misbehaving now"), std::string::npos) << r.stderr_tail;
      EXPECT_TRUE(fs::exists(out / "failures" / r.id / "worker.log"));
    }
    EXPECT_EQ(errors, 2);
  }
}

// Every status has one name, read back as itself; a record with any other is refused.
TEST(CampaignRun, StatusNamesRoundTripThroughARecordAndUnknownOnesAreRefused) {
  using ferry::campaign::InstanceStatus;
  for (InstanceStatus status : {InstanceStatus::kPass, InstanceStatus::kFail, InstanceStatus::kUnsatisfiable, InstanceStatus::kInvalid,
                                InstanceStatus::kError}) {
    ferry::campaign::InstanceResult r;
    r.status = status;
    const std::string line = ferry::campaign::result_line(r);
    EXPECT_NE(line.find(std::string("\"status\":\"") + ferry::campaign::status_name(status) + "\""), std::string::npos) << line;
    EXPECT_EQ(ferry::campaign::parse_result_line(line, "test").status, status) << line;
  }
  std::string line = ferry::campaign::result_line({});
  line.replace(line.find("\"error\""), 7, "\"passed\"");
  try {
    ferry::campaign::parse_result_line(line, "results.jsonl:3");
    ADD_FAILURE() << "accepted " << line;
  } catch (const InputError& error) {
    EXPECT_STREQ(error.what(), "results.jsonl:3: not a campaign result record (status 'passed' is none of pass, fail, unsatisfiable, invalid, error)");
  }
}

TEST(CampaignRun, AnInstanceWhoseRunRefusesItsInputIsInvalid) {
  ferry::test::ScratchFolder dir;
  const Campaign c = ferry::campaign::load_campaign(write_spec(dir.path()));
  const auto counts = run(c, dir / "out", 2, StandInRunner(Misbehaviour::kRefuse));
  EXPECT_EQ(counts.invalid, 2);
  EXPECT_EQ(counts.error, 0);
  EXPECT_NE(slurp(dir / "out" / "campaign.csv").find("stand-in: this scenario is refused"), std::string::npos);
}

TEST(CampaignRun, AKilledCampaignResumesAndSkipsWhatItFinished) {
  ferry::test::ScratchFolder dir;
  const Campaign c = ferry::campaign::load_campaign(write_spec(dir.path()));
  const StandInRunner slow(Misbehaviour::kSlow);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    run(c, dir / "killed", 1, slow);
    ::_exit(0);
  }
  // Kill -9 once three instances are recorded (each takes 150 ms).
  for (int wait = 0; wait < 400; ++wait) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    std::istringstream lines(slurp(dir / "killed" / "results.jsonl"));
    int n = 0;
    for (std::string line; std::getline(lines, line);) ++n;
    if (n >= 3) break;
  }
  ::kill(child, SIGKILL);
  ::waitpid(child, nullptr, 0);
  // Its workers die with it (PR_SET_PDEATHSIG), but after it: one forked a moment before the kill
  // may still hold its inherited copy of the folder's lock until it has closed it or died. Wait for
  // that, as a user rerunning the campaign would (the refusal in between is the intended one).
  const fs::path lock = dir / ".killed.lock";
  bool free = false;
  for (int wait = 0; wait < 500 && !free; ++wait) {
    const int fd = ::open(lock.c_str(), O_RDWR | O_CLOEXEC);
    free = fd >= 0 && ::flock(fd, LOCK_EX | LOCK_NB) == 0;
    if (fd >= 0) ::close(fd);
    if (!free) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_TRUE(free) << lock << " still locked 5 s after the campaign was killed";
  // What a kill mid-append leaves: a cut line, dropped on resume.
  std::ofstream(dir / "killed" / "results.jsonl", std::ios::app) << "{\"id\": \"00";
  const auto resumed = run(c, dir / "killed", 2, slow);
  EXPECT_GE(resumed.skipped, 3);
  EXPECT_LT(resumed.skipped, 8);
  run(c, dir / "whole", 1, StandInRunner());
  EXPECT_EQ(deterministic_csv(dir / "killed"), deterministic_csv(dir / "whole"));
  // A complete campaign run again runs nothing.
  EXPECT_EQ(run(c, dir / "whole", 1, StandInRunner()).skipped, 8);
}

TEST(CampaignRun, ShardsMergeIntoTheWholeCampaignAndMismatchesAreRefused) {
  ferry::test::ScratchFolder dir;
  const Campaign c = ferry::campaign::load_campaign(write_spec(dir.path()));
  const StandInRunner runner;
  EXPECT_EQ(run(c, dir / "s1", 1, runner, 1, 3).total, 3);  // instances 0, 3, 6
  run(c, dir / "s2", 1, runner, 2, 3);
  run(c, dir / "s3", 1, runner, 3, 3);
  run(c, dir / "whole", 2, runner);
  ExecuteOptions options;
  options.quiet = true;
  options.output_dir = dir / "partial";
  std::vector<std::string> missing;
  ferry::campaign::merge_folders({dir / "s1", dir / "s2"}, options, missing);
  EXPECT_EQ(missing, (std::vector<std::string>{"0002", "0005"}));
  options.output_dir = dir / "merged";
  missing.clear();
  ferry::campaign::merge_folders({dir / "s1", dir / "s2", dir / "s3"}, options, missing);
  EXPECT_TRUE(missing.empty());
  EXPECT_EQ(deterministic_csv(dir / "merged"), deterministic_csv(dir / "whole"));
  EXPECT_NE(slurp(dir / "merged" / "failures" / "0003" / "repro.txt").find((dir / "merged" / "failures" / "0003" / "scenario.yaml").string()),
            std::string::npos)
      << "the merged folder's repro command names its own copy";

  options.output_dir = dir / "twice";
  EXPECT_THROW(ferry::campaign::merge_folders({dir / "s1", dir / "s1"}, options, missing), InputError);
  // Another spec (other seeds) cannot be merged with these shards.
  const Campaign other = ferry::campaign::load_campaign(write_spec(dir / "other", "cycles: 2\n"));
  run(other, dir / "o2", 1, runner, 2, 3);
  try {
    ferry::campaign::merge_folders({dir / "s1", dir / "o2"}, options, missing);
    ADD_FAILURE() << "merged shards of two specs";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("comes from another spec"), std::string::npos) << error.what();
  }
  EXPECT_FALSE(fs::exists(dir / "twice"));
}

TEST(CampaignRun, TheFolderIsNeverTakenFromAnotherSpecOrFromTheUser) {
  ferry::test::ScratchFolder dir;
  const Campaign c = ferry::campaign::load_campaign(write_spec(dir.path()));
  const Campaign other = ferry::campaign::load_campaign(write_spec(dir / "other", "cycles: 2\n"));
  const StandInRunner runner;
  run(c, dir / "out", 1, runner);
  EXPECT_THROW(run(other, dir / "out", 1, runner), InputError);
  EXPECT_THROW(run(c, dir / "out", 1, runner, 1, 2), InputError) << "another shard of the same spec";
  fs::create_directories(dir / "mine");
  std::ofstream(dir / "mine" / "notes.txt") << "keep me";
  EXPECT_THROW(run(c, dir / "mine", 1, runner), InputError);
  std::ofstream(dir / "mine" / "summary.md") << "mine too";
  ExecuteOptions options;
  options.output_dir = dir / "mine";
  options.quiet = true;
  options.force = true;
  EXPECT_THROW(ferry::campaign::run_local(c, options, runner), InputError) << "summary.md is the user's";
  fs::remove(dir / "mine" / "summary.md");
  ferry::campaign::run_local(c, options, runner);
  EXPECT_EQ(slurp(dir / "mine" / "notes.txt"), "keep me");
}

}  // namespace
