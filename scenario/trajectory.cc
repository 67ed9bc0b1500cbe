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
#include "scenario/plan_actions.h"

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
}  // namespace

void write_trajectory(const fs::path& path, const Scenario& s, const Trajectory& trajectory, bool with_sidecar) {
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
    rounds.push_back({{"index", record.index},
                      {"status", record.status},
                      {"detail", record.detail},
                      {"t_start", record.t_start},
                      {"t_end", record.t_end},
                      {"wall_time", record.wall_time},
                      {"saturated_steps", record.saturated_steps},
                      {"time_to_goal", arrivals},
                      {"escapes", escapes},
                      {"actions", json::parse(round_to_json_text(s, record.actions))}});
  }
  sidecar["rounds"] = rounds;
  write_file_atomically(fs::path(path.string() + ".json"), sidecar.dump(2) + "\n");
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
    if (!position.emplace(header[c], c).second) fail(1, "column '" + header[c] + "' appears twice");
  }
  for (const std::string& column : header) {
    if (std::find(expected.begin(), expected.end(), column) == expected.end())
      fail(1, "unknown column '" + column + "' (scenario " + s.name + " has columns t, round, <agent>/q<j>, <agent>/qd<j>, "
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
      if (end != value.c_str() + value.size()) fail(line_number, "column '" + column + "': not a number ('" + value + "')");
      if (!std::isfinite(parsed)) fail(line_number, "column '" + column + "': not finite ('" + value + "')");
      return parsed;
    };
    TrajectorySample sample;
    sample.t = number("t", false);
    const double round = number("round", false);
    if (round < 0 || round != std::floor(round) || round > 1e9)
      fail(line_number, "column 'round' must be a whole number >= 0 (got '" + cell("round") + "')");
    sample.round = static_cast<int>(round);
    if (!trajectory.samples.empty()) {
      const TrajectorySample& previous = trajectory.samples.back();
      if (sample.t < previous.t) fail(line_number, "time runs backwards (" + cell("t") + " after " + full_precision(previous.t) + ")");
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
      if (!held.empty() && object < 0) fail(line_number, "column '" + agent.name + "/grasp': unknown object '" + held + "'");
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
std::vector<Eigen::VectorXd> read_effort_limits(const json& node, const Scenario& s, const std::string& source) {
  if (!node.is_object()) throw InputError(source + ": effort_limits must be an object (agent name -> array)");
  std::vector<Eigen::VectorXd> limits;
  for (const Agent& agent : s.agents) {
    const std::string field = source + ": effort_limits." + agent.name;
    if (!node.contains(agent.name)) throw InputError(field + " is missing");
    const json& row = node.at(agent.name);
    const int n = agent.chain->num_positions();
    if (!row.is_array() || static_cast<int>(row.size()) != n)
      throw InputError(field + " must be an array of " + std::to_string(n) + " entries (got " + row.dump() + ")");
    Eigen::VectorXd bounds(n);
    for (int k = 0; k < n; ++k) {
      if (row[k].is_null()) {
        bounds[k] = std::numeric_limits<double>::infinity();
        continue;
      }
      if (!row[k].is_number() || !(row[k].get<double>() > 0))
        throw InputError(field + "[" + std::to_string(k) + "] must be a positive number or null (got " + row[k].dump() + ")");
      bounds[k] = row[k].get<double>();
    }
    limits.push_back(bounds);
  }
  if (node.size() != s.agents.size())
    throw InputError(source + ": effort_limits names " + std::to_string(node.size()) + " agents, the scenario has " +
                     std::to_string(s.agents.size()));
  return limits;
}
}  // namespace

Trajectory read_trajectory(const fs::path& path, const Scenario& s) {
  Trajectory trajectory = parse_trajectory_csv(read_input_file(path, "trajectory", kMaxTrajectoryBytes), path.string(), s);
  const fs::path sidecar_path(path.string() + ".json");
  std::error_code error;
  if (!fs::exists(sidecar_path, error)) return trajectory;
  const std::string source = sidecar_path.string();
  json sidecar;
  try {
    sidecar = json::parse(read_input_file(sidecar_path, "trajectory sidecar", kMaxTextInputBytes));
    if (sidecar.value("format", "") != kFormat) throw InputError(source + ": format must be '" + std::string(kFormat) + "'");
    trajectory.dt = sidecar.at("dt").get<double>();
    trajectory.seed = sidecar.at("seed").get<std::uint64_t>();
    if (sidecar.contains("effort_limits")) trajectory.effort_limits = read_effort_limits(sidecar["effort_limits"], s, source);
    DiscreteState state = s.initial_state();
    for (const json& record : sidecar.at("rounds")) {
      RoundRecord round;
      round.index = record.at("index").get<int>();
      round.status = record.at("status").get<std::string>();
      round.detail = record.value("detail", "");
      round.t_start = record.at("t_start").get<double>();
      round.t_end = record.at("t_end").get<double>();
      round.wall_time = record.value("wall_time", 0.0);
      round.saturated_steps = record.value("saturated_steps", 0L);
      round.time_to_goal.assign(s.agents.size(), std::numeric_limits<double>::quiet_NaN());
      if (record.contains("time_to_goal")) {
        for (const auto& [name, t] : record.at("time_to_goal").items()) {
          const int agent = s.agent_index(name);
          if (agent < 0 || !t.is_number() || !std::isfinite(t.get<double>()) || t.get<double>() < 0)
            throw InputError(source + ": rounds[" + std::to_string(round.index) + "].time_to_goal." + name +
                             ": must name an agent of the scenario and be a time >= 0 (got " + t.dump() + ")");
          round.time_to_goal[agent] = t.get<double>();
        }
      }
      for (const json& escape : record.value("escapes", json::array())) {
        EscapeRecord entry;
        entry.t = escape.at("t").get<double>();
        entry.what = escape.at("what").get<std::string>();
        for (const json& name : escape.at("agents")) {
          const int agent = s.agent_index(name.get<std::string>());
          if (agent < 0)
            throw InputError(source + ": rounds[" + std::to_string(round.index) + "].escapes: unknown agent " + name.dump());
          entry.agents.push_back(agent);
        }
        round.escapes.push_back(std::move(entry));
      }
      round.actions = round_from_json_text(s, record.at("actions").dump(), state, source + ": rounds[" + std::to_string(round.index) + "]");
      state = s.apply(state, round.actions);
      trajectory.rounds.push_back(std::move(round));
    }
  } catch (const json::exception& e) {
    throw InputError(source + ": " + e.what());
  }
  return trajectory;
}

}  // namespace ferry::scenario
