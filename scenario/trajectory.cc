#include "scenario/trajectory.h"

#include <nlohmann/json.hpp>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "common/atomic_file.h"
#include "common/read_file.h"
#include "common/errors.h"
#include "common/json_fields.h"
#include "scenario/internal/round_json.h"

namespace ferry::scenario {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr const char* kFormat = "ferry-trajectory-1";

void append_number(std::string& out, double value) {
  if (std::isnan(value)) return;  // empty cell: not applicable
  char buffer[32];
  const int length = std::snprintf(buffer, sizeof buffer, "%.17g", value);
  out.append(buffer, static_cast<std::size_t>(length));
}

// Splits one CSV line; Ferry's cells never contain commas or quotes (names are restricted).
std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    cells.push_back(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return cells;
}

}  // namespace

std::vector<std::string> trajectory_columns(const Scenario& s) {
  std::vector<std::string> columns = {"t", "round"};
  for (const Agent& agent : s.agents) {
    for (int j = 0; j < agent.chain->num_positions(); ++j) columns.push_back(agent.name + "/q" + std::to_string(j));
    for (int j = 0; j < agent.chain->num_positions(); ++j) columns.push_back(agent.name + "/qd" + std::to_string(j));
    columns.push_back(agent.name + "/grasp");
  }
  for (const Object& object : s.objects)
    for (const char* c : {"px", "py", "pz", "qw", "qx", "qy", "qz"}) columns.push_back(object.name + "/" + c);
  columns.push_back("phi");
  columns.push_back("V");
  return columns;
}

namespace {
std::string csv_text(const Scenario& s, const Trajectory& trajectory) {
  std::string out;
  const std::vector<std::string> columns = trajectory_columns(s);
  for (std::size_t c = 0; c < columns.size(); ++c) out += (c ? "," : "") + columns[c];
  out += "\n";
  for (const TrajectorySample& sample : trajectory.samples) {
    FERRY_CHECK(sample.q.size() == s.agents.size() && sample.object_pose.size() == s.objects.size());
    append_number(out, sample.t);
    out += "," + std::to_string(sample.round);
    for (std::size_t i = 0; i < s.agents.size(); ++i) {
      for (Eigen::Index j = 0; j < sample.q[i].size(); ++j) out += ",", append_number(out, sample.q[i][j]);
      for (Eigen::Index j = 0; j < sample.qd[i].size(); ++j) out += ",", append_number(out, sample.qd[i][j]);
      out += ",";
      if (sample.grasp[i] >= 0) out += s.objects[sample.grasp[i]].name;
    }
    for (const geometry::Pose& X_WO : sample.object_pose) {
      const Eigen::Quaterniond quat(X_WO.linear());
      for (double v : {X_WO.translation().x(), X_WO.translation().y(), X_WO.translation().z(), quat.w(), quat.x(), quat.y(), quat.z()})
        out += ",", append_number(out, v);
    }
    out += ",", append_number(out, sample.phi);
    out += ",", append_number(out, sample.V);
    out += "\n";
  }
  return out;
}

fs::path sidecar_path(const fs::path& path) { return fs::path(path.string() + ".json"); }
}  // namespace

void require_trajectory_outputs(const fs::path& path) {
  require_output_path(path);
  require_output_path(sidecar_path(path));
}

