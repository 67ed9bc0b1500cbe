#include "campaign/results.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <limits>

#include "campaign/internal/generator.h"
#include "common/echoed.h"
#include "common/errors.h"

namespace ferry::campaign {
using nlohmann::json;

namespace {

json number(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  return value;
}

double read_number(const json& value) {
  if (value.is_number()) return value.get<double>();
  const std::string text = value.get<std::string>();
  if (text == "inf") return std::numeric_limits<double>::infinity();
  if (text == "-inf") return -std::numeric_limits<double>::infinity();
  if (text == "nan") return std::numeric_limits<double>::quiet_NaN();
  throw json::type_error::create(302, "not a number: " + text, nullptr);
}

// A CSV field: quoted when it holds a separator, a quote or a line break (RFC 4180).
std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

std::string csv_number(double value) {
  if (std::isnan(value)) return "";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  return full_precision(value);
}

}  // namespace

const char* status_name(InstanceStatus status) {
  switch (status) {
    case InstanceStatus::kPass: return "pass";
    case InstanceStatus::kFail: return "fail";
    case InstanceStatus::kUnsatisfiable: return "unsatisfiable";
    case InstanceStatus::kInvalid: return "invalid";
    case InstanceStatus::kError: return "error";
  }
  return "error";
}

InstanceStatus parse_status(const std::string& name, const std::string& where) {
  for (InstanceStatus status : {InstanceStatus::kPass, InstanceStatus::kFail, InstanceStatus::kUnsatisfiable, InstanceStatus::kInvalid,
                                InstanceStatus::kError})
    if (name == status_name(status)) return status;
  throw InputError(where + ": not a campaign result record (status '" + echoed(name) +
                   "' is none of pass, fail, unsatisfiable, invalid, error)");
}

std::string result_line(const InstanceResult& r) {
  const json line = {{"id", r.id},
                     {"index", r.index},
                     {"seed", r.seed},
                     {"values", r.values},
                     {"agents", r.agents},
                     {"objects", r.objects},
                     {"regions", r.regions},
                     {"status", status_name(r.status)},
                     {"failure", r.failure},
                     {"plan_status", r.plan_status},
                     {"plan_cost", number(r.plan_cost)},
                     {"ts_states", r.ts_states},
                     {"ts_transitions", r.ts_transitions},
                     {"rounds", {r.rounds_planned, r.rounds_run, r.rounds_reached, r.rounds_stuck, r.rounds_timeout}},
                     {"verdict", r.verdict},
                     {"violated_clauses", r.violated_clauses},
                     {"clearance",
                      {number(r.clearance.agent_agent), number(r.clearance.agent_object), number(r.clearance.object_object),
                       number(r.clearance.region_boundary)}},
                     {"simulated_time", r.simulated_time},
                     {"wall", {r.wall.plan, r.wall.simulate, r.wall.verify, r.wall.figures, r.wall.total}},
                     {"stderr_tail", r.stderr_tail}};
  // Invalid UTF-8 in a message (an echoed file name) is replaced, never a reason to lose the record.
  return line.dump(-1, ' ', false, json::error_handler_t::replace);
}

InstanceResult parse_result_line(const std::string& line, const std::string& where) {
  try {
    const json j = json::parse(line);
    InstanceResult r;
    r.id = j.at("id").get<std::string>();
    r.index = j.at("index").get<int>();
    r.seed = j.at("seed").get<std::uint64_t>();
    r.values = j.at("values").get<std::vector<std::string>>();
    r.agents = j.at("agents").get<int>();
    r.objects = j.at("objects").get<int>();
    r.regions = j.at("regions").get<int>();
    r.status = parse_status(j.at("status").get<std::string>(), where);
    r.failure = j.at("failure").get<std::string>();
    r.plan_status = j.at("plan_status").get<std::string>();
    r.plan_cost = read_number(j.at("plan_cost"));
    r.ts_states = j.at("ts_states").get<std::uint64_t>();
    r.ts_transitions = j.at("ts_transitions").get<std::uint64_t>();
    const json& rounds = j.at("rounds");
    r.rounds_planned = rounds.at(0).get<int>();
    r.rounds_run = rounds.at(1).get<int>();
    r.rounds_reached = rounds.at(2).get<int>();
    r.rounds_stuck = rounds.at(3).get<int>();
    r.rounds_timeout = rounds.at(4).get<int>();
    r.verdict = j.at("verdict").get<std::string>();
    r.violated_clauses = j.at("violated_clauses").get<std::vector<std::string>>();
    const json& c = j.at("clearance");
    r.clearance = {read_number(c.at(0)), read_number(c.at(1)), read_number(c.at(2)), read_number(c.at(3))};
    r.simulated_time = j.at("simulated_time").get<double>();
    const json& w = j.at("wall");
    r.wall = {w.at(0).get<double>(), w.at(1).get<double>(), w.at(2).get<double>(), w.at(3).get<double>(), w.at(4).get<double>()};
    r.stderr_tail = j.at("stderr_tail").get<std::string>();
    return r;
  } catch (const json::exception& error) {
    throw InputError(where + ": not a campaign result record (" + error.what() + ")");
  }
}

std::string results_csv(const Spec& spec, const std::vector<InstanceResult>& results) {
  std::string csv = "instance";
  for (const Sweep& s : spec.sweeps) csv += "," + csv_field(s.path);
  csv += ",seed,agents,objects,regions,status,plan_status,plan_cost,ts_states,ts_transitions,rounds_planned,rounds_run,"
         "rounds_reached,rounds_stuck,rounds_timeout,verdict,violated_clauses,clearance_agent_agent,clearance_agent_object,"
         "clearance_object_object,clearance_region_boundary,simulated_time,failure,wall_plan,wall_simulate,wall_verify,"
         "wall_figures,wall_total\n";
  for (const InstanceResult& r : results) {
    csv += r.id;
    for (const std::string& v : r.values) csv += "," + csv_field(v);
    std::string clauses;
    for (const std::string& c : r.violated_clauses) clauses += (clauses.empty() ? "" : ";") + c;
    csv += "," + std::to_string(r.seed) + "," + std::to_string(r.agents) + "," + std::to_string(r.objects) + "," +
           std::to_string(r.regions) + "," + status_name(r.status) + "," + csv_field(r.plan_status) + "," + csv_number(r.plan_cost) + "," +
           std::to_string(r.ts_states) + "," + std::to_string(r.ts_transitions) + "," + std::to_string(r.rounds_planned) + "," +
           std::to_string(r.rounds_run) + "," + std::to_string(r.rounds_reached) + "," + std::to_string(r.rounds_stuck) + "," +
           std::to_string(r.rounds_timeout) + "," + csv_field(r.verdict) + "," + csv_field(clauses) + "," +
           csv_number(r.clearance.agent_agent) + "," + csv_number(r.clearance.agent_object) + "," + csv_number(r.clearance.object_object) +
           "," + csv_number(r.clearance.region_boundary) + "," + csv_number(r.simulated_time) + "," + csv_field(r.failure) + "," +
           csv_number(r.wall.plan) + "," + csv_number(r.wall.simulate) + "," + csv_number(r.wall.verify) + "," +
           csv_number(r.wall.figures) + "," + csv_number(r.wall.total) + "\n";
  }
  return csv;
}

}  // namespace ferry::campaign
