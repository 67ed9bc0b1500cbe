// The trajectory CSV: exact round trip, and located rejection of malformed files.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "common/atomic_file.h"
#include "common/errors.h"
#include "scenario/trajectory.h"
#include "support/scratch_folder.h"

namespace ferry::scenario {
namespace {

// The file's bytes, read directly: ferry::read_input_file would record it as an input of this process,
// and the tests write some of those files again.
std::string slurp(const std::filesystem::path& path) {
  std::ifstream stream(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(stream), std::istreambuf_iterator<char>());
}

namespace fs = std::filesystem;

const Scenario& scenario() {
  static const Scenario s = load_scenario(fs::path(FERRY_ASSETS_DIR) / "scenarios" / "paper_sec5_transitions.yaml");
  return s;
}

Trajectory two_samples() {
  const Scenario& s = scenario();
  Trajectory trajectory;
  trajectory.dt = s.simulation.dt;
  trajectory.seed = 7;
  for (int k = 0; k < 2; ++k) {
    TrajectorySample sample;
    sample.t = 0.1 * k + 1.0 / 3.0;  // not exactly representable in decimal: tests 17-digit output
    sample.round = 0;
    for (std::size_t i = 0; i < s.agents.size(); ++i) {
      sample.q.push_back(s.initial_configuration(static_cast<int>(i)) + Eigen::Vector3d::Constant(1e-3 * k));
      sample.qd.push_back(Eigen::Vector3d(0.1, -0.2, M_PI / 7));
      sample.grasp.push_back(s.initial_grasp[i]);
    }
    geometry::Pose X_WO = s.initial_object_pose(0);
    X_WO.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
    sample.object_pose.push_back(X_WO);
    sample.phi = k == 0 ? 0.25 : std::numeric_limits<double>::quiet_NaN();
    sample.V = k == 0 ? 7.5 : std::numeric_limits<double>::quiet_NaN();
    trajectory.samples.push_back(sample);
  }
  RoundRecord record;
  record.actions = s.rounds[0];
  record.status = RoundStatus::kReached;
  record.t_end = 0.1;
  trajectory.rounds.push_back(record);
  return trajectory;
}

class TrajectoryFile : public ::testing::Test {
 protected:
  test::ScratchFolder scratch_;
  const fs::path& dir_ = scratch_.path();
};

TEST_F(TrajectoryFile, RoundTripIsExact) {
  const Trajectory written = two_samples();
  write_trajectory(dir_ / "t.csv", scenario(), written);
  const Trajectory read = read_trajectory(dir_ / "t.csv", scenario());
  ASSERT_EQ(read.samples.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(read.samples[k].t, written.samples[k].t);
    for (std::size_t i = 0; i < 3; ++i) {
      EXPECT_EQ(read.samples[k].q[i], written.samples[k].q[i]);
      EXPECT_EQ(read.samples[k].qd[i], written.samples[k].qd[i]);
      EXPECT_EQ(read.samples[k].grasp[i], written.samples[k].grasp[i]);
    }
    EXPECT_EQ(read.samples[k].object_pose[0].translation(), written.samples[k].object_pose[0].translation());
    // The quaternion is printed with 17 digits; rebuilding the matrix costs a few ulps.
    EXPECT_LT((read.samples[k].object_pose[0].linear() - written.samples[k].object_pose[0].linear()).norm(), 1e-15);
  }
  EXPECT_EQ(read.samples[0].phi, 0.25);
  EXPECT_TRUE(std::isnan(read.samples[1].phi));
  ASSERT_EQ(read.rounds.size(), 1u);
  EXPECT_EQ(read.rounds[0].status, RoundStatus::kReached);
  EXPECT_EQ(read.rounds[0].actions[0].type, ActionType::kTransport);
  EXPECT_EQ(read.seed, 7u);
}

TEST_F(TrajectoryFile, EffortLimitsRoundTripAndOlderSidecarsHaveNone) {
  Trajectory written = two_samples();
  EXPECT_TRUE(written.effort_limits.empty());
  write_trajectory(dir_ / "old.csv", scenario(), written);  // no limits known: the field is left out
  EXPECT_EQ(slurp(dir_ / "old.csv.json").find("effort_limits"), std::string::npos);
  EXPECT_TRUE(read_trajectory(dir_ / "old.csv", scenario()).effort_limits.empty());

  const double unbounded = std::numeric_limits<double>::infinity();
  written.effort_limits = {Eigen::Vector3d(1000, 1000, 100), Eigen::Vector3d(1000, 1000, 100),
                           Eigen::Vector3d(1000, unbounded, 2.5)};
  write_trajectory(dir_ / "t.csv", scenario(), written);
  EXPECT_NE(slurp(dir_ / "t.csv.json").find("null"), std::string::npos);  // +inf is written as null
  const Trajectory read = read_trajectory(dir_ / "t.csv", scenario());
  ASSERT_EQ(read.effort_limits.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(read.effort_limits[i], written.effort_limits[i]);
}

TEST_F(TrajectoryFile, MalformedEffortLimitsAreRejectedNamingTheAgent) {
  Trajectory written = two_samples();
  written.effort_limits.assign(3, Eigen::Vector3d(1000, 1000, 100));
  write_trajectory(dir_ / "t.csv", scenario(), written);
  const std::string sidecar = slurp(dir_ / "t.csv.json");
  std::string negative = sidecar;
  negative.replace(negative.find("100.0\n"), 5, "-1");  // a1's θ: the first array in the file
  write_file_atomically(dir_ / "t.csv.json", negative);
  try {
    read_trajectory(dir_ / "t.csv", scenario());
    ADD_FAILURE() << "accepted a negative effort limit";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("effort_limits.a1[2]: must be a positive number or null (got -1)"),
              std::string::npos)
        << error.what();
  }
}

// The closing constraints' clamp of a cooperative run (docs/formats.md `closing`): written when known,
// read back exactly, absent (+inf, unknown) for older sidecars, and a bad value named.
TEST_F(TrajectoryFile, ClosingLimitsRoundTripOlderSidecarsHaveNoneAndBadOnesAreNamed) {
  Trajectory written = two_samples();
  write_trajectory(dir_ / "old.csv", scenario(), written);
  EXPECT_EQ(slurp(dir_ / "old.csv.json").find("closing"), std::string::npos);
  const Trajectory old = read_trajectory(dir_ / "old.csv", scenario());
  EXPECT_TRUE(std::isinf(old.closing_force_limit));
  EXPECT_TRUE(std::isinf(old.closing_pivot_reach));

  written.closing_force_limit = 78.48;
  written.closing_pivot_reach = 1.0000366009968957;
  write_trajectory(dir_ / "t.csv", scenario(), written);
  const Trajectory read = read_trajectory(dir_ / "t.csv", scenario());
  EXPECT_EQ(read.closing_force_limit, written.closing_force_limit);
  EXPECT_EQ(read.closing_pivot_reach, written.closing_pivot_reach);

  write_trajectory(dir_ / "bad.csv", scenario(), written);  // t.csv is now an input: not rewritten
  std::string negative = slurp(dir_ / "bad.csv.json");
  negative.replace(negative.find("78.48"), 5, "-2");
  write_file_atomically(dir_ / "bad.csv.json", negative);
  try {
    read_trajectory(dir_ / "bad.csv", scenario());
    ADD_FAILURE() << "accepted a negative closing force limit";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("closing.force_limit: must be > 0 (got -2)"), std::string::npos) << error.what();
  }
}

// Edits the CSV text of two_samples() and expects a located rejection.
void expect_rejected(const std::function<void(std::string&)>& edit, const std::vector<std::string>& fragments) {
  const test::ScratchFolder dir;
  write_trajectory(dir / "t.csv", scenario(), two_samples(), false);
  std::string text = slurp(dir / "t.csv");
  edit(text);
  try {
    parse_trajectory_csv(text, "t.csv", scenario());
    ADD_FAILURE() << "accepted a bad trajectory";
  } catch (const InputError& error) {
    for (const std::string& f : fragments) EXPECT_NE(std::string(error.what()).find(f), std::string::npos) << f << " in " << error.what();
  }
}

TEST(TrajectoryRejection, UnknownColumn) {
  expect_rejected([](std::string& t) { t.replace(t.find("a1/q0"), 5, "a9/q0"); }, {"t.csv:1", "unknown column 'a9/q0'"});
}
TEST(TrajectoryRejection, MissingColumn) {
  expect_rejected([](std::string& t) {
    // Drop the last column (V) from every line.
    std::string out;
    std::istringstream in(t);
    for (std::string line; std::getline(in, line);) out += line.substr(0, line.rfind(',')) + "\n";
    t = out;
  }, {"t.csv:1", "missing column 'V'"});
}
TEST(TrajectoryRejection, TimeRunsBackwards) {
  expect_rejected([](std::string& t) {
    const std::size_t third = t.find('\n', t.find('\n') + 1) + 1;
    t.replace(third, t.find(',', third) - third, "0.1");
  }, {"t.csv:3", "time runs backwards"});
}
TEST(TrajectoryRejection, NotANumber) {
  expect_rejected([](std::string& t) {
    const std::size_t second = t.find('\n') + 1;
    t.replace(second, t.find(',', second) - second, "nan");
  }, {"t.csv:2", "column 't'", "not finite"});
}
TEST(TrajectoryRejection, ShortRow) {
  expect_rejected([](std::string& t) { t += "1,0,2\n"; }, {"t.csv:4", "3 cells"});
}
TEST(TrajectoryRejection, UnknownGraspedObject) {
  expect_rejected([](std::string& t) { t.replace(t.find(",o1,"), 4, ",o9,"); }, {"t.csv:2", "a1/grasp", "unknown object 'o9'"});
}
TEST(TrajectoryRejection, EmptyFile) {
  try {
    parse_trajectory_csv("", "t.csv", scenario());
    ADD_FAILURE();
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("empty file"), std::string::npos);
  }
}

