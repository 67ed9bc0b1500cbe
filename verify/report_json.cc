// JSON and text renderings of a verification report (docs/verification.md §5).
#include <nlohmann/json.hpp>

#include <Eigen/Geometry>
#include <cctype>
#include <cmath>
#include <sstream>

#include "common/errors.h"
#include "verify/verifier.h"

namespace ferry::verify {

using nlohmann::json;

namespace {

// Infinite minima (no pair in the class) become null.
json number_or_null(double value) { return std::isfinite(value) ? json(value) : json(nullptr); }

json vector_json(const Eigen::VectorXd& v) {
  json out = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back(v[i]);
  return out;
}

json rotation_json(const geometry::Mat3& R) {
  const Eigen::Quaterniond q(R);
  return json::array({q.w(), q.x(), q.y(), q.z()});
}

json body_json(const BodyPart& p) {
  json out = {{"kind", p.kind}, {"name", p.name}, {"link", p.link}, {"ellipsoid", p.ellipsoid}};
  if (!p.carried_by.empty()) out["carried_by"] = p.carried_by;
  if (!p.joint.empty()) out["joint"] = p.joint;
  if (p.kind == "agent")
    out["q"] = vector_json(p.q);
  else
    out["pose"] = {{"p", vector_json(p.X_WO.translation())}, {"q_wxyz", rotation_json(p.X_WO.linear())}};
  out["ellipsoid_W"] = {{"center", vector_json(p.ellipsoid_W.center())},
                        {"q_wxyz", rotation_json(p.ellipsoid_W.rotation())},
                        {"semi_axes", vector_json(p.ellipsoid_W.semi_axes())}};
  return out;
}

json clearance_json(const ClearanceSummary& c) {
  return {{"agent_agent", number_or_null(c.agent_agent)},
          {"agent_object", number_or_null(c.agent_object)},
          {"object_object", number_or_null(c.object_object)},
          {"region_boundary", number_or_null(c.region_boundary)},
          {"region_containment", number_or_null(c.region_containment)},
          {"workspace", number_or_null(c.workspace)},
          {"self_contact", number_or_null(c.self_contact)},
          {"joint_limit", number_or_null(c.joint_limit)}};
}

json entry_json(const Violation& v) {
  json entry = {{"clause", v.clause},       {"round", v.round},   {"t", v.t_worst},
                {"t_first", v.t_first},     {"t_last", v.t_last}, {"occurrences", v.occurrences},
                {"between_samples", v.between_samples}, {"detail", v.detail}};
  if (!v.quantity.empty()) {
    entry["quantity"] = v.quantity;
    entry["signed_distance"] = v.value;
    entry["threshold"] = v.threshold;
  }
  if (!v.region.empty()) entry["region"] = v.region;
  entry["bodies"] = json::array();
  for (const BodyPart& p : v.bodies) entry["bodies"].push_back(body_json(p));
  return entry;
}

}  // namespace

std::string report_json(const Report& report) {
  json out;
  out["format"] = "ferry-verify-1";
  out["verdict"] = verdict_name(report.verdict);
  out["mode"] = mode_name(report.mode);
  out["scenario"] = report.scenario;
  out["epsilon"] = report.epsilon;
  out["samples"] = report.samples;
  const Options& o = report.options;
  out["options"] = {{"clearance_slack", o.clearance_slack},
                    {"containment_tolerance", o.containment_tolerance},
                    {"lyapunov_absolute", o.lyapunov_absolute},
                    {"lyapunov_relative", o.lyapunov_relative},
                    {"joint_limit_tolerance", o.joint_limit_tolerance},
                    {"grasp_tolerance", o.grasp_tolerance},
                    {"closed_grasp_tolerance", o.closed_grasp_tolerance},
                    {"grasp_point_tolerance", o.grasp_point_tolerance},
                    {"max_joint_acceleration", o.max_joint_acceleration},
                    {"min_subinterval", o.min_subinterval},
                    {"max_bisection_depth", o.max_bisection_depth}};
  if (report.mode == Mode::kStrict) out["acceleration_bound_exceeded"] = report.acceleration_bound_exceeded;
  out["rounds"] = json::array();
  for (const RoundReport& r : report.rounds) {
    json round = {{"index", r.index},       {"actions", r.actions},   {"verdict", verdict_name(r.verdict)},
                  {"t_start", r.t_start},   {"t_end", r.t_end},       {"samples", r.samples},
                  {"violations", r.violations}, {"unproven", r.unproven}, {"lyapunov", r.lyapunov},
                  {"min_clearance", clearance_json(r.min_clearance)}};
    if (report.mode == Mode::kStrict)
      round["intervals"] = {{"proven_direct", r.intervals_direct},
                            {"proven_bisected", r.intervals_bisected},
                            {"not_proven", r.intervals_failed}};
    out["rounds"].push_back(round);
  }
  out["violations"] = json::array();
  for (const Violation& v : report.violations) out["violations"].push_back(entry_json(v));
  out["unproven"] = json::array();
  for (const Violation& v : report.unproven) out["unproven"].push_back(entry_json(v));
  out["bounds"] = report.bounds;
  // nlohmann prints the shortest decimal that reads back to the same double: poses round-trip exactly.
  return out.dump(2) + "\n";
}

std::string report_summary(const Report& report) {
  std::ostringstream out;
  std::string verdict = verdict_name(report.verdict);
  for (char& c : verdict) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  out << "verdict: " << verdict << " (" << mode_name(report.mode) << " mode, " << report.samples << " samples, "
      << report.violations.size() << " violation entries, " << report.unproven.size() << " unproven entries)\n";
  for (const std::string& bound : report.bounds) out << "  relies on: " << bound << "\n";
  auto show = [](double v) { return std::isfinite(v) ? full_precision(v) : std::string("-"); };
  for (const RoundReport& r : report.rounds) {
    out << "round " << r.index << " [" << verdict_name(r.verdict) << "] t = " << r.t_start << " .. " << r.t_end << " s: "
        << r.actions << "\n";
    out << "  min clearance (m): agent-agent " << show(r.min_clearance.agent_agent) << ", agent-object "
        << show(r.min_clearance.agent_object) << ", object-object " << show(r.min_clearance.object_object)
        << ", region boundary " << show(r.min_clearance.region_boundary) << ", region containment - eps "
        << show(r.min_clearance.region_containment) << ", workspace " << show(r.min_clearance.workspace)
        << ", self-contact " << show(r.min_clearance.self_contact) << ", joint limit " << show(r.min_clearance.joint_limit)
        << "\n";
    out << "  lyapunov: " << r.lyapunov << "\n";
    if (report.mode == Mode::kStrict)
      out << "  intervals: " << r.intervals_direct << " proven directly, " << r.intervals_bisected << " after bisection, "
          << r.intervals_failed << " not proven\n";
  }
  for (const auto* entries : {&report.violations, &report.unproven}) {
    const char* kind = entries == &report.violations ? "" : "unproven: ";
    const std::size_t shown = std::min<std::size_t>(entries->size(), 10);
    for (std::size_t k = 0; k < shown; ++k) {
      const Violation& v = (*entries)[k];
      out << "  " << kind << v.clause << " round " << v.round << " t = " << v.t_first << " .. " << v.t_last << " s";
      for (const BodyPart& p : v.bodies) out << " " << p.name << "/" << (p.joint.empty() ? p.link : p.joint) << "#" << p.ellipsoid;
      if (!v.region.empty()) out << " region " << v.region;
      if (!v.quantity.empty()) out << ": " << v.quantity << " " << full_precision(v.value);
      if (!v.detail.empty()) out << " (" << v.detail << ")";
      out << "\n";
    }
    if (entries->size() > shown) out << "  … " << entries->size() - shown << " more " << kind << "entries in the JSON report\n";
  }
  return out.str();
}

}  // namespace ferry::verify