void write_trajectory(const fs::path& path, const Scenario& s, const Trajectory& trajectory, bool with_sidecar) {
  if (with_sidecar) require_output_path(sidecar_path(path));  // refused sidecar: no CSV written either
  write_file_atomically(path, csv_text(s, trajectory));
  if (!with_sidecar) return;
  json sidecar;
  sidecar["format"] = kFormat;
  sidecar["scenario"] = s.name;
  sidecar["scenario_file"] = s.source.string();
  sidecar["seed"] = trajectory.seed;
  sidecar["dt"] = trajectory.dt;
  sidecar["sample_period"] = s.simulation.sample_period;
  if (!trajectory.effort_limits.empty()) {
    FERRY_CHECK(trajectory.effort_limits.size() == s.agents.size());
    json limits = json::object();  // agent name → one bound per coordinate, null where unbounded
    for (std::size_t i = 0; i < s.agents.size(); ++i) {
      json row = json::array();
      for (const double limit : trajectory.effort_limits[i]) row.push_back(std::isfinite(limit) ? json(limit) : json());
      limits[s.agents[i].name] = row;
    }
    sidecar["effort_limits"] = limits;
  }
  if (trajectory.closing_force_limit > 0 && std::isfinite(trajectory.closing_force_limit) &&
      std::isfinite(trajectory.closing_pivot_reach))
    sidecar["closing"] = {{"force_limit", trajectory.closing_force_limit}, {"pivot_reach", trajectory.closing_pivot_reach}};
  json rounds = json::array();
  for (const RoundRecord& record : trajectory.rounds) {
    json arrivals = json::object();  // only the agents that arrived
    for (std::size_t i = 0; i < record.time_to_goal.size(); ++i) {
      if (std::isfinite(record.time_to_goal[i])) arrivals[s.agents.at(i).name] = record.time_to_goal[i];
    }
    json escapes = json::array();
    for (const EscapeRecord& escape : record.escapes) {
      json agents = json::array();
      for (const int agent : escape.agents) agents.push_back(s.agents.at(agent).name);
      escapes.push_back({{"t", escape.t}, {"agents", agents}, {"what", escape.what}});
    }
    json sub_rounds = json::array();
    for (const SubRoundRecord& split : record.sub_rounds) {
      json agents = json::array();
      for (const int agent : split.agents) agents.push_back(s.agents.at(agent).name);
      sub_rounds.push_back({{"t", split.t}, {"agents", agents}, {"why", split.why}});
    }
    rounds.push_back({{"index", record.index},
                      {"status", status_name(record.status)},
                      {"detail", record.detail},
                      {"t_start", record.t_start},
                      {"t_end", record.t_end},
                      {"wall_time", record.wall_time},
                      {"saturated_steps", record.saturated_steps},
                      {"time_to_goal", arrivals},
                      {"escapes", escapes},
                      {"sub_rounds", sub_rounds},
                      {"actions", internal::round_json(s, record.actions)}});
  }
  sidecar["rounds"] = rounds;
  write_file_atomically(sidecar_path(path), sidecar.dump(2) + "\n");
}