// Edits the sidecar text of two_samples() and expects a rejection naming the field.
void expect_sidecar_rejected(const std::function<void(std::string&)>& edit, const std::vector<std::string>& fragments) {
  const test::ScratchFolder dir;
  write_trajectory(dir / "t.csv", scenario(), two_samples());
  std::string text = slurp(dir / "t.csv.json");
  edit(text);
  Trajectory trajectory;
  try {
    parse_trajectory_sidecar(text, "t.csv.json", scenario(), trajectory);
    ADD_FAILURE() << "accepted a bad sidecar: " << text.substr(0, 300);
  } catch (const InputError& error) {
    for (const std::string& f : fragments) EXPECT_NE(std::string(error.what()).find(f), std::string::npos) << f << " in " << error.what();
  }
}

void replace_first(std::string& text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  ASSERT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
}

TEST(SidecarRejection, AnotherScenariosSidecar) {
  expect_sidecar_rejected([](std::string& t) { replace_first(t, "\"paper-sec5-transitions\"", "\"paper-sec5-ltl\""); },
                          {"t.csv.json: scenario: the trajectory was written for scenario 'paper-sec5-ltl', not 'paper-sec5-transitions'"});
}
TEST(SidecarRejection, UnknownStatus) {
  expect_sidecar_rejected([](std::string& t) { replace_first(t, "\"reached\"", "\"exploded\""); },
                          {"rounds[0].status: must be reached, stuck, collision, timeout or done (got 'exploded')"});
}
TEST(SidecarRejection, NegativeStep) {
  expect_sidecar_rejected([](std::string& t) { replace_first(t, "\"dt\": 0.001", "\"dt\": -1"); },
                          {"t.csv.json: dt: must be > 0 and <= 0.1 s (got -1)"});
}
TEST(SidecarRejection, WrongTypeNamesTheField) {
  expect_sidecar_rejected([](std::string& t) { replace_first(t, "\"seed\": 7", "\"seed\": \"seven\""); },
                          {"t.csv.json: seed: expected a non-negative integer, got \"seven\""});
}
TEST(SidecarRejection, DeeplyNestedActionsAreCutNotDumped) {
  expect_sidecar_rejected(
      [](std::string& t) {
        replace_first(t, "\"actions\": {", "\"actions\": {\"zz\": " + std::string(200000, '[') + std::string(200000, ']') + ", ");
      },
      {"rounds[0].actions.zz: expected an object, got [[[[", "…"});
}
TEST(SidecarRejection, NumberOverflowIsNotValidJson) {
  expect_sidecar_rejected([](std::string& t) { replace_first(t, "\"dt\": 0.001", "\"dt\": 1e400"); },
                          {"t.csv.json: not valid JSON (number overflow"});
}

}  // namespace
}  // namespace ferry::scenario