Trajectory parse_trajectory_csv(const std::string& text, const std::string& source, const Scenario& s) {
  auto fail = [&](int line, const std::string& message) {
    throw InputError(source + ":" + std::to_string(line) + ": " + message);
  };
  std::istringstream stream(text);
  std::string line;
  int line_number = 0;
  if (!std::getline(stream, line)) throw InputError(source + ": empty file (expected a header row)");
  ++line_number;
  if (!line.empty() && line.back() == '\r') line.pop_back();
  const std::vector<std::string> header = split(line);
  const std::vector<std::string> expected = trajectory_columns(s);
  std::map<std::string, std::size_t> position;
  for (std::size_t c = 0; c < header.size(); ++c) {
    if (!position.emplace(header[c], c).second) fail(1, "column '" + echoed(header[c]) + "' appears twice");
  }
  for (const std::string& column : header) {
    if (std::find(expected.begin(), expected.end(), column) == expected.end())
      fail(1, "unknown column '" + echoed(column) + "' (scenario " + s.name + " has columns t, round, <agent>/q<j>, <agent>/qd<j>, "
              "<agent>/grasp, <object>/px..qz, phi, V; see docs/formats.md)");
  }
  for (const std::string& column : expected) {
    if (!position.count(column)) fail(1, "missing column '" + column + "' required by scenario " + s.name);
  }

  Trajectory trajectory;
  while (std::getline(stream, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    const std::vector<std::string> cells = split(line);
    if (cells.size() != header.size())
      fail(line_number, "row has " + std::to_string(cells.size()) + " cells, the header " + std::to_string(header.size()));
    auto cell = [&](const std::string& column) -> const std::string& { return cells[position.at(column)]; };
    auto number = [&](const std::string& column, bool may_be_empty) {
      const std::string& value = cell(column);
      if (value.empty()) {
        if (may_be_empty) return std::numeric_limits<double>::quiet_NaN();
        fail(line_number, "column '" + column + "' is empty");
      }
      char* end = nullptr;
      const double parsed = std::strtod(value.c_str(), &end);
      if (end != value.c_str() + value.size()) fail(line_number, "column '" + column + "': not a number ('" + echoed(value) + "')");
      if (!std::isfinite(parsed)) fail(line_number, "column '" + column + "': not finite ('" + echoed(value) + "')");
      return parsed;
    };
    TrajectorySample sample;
    sample.t = number("t", false);
    const double round = number("round", false);
    if (round < 0 || round != std::floor(round) || round > 1e9)
      fail(line_number, "column 'round' must be a whole number >= 0 (got '" + echoed(cell("round")) + "')");
    sample.round = static_cast<int>(round);
    if (!trajectory.samples.empty()) {
      const TrajectorySample& previous = trajectory.samples.back();
      if (sample.t < previous.t) fail(line_number, "time runs backwards (" + echoed(cell("t")) + " after " + full_precision(previous.t) + ")");
      if (sample.round < previous.round) fail(line_number, "round index decreases");
    }
    for (const Agent& agent : s.agents) {
      const int n = agent.chain->num_positions();
      Eigen::VectorXd q(n), qd(n);
      for (int j = 0; j < n; ++j) q[j] = number(agent.name + "/q" + std::to_string(j), false);
      for (int j = 0; j < n; ++j) qd[j] = number(agent.name + "/qd" + std::to_string(j), false);
      sample.q.push_back(q);
      sample.qd.push_back(qd);
      const std::string& held = cell(agent.name + "/grasp");
      const int object = held.empty() ? -1 : s.object_index(held);
      if (!held.empty() && object < 0) fail(line_number, "column '" + agent.name + "/grasp': unknown object '" + echoed(held) + "'");
      sample.grasp.push_back(object);
    }
    for (const Object& object : s.objects) {
      auto v = [&](const char* c) { return number(object.name + "/" + c, false); };
      Eigen::Quaterniond quat(v("qw"), v("qx"), v("qy"), v("qz"));
      const double norm = quat.norm();
      // 1e-6 tolerates quaternions printed with 7 digits by other tools.
      if (std::abs(norm - 1) > 1e-6)
        fail(line_number, "object " + object.name + ": orientation quaternion is not unit (norm " + full_precision(norm) + ")");
      geometry::Pose X_WO = geometry::Pose::Identity();
      X_WO.linear() = quat.normalized().toRotationMatrix();
      X_WO.translation() = geometry::Vec3(v("px"), v("py"), v("pz"));
      sample.object_pose.push_back(X_WO);
    }
    sample.phi = number("phi", true);
    sample.V = number("V", true);
    trajectory.samples.push_back(std::move(sample));
  }
  if (trajectory.samples.empty()) throw InputError(source + ": no samples after the header row");
  return trajectory;
}

namespace {
// The sidecar's effort_limits: one array per agent of the scenario, one entry per coordinate, each a
// positive number or null (no bound).
std::vector<Eigen::VectorXd> read_effort_limits(const JsonFields<json>& in, const json& node, const Scenario& s) {
  in.object(node, "effort_limits");
  std::vector<Eigen::VectorXd> limits;
  for (const Agent& agent : s.agents) {
    const std::string field = "effort_limits." + agent.name;
    const json& row = in.array(in.member(node, agent.name, "effort_limits"), field);
    const int n = agent.chain->num_positions();
    if (static_cast<int>(row.size()) != n) in.fail(field, "must have " + std::to_string(n) + " entries, one per coordinate (got " + std::to_string(row.size()) + ")");
    Eigen::VectorXd bounds(n);
    for (int k = 0; k < n; ++k) {
      const std::string entry = field + "[" + std::to_string(k) + "]";
      bounds[k] = row[k].is_null() ? std::numeric_limits<double>::infinity() : in.number(row[k], entry);
      if (!(bounds[k] > 0)) in.fail(entry, "must be a positive number or null (got " + full_precision(bounds[k]) + ")");
    }
    limits.push_back(bounds);
  }
  if (node.size() != s.agents.size())
    in.fail("effort_limits", "names " + std::to_string(node.size()) + " agents, the scenario has " + std::to_string(s.agents.size()));
  return limits;
}
}  // namespace

// The scenario named must be `s`, so that a sidecar copied from another run is not taken for this one.
void parse_trajectory_sidecar(const std::string& text, const std::string& source, const Scenario& s, Trajectory& trajectory) {
  const JsonFields<json> in(source);
  const json sidecar = in.parse(text);
  in.require_known_keys(sidecar, "(top level)", {"format", "scenario", "scenario_file", "seed", "dt", "sample_period", "effort_limits", "closing", "rounds"});
  const std::string format = in.string(in.member(sidecar, "format", "(top level)"), "format");
  if (format != kFormat) in.fail("format", "expected '" + std::string(kFormat) + "', got '" + echoed(format) + "'");
  const std::string name = in.string(in.member(sidecar, "scenario", "(top level)"), "scenario");
  if (name != s.name)
    in.fail("scenario", "the trajectory was written for scenario '" + echoed(name) + "', not '" + s.name + "' (" +
                            s.source.string() + ")");
  if (sidecar.contains("scenario_file")) in.string(sidecar["scenario_file"], "scenario_file");
  trajectory.seed = in.count(in.member(sidecar, "seed", "(top level)"), "seed");
  trajectory.dt = in.number(in.member(sidecar, "dt", "(top level)"), "dt");
  // The bounds of the scenario's simulation.dt (docs/scenario.md).
  if (!(trajectory.dt > 0 && trajectory.dt <= 0.1)) in.fail("dt", "must be > 0 and <= 0.1 s (got " + full_precision(trajectory.dt) + ")");
  if (sidecar.contains("sample_period")) {
    const double period = in.number(sidecar["sample_period"], "sample_period");
    if (!(period > 0)) in.fail("sample_period", "must be > 0 s (got " + full_precision(period) + ")");
  }
  if (sidecar.contains("effort_limits")) trajectory.effort_limits = read_effort_limits(in, sidecar["effort_limits"], s);
  if (sidecar.contains("closing")) {
    const json& closing = sidecar["closing"];
    in.object(closing, "closing");
    in.require_known_keys(closing, "closing", {"force_limit", "pivot_reach"});
    trajectory.closing_force_limit = in.number(in.member(closing, "force_limit", "closing"), "closing.force_limit");
    trajectory.closing_pivot_reach = in.number(in.member(closing, "pivot_reach", "closing"), "closing.pivot_reach");
    if (!(trajectory.closing_force_limit > 0))
      in.fail("closing.force_limit", "must be > 0 (got " + full_precision(trajectory.closing_force_limit) + ")");
    if (!(trajectory.closing_pivot_reach >= 0))
      in.fail("closing.pivot_reach", "must be >= 0 m (got " + full_precision(trajectory.closing_pivot_reach) + ")");
  }
  const json& rounds = in.array(in.member(sidecar, "rounds", "(top level)"), "rounds");
  // The `agents` list of an escape or a sub-round entry: names of the scenario's agents.
  const auto agent_list = [&](const json& entry_node, const std::string& entry) {
    std::vector<int> agents;
    for (const json& agent_name : in.array(in.member(entry_node, "agents", entry), entry + ".agents")) {
      const std::string listed = in.string(agent_name, entry + ".agents");
      const int agent = s.agent_index(listed);
      if (agent < 0) in.fail(entry + ".agents", "names no agent of the scenario (got '" + echoed(listed) + "')");
      agents.push_back(agent);
    }
    return agents;
  };
  DiscreteState state = s.initial_state();
  for (std::size_t r = 0; r < rounds.size(); ++r) {
    const std::string field = "rounds[" + std::to_string(r) + "]";
    const json& record = rounds[r];
    in.require_known_keys(record, field, {"index", "status", "detail", "t_start", "t_end", "wall_time", "saturated_steps", "time_to_goal", "escapes", "sub_rounds", "actions"});
    RoundRecord round;
    round.index = in.small_count(in.member(record, "index", field), field + ".index");
    if (!trajectory.rounds.empty() && round.index <= trajectory.rounds.back().index)
      in.fail(field + ".index", "must grow from round to round (got " + std::to_string(round.index) + " after " +
                                    std::to_string(trajectory.rounds.back().index) + ")");
    const std::string status = in.string(in.member(record, "status", field), field + ".status");
    const std::optional<RoundStatus> known = round_status_from_name(status);
    if (!known) in.fail(field + ".status", "must be reached, stuck, collision, timeout or done (got '" + echoed(status) + "')");
    round.status = *known;
    if (record.contains("detail")) round.detail = in.string(record["detail"], field + ".detail");
    round.t_start = in.number(in.member(record, "t_start", field), field + ".t_start");
    round.t_end = in.number(in.member(record, "t_end", field), field + ".t_end");
    if (!(round.t_end >= round.t_start))
      in.fail(field + ".t_end", "must be >= t_start " + full_precision(round.t_start) + " (got " + full_precision(round.t_end) + ")");
    if (record.contains("wall_time")) round.wall_time = in.number(record["wall_time"], field + ".wall_time");
    if (record.contains("saturated_steps")) round.saturated_steps = static_cast<long>(in.count(record["saturated_steps"], field + ".saturated_steps"));
    round.time_to_goal.assign(s.agents.size(), std::numeric_limits<double>::quiet_NaN());
    if (record.contains("time_to_goal")) {
      const json& times = in.object(record["time_to_goal"], field + ".time_to_goal");
      for (auto it = times.begin(); it != times.end(); ++it) {
        const std::string entry = field + ".time_to_goal." + it.key();
        const int agent = s.agent_index(it.key());
        if (agent < 0) in.fail(entry, "names no agent of the scenario");
        const double t = in.number(it.value(), entry);
        if (!(t >= 0)) in.fail(entry, "must be a time >= 0 (got " + full_precision(t) + ")");
        round.time_to_goal[agent] = t;
      }
    }
    if (record.contains("escapes")) {
      const json& escapes = in.array(record["escapes"], field + ".escapes");
      for (std::size_t k = 0; k < escapes.size(); ++k) {
        const std::string entry = field + ".escapes[" + std::to_string(k) + "]";
        EscapeRecord escape;
        escape.t = in.number(in.member(escapes[k], "t", entry), entry + ".t");
        escape.what = in.string(in.member(escapes[k], "what", entry), entry + ".what");
        escape.agents = agent_list(escapes[k], entry);
        round.escapes.push_back(std::move(escape));
      }
    }
    if (record.contains("sub_rounds")) {  // absent in sidecars written before round splitting
      const json& splits = in.array(record["sub_rounds"], field + ".sub_rounds");
      for (std::size_t k = 0; k < splits.size(); ++k) {
        const std::string entry = field + ".sub_rounds[" + std::to_string(k) + "]";
        SubRoundRecord split;
        split.t = in.number(in.member(splits[k], "t", entry), entry + ".t");
        if (!(split.t >= round.t_start && split.t <= round.t_end))
          in.fail(entry + ".t", "must lie within the round's [t_start, t_end] (got " + full_precision(split.t) + ")");
        split.why = in.string(in.member(splits[k], "why", entry), entry + ".why");
        split.agents = agent_list(splits[k], entry);
        round.sub_rounds.push_back(std::move(split));
      }
    }
    round.actions = internal::read_round_json(in, in.member(record, "actions", field), field + ".actions", s, state);
    state = s.apply(state, round.actions);
    trajectory.rounds.push_back(std::move(round));
  }
}

Trajectory read_trajectory(const fs::path& path, const Scenario& s) {
  Trajectory trajectory = parse_trajectory_csv(read_input_file(path, "trajectory", kMaxTrajectoryBytes), path.string(), s);
  const fs::path sidecar = sidecar_path(path);
  std::error_code error;
  if (fs::exists(sidecar, error))
    parse_trajectory_sidecar(read_input_file(sidecar, "trajectory sidecar", kMaxTextInputBytes), sidecar.string(), s, trajectory);
  return trajectory;
}

}  // namespace ferry::scenario
