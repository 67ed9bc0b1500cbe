#include "verify/verifier.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <map>
#include <memory>
#include <tuple>

#include "common/errors.h"
#include "verify/internal/body_model.h"
#include "verify/internal/acceleration_bound.h"
#include "verify/internal/checks.h"
#include "verify/internal/interval_prover.h"
#include "verify/internal/urdf_model.h"

namespace ferry::verify {

using geometry::Ellipsoid;
using geometry::Pose;
using internal::Item;
using internal::ItemKind;
using scenario::ActionType;
using scenario::Scenario;
using scenario::Trajectory;
using scenario::TrajectorySample;

const char* mode_name(Mode mode) { return mode == Mode::kStrict ? "strict" : "sample"; }

const char* verdict_name(Verdict verdict) {
  switch (verdict) {
    case Verdict::kPass: return "pass";
    case Verdict::kFail: return "fail";
    case Verdict::kUnproven: return "unproven";
  }
  return "";
}

namespace {

// "a1: transport o1 pi1->pi2" (ferry::describe_action after the agent's name).
std::string action_text(const Scenario& s, const scenario::Action& action) {
  return s.agents[action.agent].name + ": " + describe_action(s.names(), action);
}

std::string round_text(const Scenario& s, const scenario::Round& round) {
  std::string text;
  for (const scenario::Action& action : round) text += (text.empty() ? "" : "; ") + action_text(s, action);
  return text;
}

// The checks of docs/verification.md that the CSV reader cannot make without the scenario's meaning.
// Messages are built only on failure: formatting them per sample would dominate the run time.
void validate_input(const Scenario& s, const Trajectory& trajectory) {
  const std::vector<TrajectorySample>& samples = trajectory.samples;
  require_input(!samples.empty(), "trajectory: no samples");
  if (!trajectory.effort_limits.empty()) {
    require_input(trajectory.effort_limits.size() == s.agents.size(), "trajectory sidecar: effort_limits has " +
                                                                          std::to_string(trajectory.effort_limits.size()) +
                                                                          " agents, the scenario " + std::to_string(s.agents.size()));
    for (std::size_t i = 0; i < s.agents.size(); ++i)
      require_input(trajectory.effort_limits[i].size() == s.agents[i].chain->num_positions() &&
                        !(trajectory.effort_limits[i].array() < 0).any(),
                    "trajectory sidecar: effort_limits." + s.agents[i].name + " must have one bound >= 0 per coordinate");
  }
  const int num_objects = static_cast<int>(s.objects.size());
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const TrajectorySample& sample = samples[k];
    auto fail = [&](const std::string& problem) {
      throw InputError("trajectory: sample " + std::to_string(k) + " (t = " + full_precision(sample.t) + "): " + problem);
    };
    if (!std::isfinite(sample.t)) fail("time is not finite");
    if (sample.q.size() != s.agents.size() || sample.qd.size() != s.agents.size() || sample.grasp.size() != s.agents.size())
      fail("has " + std::to_string(sample.q.size()) + " agents, the scenario " + std::to_string(s.agents.size()));
    if (static_cast<int>(sample.object_pose.size()) != num_objects)
      fail("has " + std::to_string(sample.object_pose.size()) + " objects, the scenario " + std::to_string(num_objects));
    for (std::size_t i = 0; i < s.agents.size(); ++i) {
      const int n = s.agents[i].chain->num_positions();
      if (sample.q[i].size() != n || sample.qd[i].size() != n)
        fail("agent " + s.agents[i].name + " has " + std::to_string(sample.q[i].size()) + " coordinates, its model " +
             std::to_string(n));
      if (!sample.q[i].allFinite() || !sample.qd[i].allFinite()) fail("agent " + s.agents[i].name + " has a non-finite q or qd");
      if (sample.grasp[i] < -1 || sample.grasp[i] >= num_objects)
        fail("agent " + s.agents[i].name + " grasps object index " + std::to_string(sample.grasp[i]));
    }
    for (int j = 0; j < num_objects; ++j)
      if (!sample.object_pose[j].matrix().allFinite()) fail("object " + s.objects[j].name + " pose is not finite");
    if (k == 0) {
      if (sample.round != 0) fail("the first sample must belong to round 0 (got " + std::to_string(sample.round) + ")");
    } else {
      const TrajectorySample& previous = samples[k - 1];
      if (!(sample.t >= previous.t)) fail("time runs backwards (previous t = " + full_precision(previous.t) + ")");
      if (sample.round != previous.round && sample.round != previous.round + 1)
        fail("round index jumps from " + std::to_string(previous.round) + " to " + std::to_string(sample.round));
    }
  }
}

class Checker {
 public:
  Checker(const Scenario& s, const Trajectory& trajectory, const std::vector<scenario::Round>& expected, const Options& options)
      : s_(s),
        samples_(trajectory.samples),
        trajectory_(trajectory),
        expected_(expected),
        options_(options),
        epsilon_(s.simulation.epsilon),
        model_(s),
        evaluator_(s, model_),
        prover_(s, model_, evaluator_, options.min_subinterval, options.max_bisection_depth),
        tolerances_{options.clearance_slack, options.containment_tolerance},
        potential_scale_(s.control.k * s.workspace.radius) {}

  Report run(const SampleProgress& progress);

 private:
  struct Key {
    std::string clause;
    int a, b, region;
    bool between;
    std::string detail;
    bool unproven = false;  ///< an entry of Report::unproven rather than a violation
    bool operator<(const Key& o) const {
      return std::tie(clause, a, b, region, between, detail, unproven) <
             std::tie(o.clause, o.a, o.b, o.region, o.between, o.detail, o.unproven);
    }
  };
  struct Open {
    std::size_t violation;
    long last_step;
  };
  using PartsFn = std::function<std::vector<BodyPart>()>;

  // t_begin: where the entry starts when it is earlier than t (an interval [t_k, t_k+1] inferred
  // from two samples); NaN means t.
  void record(const Key& key, long step, int round, double t, double value, double threshold, const std::string& quantity,
              const PartsFn& parts, const std::string& detail, double t_begin = std::numeric_limits<double>::quiet_NaN());
  void record_discrete(long step, int round, double t, const std::string& detail) {
    record({"discrete", -1, -1, -1, false, detail}, step, round, t, 0, 0, "", nullptr, detail);
  }
  void record_item(const Item& item, long step, int round, double t, double value, bool between, const PartsFn& parts,
                   const std::string& detail, bool unproven = false);
  BodyPart part(int element, const Eigen::VectorXd* q, const Pose* X_WO, const internal::PosedEllipsoid& E) const;
  PartsFn sample_parts(const Item& item, const TrajectorySample& sample, const std::vector<internal::PosedEllipsoid>& E) const;
  std::string quantity_of(const Item& item) const;

  void prepare_rounds();
  void pose_sample(std::size_t k);
  void update_owner(std::size_t k);
  void check_grasp_columns(std::size_t k, const internal::RoundRules& rules);
  void evaluate_items(std::size_t k, RoundReport& round_report);
  void check_interval(std::size_t k, RoundReport& round_report);
  const Eigen::VectorXd& acceleration_bound(int agent, std::size_t k);
  Eigen::VectorXd effort_limits(int agent) const;
  // In a cooperative group at `sample`: the number of further holders when `agent` is the first holder
  // (in agent order, the one whose multibody carries the object), −1 for a further holder, 0 otherwise.
  int closing_role(const TrajectorySample& sample, int agent) const;
  // The closing constraints' wrenches on agent i in that role (none for 0).
  std::vector<internal::BoundedWrench> closing_wrenches(int agent, int closing) const;
  void report_untrusted(std::size_t k, const internal::IntervalProver::Untrusted& untrusted);
  void state_bounds();
  void check_continuity(const Item& item, std::size_t k, bool meets_boundary);
  void check_joint_limits(std::size_t k, RoundReport& round_report);
  void check_grasp_rigidity(std::size_t k);
  void check_grasp_points(std::size_t k);
  // The holder (its `link`, "" for none) and its object at `sample`, for grasp-rigidity and grasp-point entries.
  PartsFn holder_parts(int agent, int object, const TrajectorySample& sample, const std::string& link) const;
  bool holds_cooperative(const TrajectorySample& sample, int agent) const;
  void check_repeated_time(std::size_t k);
  void check_lyapunov(std::size_t k, const internal::RoundRules& rules, RoundReport& round_report);
  double kinetic_energy(const TrajectorySample& sample, const internal::RoundRules& rules) const;
  void check_joint_limits_between(std::size_t k);
  void record_joint_limit(int agent, int coordinate, std::size_t k, double t, double margin, bool between, bool unproven,
                          const Eigen::VectorXd& q, const std::string& detail);
  void check_boundary(std::size_t k, const internal::RoundRules& rules, bool at_start);
  void check_exact(const std::vector<Item>& items, std::size_t k);
  double body_margin(int first, int last, int region) const;

  const Scenario& s_;
  const std::vector<TrajectorySample>& samples_;
  const Trajectory& trajectory_;
  const std::vector<scenario::Round>& expected_;
  const Options& options_;
  double epsilon_;
  internal::BodyModel model_;
  internal::ItemEvaluator evaluator_;
  internal::IntervalProver prover_;
  internal::ItemTolerances tolerances_;

  Report report_;
  std::map<Key, Open> open_;
  std::vector<internal::RoundRules> rules_;
  std::vector<internal::PosedEllipsoid> E_, E_prev_;
  std::vector<int> owner_;
  std::vector<std::vector<int>> holders_;  // per object: the agents holding it at this sample, in agent order
  std::vector<Item> items_;
  bool items_stale_ = true;
  // Per item: best known value at the current and previous sample, and whether it is exact.
  std::vector<double> value_, value_prev_;
  // Temporal coherence of the bounds: each element's centre path length so far (m), and per item the
  // last bounding-sphere bound with the path lengths of its elements when it was computed.
  std::vector<double> path_length_;
  std::vector<double> reference_bound_;
  std::vector<std::array<double, 2>> reference_path_;
  std::vector<char> exact_, exact_prev_;
  bool values_prev_valid_ = false;
  // Continuity (docs/verification.md §3): per element and region, which side of ∂π the element was on
  // at the last sample it was judged against that region, that sample's index, and whether it was
  // wholly outside at some sample of the current round.
  enum class Side : char { kOutside, kInside, kMeeting };
  struct SideRecord {
    Side side = Side::kOutside;
    long step = -2;
    bool outside_seen = false;
  };
  std::vector<SideRecord> sides_;
  long round_first_step_ = 0;
  // Lemma 1 in the current round: samples checked, samples of a motion round without φ or V, and the
  // running minimum of V (J).
  int lyapunov_samples_ = 0, lyapunov_missing_ = 0;
  double V_min_ = std::numeric_limits<double>::infinity();
  double potential_scale_;  // Φ₀ = k·r₀ (J), docs/control.md
  // Strict mode: one AccelerationBound per agent and held object (−1: none), built at first use, and
  // the largest bound used per agent and coordinate.
  struct BoundEntry {
    std::unique_ptr<internal::AccelerationBound> bound;
    Eigen::VectorXd v, a;  // a certified fixed point: A(v + a h/2) ≤ a
    double h = 0;
  };
  // (agent or −1, held, closing_role, model)
  std::map<std::tuple<int, int, int, const internal::UrdfModel*>, BoundEntry> bounds_;
  std::vector<Eigen::VectorXd> acceleration_, largest_acceleration_;
  // Per agent: X_EO of its held object at the sample its grasp began (Def. 4: rigid from then on).
  std::vector<Pose> grasp_reference_;
  // Per agent holding a cooperative object: the index of its grasp point (Object::grasps), chosen
  // when its grasp began; -1 otherwise.
  std::vector<int> grasp_point_;
};

void Checker::record(const Key& key, long step, int round, double t, double value, double threshold,
                     const std::string& quantity, const PartsFn& parts, const std::string& detail, double t_begin) {
  std::vector<Violation>& entries = key.unproven ? report_.unproven : report_.violations;
  auto it = open_.find(key);
  if (it != open_.end() && it->second.last_step >= step - 1) {
    Violation& v = entries[it->second.violation];
    it->second.last_step = step;
    v.t_last = t;
    ++v.occurrences;
    if (value < v.value) {
      v.value = value;
      v.t_worst = t;
      if (parts) v.bodies = parts();
    }
    return;
  }
  Violation v;
  v.clause = key.clause;
  v.round = round;
  v.t_first = v.t_last = v.t_worst = t;
  if (std::isfinite(t_begin)) v.t_first = t_begin;
  v.occurrences = 1;
  v.value = value;
  v.threshold = threshold;
  v.quantity = quantity;
  v.between_samples = key.between;
  v.region = key.region >= 0 ? s_.regions[key.region].name : (key.region == -2 ? "workspace" : "");
  v.detail = detail;
  if (parts) v.bodies = parts();
  entries.push_back(std::move(v));
  open_[key] = {entries.size() - 1, step};
}

std::string Checker::quantity_of(const Item& item) const {
  switch (item.kind) {
    case ItemKind::kContact: return "distance";
    case ItemKind::kBoundary: return "boundary clearance";
    case ItemKind::kContainment:
    case ItemKind::kWorkspace: return "containment margin";
  }
  return "";
}

void Checker::record_item(const Item& item, long step, int round, double t, double value, bool between,
                          const PartsFn& parts, const std::string& detail, bool unproven) {
  const int region = item.kind == ItemKind::kWorkspace ? -2 : item.region;
  record({item.clause, item.a, item.b, region, between, "", unproven}, step, round, t, value, item.threshold, quantity_of(item), parts,
         detail);
}

BodyPart Checker::part(int e, const Eigen::VectorXd* q, const Pose* X_WO, const internal::PosedEllipsoid& E) const {
  const internal::Element& element = model_.elements()[e];
  BodyPart p;
  if (element.agent >= 0) {
    p.kind = "agent";
    p.name = s_.agents[element.agent].name;
    p.link = s_.agents[element.agent].chain->links()[element.link].name;
    if (q) p.q = *q;
  } else {
    p.kind = "object";
    p.name = s_.objects[element.object].name;
    p.link = s_.objects[element.object].chain->links()[element.link].name;
    if (X_WO) p.X_WO = *X_WO;
    if (owner_[element.object] >= 0) p.carried_by = s_.agents[owner_[element.object]].name;
    if (s_.objects[element.object].carriers > 1)  // a group: every holder, in agent order
      for (std::size_t h = 1; h < holders_[element.object].size(); ++h) p.carried_by += ", " + s_.agents[holders_[element.object][h]].name;
  }
  p.ellipsoid = element.index;
  p.ellipsoid_W = model_.ellipsoid(e, E);
  return p;
}

Checker::PartsFn Checker::sample_parts(const Item& item, const TrajectorySample& sample,
                                       const std::vector<internal::PosedEllipsoid>& E) const {
  return [this, &item, &sample, &E]() {
    std::vector<BodyPart> parts;
    for (int e : {item.a, item.b}) {
      if (e < 0) continue;
      const internal::Element& element = model_.elements()[e];
      if (element.agent >= 0)
        parts.push_back(part(e, &sample.q[element.agent], nullptr, E[e]));
      else
        parts.push_back(part(e, nullptr, &sample.object_pose[element.object], E[e]));
    }
    return parts;
  };
}

void Checker::prepare_rounds() {
  const int executed = samples_.back().round + 1;
  const int planned = static_cast<int>(expected_.size());
  scenario::DiscreteState state = s_.initial_state();
  for (int r = 0; r < std::max(executed, planned); ++r) {
    internal::RoundRules rules;
    rules.before = state;
    if (r < planned) {
      rules.actions = expected_[r];
      const std::string problem = scenario::check_round(s_, state, rules.actions);
      if (!problem.empty()) record_discrete(-10 - r, r, 0, "round " + std::to_string(r) + " is not a valid Def. 7 transition: " + problem);
    }
    if (r >= planned || rules.actions.size() != s_.agents.size()) {
      // No usable plan for this round: judge it as everybody idle (any motion then shows up).
      if (r >= planned)
        record_discrete(-10 - r, r, 0, "round " + std::to_string(r) + " was executed but is not in the expected rounds");
      rules.actions.clear();
      for (std::size_t i = 0; i < s_.agents.size(); ++i) {
        scenario::Action idle;
        idle.agent = static_cast<int>(i);
        idle.from = idle.to = state.agent_region[i];
        rules.actions.push_back(idle);
      }
    }
    rules.after = s_.apply(state, rules.actions);
    if (r >= executed)
      record_discrete(-10 - r, r, samples_.back().t,
                      "expected round " + std::to_string(r) + " (" + round_text(s_, rules.actions) + ") was not executed");
    for (const scenario::RoundRecord& record : trajectory_.rounds)
      if (record.index == r && r < planned && record.actions != expected_[r])
        record_discrete(-10 - r, r, record.t_start,
                        "round " + std::to_string(r) + ": the sidecar's actions (" + round_text(s_, record.actions) +
                            ") differ from the expected ones");
    state = rules.after;
    rules_.push_back(rules);
  }
}

void Checker::pose_sample(std::size_t k) {
  const TrajectorySample& sample = samples_[k];
  // Bodies that did not move keep their poses (idle agents, resting objects).
  for (std::size_t i = 0; i < s_.agents.size(); ++i)
    if (k == 0 || sample.q[i] != samples_[k - 1].q[i]) model_.pose_agent(static_cast<int>(i), sample.q[i], E_);
  for (std::size_t j = 0; j < s_.objects.size(); ++j)
    if (k == 0 || sample.object_pose[j].matrix() != samples_[k - 1].object_pose[j].matrix())
      model_.pose_object(static_cast<int>(j), sample.object_pose[j], E_);
  if (k == 0) path_length_.assign(E_.size(), 0.0);
  for (std::size_t e = 0; e < E_.size() && k > 0; ++e) path_length_[e] += (E_[e].center - E_prev_[e].center).norm();
}

void Checker::update_owner(std::size_t k) {
  const TrajectorySample& sample = samples_[k];
  std::vector<int> owner(s_.objects.size(), -1);
  std::vector<std::vector<int>> holders(s_.objects.size());
  for (std::size_t i = 0; i < s_.agents.size(); ++i) {
    const int j = sample.grasp[i];
    if (j < 0) continue;
    const int carriers = s_.objects[j].carriers;
    holders[j].push_back(static_cast<int>(i));
    // A cooperative object is held by up to its carriers at once (all of them outside a joint grasp
    // or release round: check_grasp_columns); a one-carrier object by one agent (Def. 7).
    if (carriers == 1 && owner[j] >= 0)
      record_discrete(static_cast<long>(k), sample.round, sample.t,
                      "object " + s_.objects[j].name + " is held by both " + s_.agents[owner[j]].name + " and " + s_.agents[i].name);
    else if (carriers > 1 && static_cast<int>(holders[j].size()) > carriers)
      record_discrete(static_cast<long>(k), sample.round, sample.t,
                      "object " + s_.objects[j].name + " is held by " + std::to_string(holders[j].size()) + " agents, it takes " +
                          std::to_string(carriers) + " carriers");
    if (owner[j] < 0) owner[j] = static_cast<int>(i);
  }
  if (owner != owner_) items_stale_ = true;
  for (std::size_t j = 0; j < s_.objects.size(); ++j)
    if (s_.objects[j].carriers > 1 && holders[j] != holders_[j]) items_stale_ = true;
  owner_ = owner;
  holders_ = holders;
}

double Checker::body_margin(int first, int last, int region) const {
  double margin = std::numeric_limits<double>::infinity();
  for (int e = first; e < last; ++e) {
    Item item;
    item.kind = ItemKind::kContainment;
    item.a = e;
    item.region = region;
    margin = std::min(margin, evaluator_.value(item, E_));
  }
  return margin;
}

void Checker::check_exact(const std::vector<Item>& items, std::size_t k) {
  const TrajectorySample& sample = samples_[k];
  for (const Item& item : items) {
    const double value = evaluator_.value(item, E_);
    if (value < item.threshold) record_item(item, static_cast<long>(k), sample.round, sample.t, value, false, sample_parts(item, sample, E_), "");
  }
}

void Checker::check_grasp_columns(std::size_t k, const internal::RoundRules& rules) {
  const TrajectorySample& sample = samples_[k];
  const bool round_end = k + 1 == samples_.size() || samples_[k + 1].round != sample.round;
  for (std::size_t i = 0; i < s_.agents.size(); ++i) {
    const scenario::Action& action = rules.actions[i];
    const int recorded = sample.grasp[i];
    const int before = rules.before.grasp[i];
    const int after = rules.after.grasp[i];
    const std::string& name = s_.agents[i].name;
    auto object_name = [&](int j) { return j >= 0 ? s_.objects[j].name : std::string("none"); };
    if (recorded != before && recorded != after)
      record_discrete(static_cast<long>(k), sample.round, sample.t,
                      name + ": grasp column is " + object_name(recorded) + ", the round's action (" + action_text(s_, action) +
                          ") allows " + object_name(before) + (before != after ? " or " + object_name(after) : ""));
    if (round_end && recorded != after)
      record_discrete(static_cast<long>(k), sample.round, sample.t,
                      name + ": at the end of round " + std::to_string(sample.round) + " the grasp column is " +
                          object_name(recorded) + ", expected " + object_name(after));
    // Grasps only of co-located objects: at the instant a grasp appears, the object and the agent
    // must both be in the agent's region (Def. 4, Defs. 1–2 with margin ε).
    const int previous = k == 0 ? s_.initial_grasp[i] : samples_[k - 1].grasp[i];
    if (recorded >= 0 && recorded != previous) {
      std::vector<Item> items;
      const int region = rules.before.agent_region[i];
      internal::add_containment_items(items, model_.object_first(recorded), model_.object_last(recorded), region, epsilon_,
                                      options_.containment_tolerance, "grasp");
      internal::add_containment_items(items, model_.agent_first(static_cast<int>(i)), model_.agent_last(static_cast<int>(i)),
                                      region, epsilon_, options_.containment_tolerance, "grasp");
      check_exact(items, k);
    }
  }
}

void Checker::check_boundary(std::size_t k, const internal::RoundRules& rules, bool at_start) {
  const TrajectorySample& sample = samples_[k];
  std::vector<Item> items;
  if (at_start) {
    // Defs. 1–2 at t_0: every agent and object in its region of the discrete state.
    for (std::size_t i = 0; i < s_.agents.size(); ++i)
      internal::add_containment_items(items, model_.agent_first(static_cast<int>(i)), model_.agent_last(static_cast<int>(i)),
                                      rules.before.agent_region[i], epsilon_, options_.containment_tolerance, "start");
    for (std::size_t j = 0; j < s_.objects.size(); ++j)
      internal::add_containment_items(items, model_.object_first(static_cast<int>(j)), model_.object_last(static_cast<int>(j)),
                                      rules.before.object_region[j], epsilon_, options_.containment_tolerance, "start");
  } else {
    // At t_f every moving agent and carried object is in its goal region (Def. 3, Def. 5); for a
    // cooperative group every holder and the object (once).
    std::vector<bool> object_added(s_.objects.size(), false);
    for (const scenario::Action& action : rules.actions) {
      if (action.type != ActionType::kGoto && action.type != ActionType::kTransport) continue;
      internal::add_containment_items(items, model_.agent_first(action.agent), model_.agent_last(action.agent), action.to,
                                      epsilon_, options_.containment_tolerance, "end");
      if (action.type != ActionType::kTransport) continue;
      const bool repeated = object_added[action.object] && s_.objects[action.object].carriers > 1;
      object_added[action.object] = true;
      if (!repeated)
        internal::add_containment_items(items, model_.object_first(action.object), model_.object_last(action.object),
                                        action.to, epsilon_, options_.containment_tolerance, "end");
    }
  }
  check_exact(items, k);
  // At most one object and `capacity` agents per region at round boundaries (Def. 7 (i) with the
  // capacity rule), from the geometry.
  const double needed = epsilon_ - options_.containment_tolerance;
  for (std::size_t m = 0; m < s_.regions.size(); ++m) {
    std::vector<std::string> agents, objects;
    for (std::size_t i = 0; i < s_.agents.size(); ++i)
      if (body_margin(model_.agent_first(static_cast<int>(i)), model_.agent_last(static_cast<int>(i)), static_cast<int>(m)) >= needed)
        agents.push_back(s_.agents[i].name);
    for (std::size_t j = 0; j < s_.objects.size(); ++j)
      if (body_margin(model_.object_first(static_cast<int>(j)), model_.object_last(static_cast<int>(j)), static_cast<int>(m)) >= needed)
        objects.push_back(s_.objects[j].name);
    for (const auto* names : {&agents, &objects}) {
      const std::size_t allowed = names == &agents ? static_cast<std::size_t>(s_.regions[m].capacity) : 1;
      if (names->size() <= allowed) continue;
      std::string list;
      for (const std::string& n : *names) list += (list.empty() ? "" : ", ") + n;
      record_discrete(static_cast<long>(k), sample.round, sample.t,
                      "region " + s_.regions[m].name + " holds " + list + " at the round's " + (at_start ? "start" : "end"));
    }
  }
}

void Checker::evaluate_items(std::size_t k, RoundReport& round_report) {
  const TrajectorySample& sample = samples_[k];
  const std::size_t n = items_.size();
  double* round_min[internal::kNumClearanceClasses] = {
      &round_report.min_clearance.agent_agent,     &round_report.min_clearance.agent_object,
      &round_report.min_clearance.object_object,   &round_report.min_clearance.region_boundary,
      &round_report.min_clearance.region_containment, &round_report.min_clearance.workspace,
      &round_report.min_clearance.self_contact};
  if (reference_bound_.size() != n) {
    // New items: no reference yet (−inf forces a fresh bound below).
    reference_bound_.assign(n, -std::numeric_limits<double>::infinity());
    reference_path_.assign(n, {0.0, 0.0});
  }
  value_.resize(n);
  exact_.assign(n, 0);
  for (std::size_t m = 0; m < n; ++m) {
    const Item& item = items_[m];
    // Temporal coherence: a bounding-sphere bound falls by at most the path length its centres travelled
    // since it was computed. Only when that cannot rule the item out is anything recomputed.
    const double travelled = path_length_[item.a] - reference_path_[m][0] +
                             (item.b >= 0 ? path_length_[item.b] - reference_path_[m][1] : 0.0);
    double& best = *round_min[item.clearance_class];
    value_[m] = reference_bound_[m] - travelled;
    if (value_[m] >= item.threshold && value_[m] - item.reference >= best) {
      if (item.kind == ItemKind::kBoundary) check_continuity(item, k, false);
      continue;
    }
    value_[m] = evaluator_.lower_bound(item, E_);
    reference_bound_[m] = value_[m];
    reference_path_[m] = {path_length_[item.a], item.b >= 0 ? path_length_[item.b] : 0.0};
    // Exact values only where the bound could be a violation or a new minimum of the round.
    if (value_[m] >= item.threshold && value_[m] - item.reference >= best) {
      if (item.kind == ItemKind::kBoundary) check_continuity(item, k, false);
      continue;
    }
    value_[m] = evaluator_.value(item, E_);
    if (item.kind == ItemKind::kBoundary) check_continuity(item, k, value_[m] < item.threshold);
    exact_[m] = 1;
    best = std::min(best, value_[m] - item.reference);
    if (value_[m] < item.threshold)
      record_item(item, static_cast<long>(k), sample.round, sample.t, value_[m], false, sample_parts(item, sample, E_), "");
  }
}

void Checker::check_continuity(const Item& item, std::size_t k, bool meets_boundary) {
  // A moving body must never meet ∂π_m (Def. 3, Def. 5 (i)). Its clearance to ∂π_m is a continuous
  // function of time, so a body wholly outside π_m at one instant and wholly inside at another met
  // ∂π_m in between, whatever it did between the samples: certain, no interpolation assumed. With
  // no contact at a sample, the element's centre tells its side.
  const TrajectorySample& sample = samples_[k];
  const geometry::Ball& ball = evaluator_.ball(item);
  const Side now = meets_boundary ? Side::kMeeting
                   : (E_[item.a].center - ball.center).norm() < ball.radius ? Side::kInside
                                                                              : Side::kOutside;
  SideRecord& record_of = sides_[static_cast<std::size_t>(item.a) * s_.regions.size() + item.region];
  const long step = static_cast<long>(k);
  if (record_of.step < round_first_step_) record_of.outside_seen = false;  // a new round
  const bool judged_before = record_of.step == step - 1 && step > round_first_step_;
  const bool crossed = judged_before && ((record_of.side == Side::kOutside && now == Side::kInside) ||
                                         (record_of.side == Side::kInside && now == Side::kOutside));
  if (crossed || (now == Side::kInside && record_of.outside_seen)) {
    const double depth = (E_[item.a].center - ball.center).norm() - ball.radius;
    const double t_begin = crossed ? samples_[k - 1].t : sample.t;
    record({item.clause, item.a, -1, item.region, false, "continuity"}, step, sample.round, sample.t,
           now == Side::kInside ? depth : 0.0, 0.0, "centre depth", sample_parts(item, sample, E_),
           "outside the region at one sample and inside it at another in the same round: by continuity it "
           "crossed the region's boundary between them",
           t_begin);
  }
  if (now == Side::kOutside) record_of.outside_seen = true;
  record_of.side = now;
  record_of.step = step;
}

void Checker::record_joint_limit(int agent, int coordinate, std::size_t k, double t, double margin, bool between,
                                 bool unproven, const Eigen::VectorXd& q, const std::string& detail) {
  const internal::UrdfModel& model = model_.agent_model(agent);
  const internal::UrdfJoint& joint = model.joint_of_position(coordinate);
  PartsFn parts = [this, agent, &model, &joint, q]() {
    BodyPart p;
    p.kind = "agent";
    p.name = s_.agents[agent].name;
    p.link = model.links()[joint.child_link].name;
    p.joint = joint.name;
    p.q = q;
    return std::vector<BodyPart>{p};
  };
  record({"joint-limit", agent, coordinate, -1, between, "", unproven}, static_cast<long>(k), samples_[k].round, t, margin,
         -options_.joint_limit_tolerance, "joint limit margin", parts, detail);
}

Checker::PartsFn Checker::holder_parts(int i, int j, const TrajectorySample& sample, const std::string& link) const {
  return [this, i, j, &sample, link]() {
    BodyPart agent, object;
    agent.kind = "agent";
    agent.name = s_.agents[i].name;
    agent.link = link;
    agent.q = sample.q[i];
    object.kind = "object";
    object.name = s_.objects[j].name;
    object.carried_by = s_.agents[i].name;
    object.X_WO = sample.object_pose[j];
    return std::vector<BodyPart>{agent, object};
  };
}

void Checker::check_grasp_rigidity(std::size_t k) {
  const TrajectorySample& sample = samples_[k];
  for (std::size_t i = 0; i < s_.agents.size(); ++i) {
    const int j = sample.grasp[i];
    if (j < 0) continue;
    const Pose X_EO = model_.end_effector_pose(static_cast<int>(i), sample.q[i]).inverse() * sample.object_pose[j];
    if (k == 0 || samples_[k - 1].grasp[i] != j) {
      grasp_reference_[i] = X_EO;
      continue;
    }
    // The first holder in agent order carries the object rigidly; a cooperative object's further
    // holders are held to closed_grasp_tolerance (the closed chain's constraint accuracy).
    bool further_holder = false;
    for (std::size_t first = 0; first < i; ++first) further_holder = further_holder || sample.grasp[first] == j;
    const double tolerance = further_holder ? options_.closed_grasp_tolerance : options_.grasp_tolerance;
    const double drift = (X_EO.matrix() - grasp_reference_[i].matrix()).cwiseAbs().maxCoeff();
    if (drift > tolerance) {
      record({"grasp-rigidity", static_cast<int>(i), j, -1, false, ""}, static_cast<long>(k), sample.round, sample.t, -drift,
             -tolerance, "grasp drift", holder_parts(static_cast<int>(i), j, sample, ""),
             "the held object moved relative to its carrier's end-effector since the grasp began (Def. 4: a rigid grasp)");
    }
  }
}

void Checker::check_grasp_points(std::size_t k) {
  // Grasp integrity of a cooperative group (beyond the paper): every holder's end-effector frame
  // origin stays at its own grasp point of the object (Object::grasps, the frames X_OG), within
  // grasp_point_tolerance, while it holds. A holder's grasp point is chosen when its grasp begins: the
  // nearest one no other holder has, in agent order. (The frame's orientation is the scenario's
  // choice of wrist; that it stays constant is grasp-rigidity's check.)
  const TrajectorySample& sample = samples_[k];
  for (std::size_t i = 0; i < s_.agents.size(); ++i) {
    const int j = sample.grasp[i];
    if (j < 0 || s_.objects[j].carriers < 2) {
      grasp_point_[i] = -1;
      continue;
    }
    const std::vector<Pose>& grasps = s_.objects[j].grasps;
    const geometry::Vec3 p_WE = model_.end_effector_pose(static_cast<int>(i), sample.q[i]).translation();
    auto gap = [&](int g) { return (p_WE - sample.object_pose[j] * grasps[g].translation()).norm(); };
    if (k == 0 || samples_[k - 1].grasp[i] != j) {
      int best = -1;
      for (int g = 0; g < static_cast<int>(grasps.size()); ++g) {
        bool taken = false;
        for (int holder : holders_[j]) taken = taken || (holder != static_cast<int>(i) && grasp_point_[holder] == g);
        if (!taken && (best < 0 || gap(g) < gap(best))) best = g;
      }
      grasp_point_[i] = best;
    }
    if (grasp_point_[i] < 0) continue;  // more holders than grasp points: a `discrete` violation already
    const double distance = gap(grasp_point_[i]);
    if (distance <= options_.grasp_point_tolerance) continue;
    const geometry::KinematicChain& chain = *s_.agents[i].chain;
    record({"grasp-point", static_cast<int>(i), j, -1, false, ""}, static_cast<long>(k), sample.round, sample.t, -distance,
           -options_.grasp_point_tolerance, "grasp point distance",
           holder_parts(static_cast<int>(i), j, sample, chain.links()[chain.end_effector_link()].name),
           "the holder's end-effector is not at its grasp point " + std::to_string(grasp_point_[i]) + " of the object (grasps[" +
               std::to_string(grasp_point_[i]) + "]): a cooperative grasp holds the object at its grasp frames");
  }
}

bool Checker::holds_cooperative(const TrajectorySample& sample, int agent) const {
  const int j = sample.grasp[agent];
  return j >= 0 && s_.objects[j].carriers > 1;
}

void Checker::check_repeated_time(std::size_t k) {
  // Two samples at one instant must record one state: a body cannot be in two places at once.
  const TrajectorySample& a = samples_[k - 1];
  const TrajectorySample& b = samples_[k];
  if (a.t != b.t) return;
  bool same = a.grasp == b.grasp;
  for (std::size_t i = 0; same && i < s_.agents.size(); ++i) same = a.q[i] == b.q[i] && a.qd[i] == b.qd[i];
  for (std::size_t j = 0; same && j < s_.objects.size(); ++j) same = a.object_pose[j].matrix() == b.object_pose[j].matrix();
  if (!same)
    record_discrete(static_cast<long>(k), b.round, b.t,
                    "samples " + std::to_string(k - 1) + " and " + std::to_string(k) + " have the same time t = " +
                        full_precision(b.t) + " s but different states");
}

void Checker::check_joint_limits(std::size_t k, RoundReport& round_report) {
  // URDF <limit lower upper> of every prismatic and revolute joint, at every sample.
  const TrajectorySample& sample = samples_[k];
  for (std::size_t i = 0; i < s_.agents.size(); ++i) {
    const internal::UrdfModel& model = model_.agent_model(static_cast<int>(i));
    for (int j = 0; j < model.num_positions(); ++j) {
      const internal::UrdfJoint& joint = model.joint_of_position(j);
      const double q = sample.q[i][j];
      const double margin = std::min(q - joint.lower, joint.upper - q);
      round_report.min_clearance.joint_limit = std::min(round_report.min_clearance.joint_limit, margin);
      if (margin < -options_.joint_limit_tolerance)
        record_joint_limit(static_cast<int>(i), j, k, sample.t, margin, false, false, sample.q[i],
                           "joint " + joint.name + " at " + full_precision(q) + " is beyond its URDF limits [" +
                               full_precision(joint.lower) + ", " + full_precision(joint.upper) + "]");
    }
  }
}

void Checker::check_joint_limits_between(std::size_t k) {
  // With |q̇_j| ≤ ω_j on [t_k, t_k+1], q_j(t) ≤ min(q_j(t_k) + ω_j τ, q_j(t_k+1) + ω_j (h − τ)) ≤
  // (q_j(t_k) + q_j(t_k+1) + ω_j h)/2, and symmetrically from below.
  const TrajectorySample& s0 = samples_[k - 1];
  const TrajectorySample& s1 = samples_[k];
  const double h = prover_.interval_length();
  for (std::size_t i = 0; i < s_.agents.size(); ++i) {
    if (!prover_.agent_bounded(static_cast<int>(i))) continue;  // already an acceleration-bound entry
    const internal::UrdfModel& model = model_.agent_model(static_cast<int>(i));
    const Eigen::VectorXd& omega = prover_.joint_speed_bounds(static_cast<int>(i));
    for (int j = 0; j < model.num_positions(); ++j) {
      const internal::UrdfJoint& joint = model.joint_of_position(j);
      const double mid = 0.5 * (s0.q[i][j] + s1.q[i][j]), reach = 0.5 * omega[j] * h;
      const double margin = std::min(mid - reach - joint.lower, joint.upper - mid - reach);
      if (margin < -options_.joint_limit_tolerance)
        record_joint_limit(static_cast<int>(i), j, k, s1.t, margin, true, true, s1.q[i],
                           "joint " + joint.name + " may leave its URDF limits [" + full_precision(joint.lower) + ", " +
                               full_precision(joint.upper) + "] between samples: its speed bound " +
                               full_precision(omega[j]) + " allows " + full_precision(mid - reach) + " .. " +
                               full_precision(mid + reach));
    }
  }
}

double Checker::kinetic_energy(const TrajectorySample& sample, const internal::RoundRules& rules) const {
  // ½ Σ q̇ᵀ B̄(q) q̇ over the agents the round's navigation function moves, with B̄ the coupled mass
  // matrix of an agent and the object its grasp column names (docs/control.md: V = Φ₀φ + Σ ½ q̇ᵀB̄q̇).
  // A cooperative object's energy is counted once, with its first holder (owner_), like its carrier's.
  double kinetic = 0;
  for (const scenario::Action& action : rules.actions) {
    if (action.type != ActionType::kGoto && action.type != ActionType::kTransport) continue;
    const int i = action.agent;
    const int j = sample.grasp[i];
    const int held = j >= 0 && (s_.objects[j].carriers == 1 || owner_[j] == i) ? j : -1;
    kinetic += model_.kinetic_energy(i, sample.q[i], sample.qd[i], held, held >= 0 ? sample.object_pose[held] : Pose::Identity());
  }
  return kinetic;
}

void Checker::check_lyapunov(std::size_t k, const internal::RoundRules& rules, RoundReport& round_report) {
  // Lemma 1: φ < 1 throughout; V = Φ₀φ + KE with the verifier's own KE; V non-increasing in the round.
  const TrajectorySample& sample = samples_[k];
  const long step = static_cast<long>(k);
  const int r = sample.round;
  const bool motion_round = std::any_of(rules.actions.begin(), rules.actions.end(), [](const scenario::Action& a) {
    return a.type == ActionType::kGoto || a.type == ActionType::kTransport;
  });
  const bool have_columns = std::isfinite(sample.phi) && std::isfinite(sample.V);
  if (motion_round && !have_columns) {
    ++lyapunov_missing_;
    // Without φ and V the certificate cannot be checked: never a pass in strict mode.
    if (options_.strict)
      record({"lyapunov", -1, -1, -1, false, "missing", true}, step, r, sample.t, 0, 0, "", nullptr,
             "the phi or V column is empty in a motion round: Lemma 1 cannot be checked");
  }
  if (have_columns) {
    ++lyapunov_samples_;
    if (!(sample.phi < 1.0))
      record({"lyapunov", -1, -1, -1, false, "phi"}, step, r, sample.t, 1.0 - sample.phi, 0.0, "phi margin", nullptr,
             "phi >= 1: the safety certificate of Lemma 1 is lost");
    const double V = potential_scale_ * sample.phi + kinetic_energy(sample, rules);
    const double energy_tolerance = options_.lyapunov_absolute + options_.lyapunov_relative * std::abs(V);
    if (!(std::abs(sample.V - V) <= energy_tolerance))
      record({"lyapunov", -1, -1, -1, false, "energy"}, step, r, sample.t, -std::abs(sample.V - V), -energy_tolerance,
             "V mismatch", nullptr,
             "recorded V " + full_precision(sample.V) + " J differs from Phi0*phi + KE = " + full_precision(V) +
                 " J (KE recomputed from the URDF)");
    const double allowed = V_min_ + options_.lyapunov_absolute + options_.lyapunov_relative * std::abs(V_min_);
    if (std::isfinite(V_min_) && V > allowed)
      record({"lyapunov", -1, -1, -1, false, "V"}, step, r, sample.t, V_min_ - V, -(allowed - V_min_), "V decrease",
             nullptr, "V rose above its running minimum in the round (Lemma 1: dV/dt <= 0)");
    V_min_ = std::min(V_min_, V);
  }
  if (lyapunov_missing_ > 0)
    round_report.lyapunov = "not checked at " + std::to_string(lyapunov_missing_) + " samples of a motion round (phi or V empty)" +
                            (options_.strict ? ": unproven" : "") +
                            (lyapunov_samples_ > 0 ? "; checked at " + std::to_string(lyapunov_samples_) : "");
  else
    round_report.lyapunov = lyapunov_samples_ > 0 ? "checked (" + std::to_string(lyapunov_samples_) + " samples)"
                                                  : "skipped: no motion in this round";
}

// The smallest a found by fixed-point iteration with A(v + a h/2) ≤ a (A increasing), or +inf.
Eigen::VectorXd settled_acceleration(const internal::AccelerationBound& bound, const Eigen::VectorXd& v, double h) {
  Eigen::VectorXd x = bound.bound(v);
  for (int iteration = 0; iteration < 1000 && x.allFinite(); ++iteration) {
    const Eigen::VectorXd candidate = x * (1 + 1e-9);
    const Eigen::VectorXd next = bound.bound(v + 0.5 * h * candidate);
    if ((next.array() <= candidate.array()).all()) return candidate;
    x = next;
  }
  return Eigen::VectorXd::Constant(v.size(), INFINITY);
}

const Eigen::VectorXd& Checker::acceleration_bound(int i, std::size_t k) {
  // |q̈| ≤ A(v) whenever |q̇| ≤ v (AccelerationBound). Over [t_k, t_k+1], |q̇| ≤ max(|q̇(t_k)|, |q̇(t_k+1)|)
  // + a h/2 whenever |q̈| ≤ a, so a bound a with A(v_end + a h/2) ≤ a holds on the whole interval (the
  // first instant where it failed would already have a smaller speed). Found by fixed-point iteration
  // (A is increasing); +inf when the iteration does not settle.
  Eigen::VectorXd& a = acceleration_[i];
  const TrajectorySample& s0 = samples_[k - 1];
  const TrajectorySample& s1 = samples_[k];
  const int n = static_cast<int>(s0.q[i].size());
  if (options_.max_joint_acceleration > 0) {
    a = Eigen::VectorXd::Constant(n, options_.max_joint_acceleration);
    return a;
  }
  // Holding at either end: the larger of the two bounds (a grasp or release may happen in between).
  a = Eigen::VectorXd::Zero(n);
  const double h = s1.t - s0.t;
  const Eigen::VectorXd v_end = s0.qd[i].cwiseAbs().cwiseMax(s1.qd[i].cwiseAbs());
  for (const TrajectorySample* sample : {&s0, &s1}) {
    const int held = sample->grasp[i];
    const int closing = closing_role(*sample, i);
    // The first holder's multibody carries the object's inertia; a further holder's does not (the
    // object acts on it only through its closing constraint's wrench).
    const int carried = closing < 0 ? -1 : held;
    // Agents with one model and nothing held share one bound.
    BoundEntry& entry = bounds_[{held < 0 ? -1 : i, held, closing, &model_.agent_model(i)}];
    if (!entry.bound)
      entry.bound = std::make_unique<internal::AccelerationBound>(
          model_.agent_model(i),
          model_.held_inertia(i, sample->q[i], carried, carried >= 0 ? sample->object_pose[carried] : Pose::Identity()),
          effort_limits(i), options_.gravity, closing_wrenches(i, closing));
    // A(v + a h/2) grows with v and h: a fixed point found for (v_cert, h_cert) also holds for every
    // smaller speed and interval. Reuse it; when exceeded, certify a 25 % wider range.
    if (entry.a.size() != n || !(v_end.array() <= entry.v.array()).all() || h > entry.h) {
      const Eigen::VectorXd wider = entry.v.size() == n ? entry.v.cwiseMax(1.25 * v_end) : Eigen::VectorXd(1.25 * v_end);
      entry.a = settled_acceleration(*entry.bound, wider, std::max(entry.h, h));
      entry.v = wider;
      entry.h = std::max(entry.h, h);
      if (!entry.a.allFinite()) {
        // The wider range does not settle: certify this interval's own range only, and keep no certificate.
        entry.a = settled_acceleration(*entry.bound, v_end, h);
        a = a.cwiseMax(entry.a);
        entry.a.resize(0);
        entry.v.resize(0);
        entry.h = 0;
        continue;
      }
    }
    a = a.cwiseMax(entry.a);
  }
  largest_acceleration_[i] = largest_acceleration_[i].cwiseMax(a);
  return a;
}

int Checker::closing_role(const TrajectorySample& sample, int agent) const {
  if (!holds_cooperative(sample, agent)) return 0;
  int earlier = 0, later = 0;
  for (int h = 0; h < static_cast<int>(s_.agents.size()); ++h)
    if (h != agent && sample.grasp[h] == sample.grasp[agent]) ++(h < agent ? earlier : later);
  return earlier > 0 ? -1 : later;
}

std::vector<internal::BoundedWrench> Checker::closing_wrenches(int i, int closing) const {
  // §3.1, closed chains: the plant clamps each of a closing constraint's six rows to ±F per step
  // (the sidecar's closing.force_limit), three force rows along orthonormal axes and three moment
  // rows along orthonormal axes, so its force and its moment each have norm ≤ √3 F. A further
  // holder receives it at its end-effector frame origin (the pivot); the first holder receives the
  // opposite wrench of each further holder at that holder's pivot on the object, within the
  // sidecar's closing.pivot_reach of its own end-effector frame origin.
  if (closing == 0) return {};
  const double wrench = std::sqrt(3.0) * trajectory_.closing_force_limit;
  const int ee = model_.end_effector_model_link(i);
  if (closing < 0) return {{ee, 0.0, wrench, wrench}};
  return std::vector<internal::BoundedWrench>(closing, {ee, trajectory_.closing_pivot_reach, wrench, wrench});
}

Eigen::VectorXd Checker::effort_limits(int i) const {
  // The torque bound is what the plant clamped to (the sidecar's effort_limits), not what the URDF
  // says: unknown (+inf, so no finite acceleration bound) when the sidecar does not record it.
  const int n = model_.agent_model(i).num_positions();
  if (trajectory_.effort_limits.empty()) return Eigen::VectorXd::Constant(n, INFINITY);
  return trajectory_.effort_limits[i];
}

void Checker::report_untrusted(std::size_t k, const internal::IntervalProver::Untrusted& untrusted) {
  const TrajectorySample& s0 = samples_[k - 1];
  const TrajectorySample& s1 = samples_[k];
  for (const auto& agent : untrusted.agents) {
    const std::string& joint = model_.agent_model(agent.agent).joint_of_position(agent.coordinate).name;
    const std::string why = std::isfinite(agent.bound)
                                ? "recorded mean acceleration " + full_precision(agent.mean_acceleration) + " of joint " +
                                      joint + " exceeds the bound " + full_precision(agent.bound) +
                                      ": the data contradict the model, nothing between these samples is proven for this agent"
                                : (holds_cooperative(s0, agent.agent) || holds_cooperative(s1, agent.agent)) &&
                                          !std::isfinite(trajectory_.closing_force_limit * trajectory_.closing_pivot_reach)
                                      ? "no acceleration bound for a holder of a cooperative object: the other holders push it "
                                        "through the object (a closed chain), and the trajectory's sidecar records no bound on "
                                        "the closing constraints (closing.force_limit, closing.pivot_reach); --max-acceleration "
                                        "gives an assumed one"
                                : trajectory_.effort_limits.empty()
                                      ? "no acceleration bound: the trajectory's sidecar records no effort_limits (the "
                                        "torques the plant clamped to), and --max-acceleration was not given"
                                      : "no finite acceleration bound for joint " + joint +
                                            " at this sampling (the speed range the bound allows between samples keeps growing)";
    const Eigen::VectorXd q = s1.q[agent.agent];
    PartsFn parts = [this, agent, q]() {
      BodyPart p;
      p.kind = "agent";
      p.name = s_.agents[agent.agent].name;
      p.joint = model_.agent_model(agent.agent).joint_of_position(agent.coordinate).name;
      p.q = q;
      return std::vector<BodyPart>{p};
    };
    record({"acceleration-bound", agent.agent, agent.coordinate, -1, true, "", true}, static_cast<long>(k), s1.round, s1.t,
           -agent.mean_acceleration, -agent.bound, "mean acceleration", parts, why, s0.t);
  }
  for (int j : untrusted.moving_free_objects) {
    PartsFn parts = [this, j, &s1]() {
      BodyPart p;
      p.kind = "object";
      p.name = s_.objects[j].name;
      p.X_WO = s1.object_pose[j];
      return std::vector<BodyPart>{p};
    };
    record({"free-object", j, -1, -1, true, "", true}, static_cast<long>(k), s1.round, s1.t, 0, 0, "", parts,
           "a free object moved between these samples (or one grasped between them moved farther than its grasper "
           "allows): its motion is not bounded, so nothing involving it is proven here",
           s0.t);
  }
}

void Checker::check_interval(std::size_t k, RoundReport& round_report) {
  const TrajectorySample& s0 = samples_[k - 1];
  const TrajectorySample& s1 = samples_[k];
  if (!(s1.t > s0.t)) return;  // two samples at one instant: both were checked, nothing lies between
  for (std::size_t i = 0; i < s_.agents.size(); ++i) acceleration_bound(static_cast<int>(i), k);
  const internal::IntervalProver::Untrusted& untrusted = prover_.begin_interval(s0, s1, E_prev_, acceleration_);
  if (!untrusted.agents.empty()) ++report_.acceleration_bound_exceeded;
  report_untrusted(k, untrusted);
  check_joint_limits_between(k);
  const std::size_t n = items_.size();
  if (!values_prev_valid_) {
    // The items changed at this sample (round or grasp change): evaluate them at the previous sample.
    value_prev_.resize(n);
    exact_prev_.assign(n, 0);
    for (std::size_t m = 0; m < n; ++m) value_prev_[m] = evaluator_.lower_bound(items_[m], E_prev_);
  }
  bool bisected = false;
  bool failed = !untrusted.agents.empty() || !untrusted.moving_free_objects.empty();
  for (std::size_t m = 0; m < n; ++m) {
    const Item& item = items_[m];
    if (prover_.covered(item, value_prev_[m], value_[m])) continue;
    if (!prover_.bounded(item.a) || (item.b >= 0 && !prover_.bounded(item.b))) continue;  // reported above
    if (!exact_prev_[m]) value_prev_[m] = evaluator_.value(item, E_prev_), exact_prev_[m] = 1;
    if (!exact_[m]) value_[m] = evaluator_.value(item, E_), exact_[m] = 1;
    const internal::IntervalOutcome outcome = prover_.prove(item, value_prev_[m], value_[m]);
    using Status = internal::IntervalOutcome::Status;
    if (outcome.status == Status::kProvenDirect) continue;
    if (outcome.status == Status::kProvenBisected) {
      bisected = true;
      continue;
    }
    failed = true;
    const double tau = outcome.t - s0.t;
    const std::vector<internal::PosedEllipsoid>& E = prover_.failure_pose();
    PartsFn parts = [this, &item, &E, tau]() {
      std::vector<BodyPart> list;
      for (int e : {item.a, item.b}) {
        if (e < 0) continue;
        const internal::Element& element = model_.elements()[e];
        if (element.agent >= 0) {
          const Eigen::VectorXd q = prover_.interpolated_q(element.agent, tau);
          list.push_back(part(e, &q, nullptr, E[e]));
        } else {
          const Pose X_WO = prover_.interpolated_object_pose(element.object, tau);
          list.push_back(part(e, nullptr, &X_WO, E[e]));
        }
      }
      return list;
    };
    const std::string detail =
        outcome.status == Status::kContact
            ? "between two samples the clause is violated at every configuration the motion bounds allow"
            : "clearance not provable between samples: " + quantity_of(item) + " " + full_precision(outcome.value) +
                  " at the interpolated configuration, minus the motion allowance, leaves " + full_precision(outcome.margin);
    record_item(item, static_cast<long>(k), s1.round, outcome.t,
                outcome.status == Status::kContact ? outcome.value : outcome.margin, true, parts, detail,
                outcome.status != Status::kContact);
  }
  if (failed)
    ++round_report.intervals_failed;
  else if (bisected)
    ++round_report.intervals_bisected;
  else
    ++round_report.intervals_direct;
}

void Checker::state_bounds() {
  auto list = [](const Eigen::VectorXd& v) {
    std::string text;
    for (Eigen::Index j = 0; j < v.size(); ++j) text += (j ? ", " : "") + full_precision(v[j]);
    return "[" + text + "]";
  };
  if (options_.max_joint_acceleration > 0) {
    report_.bounds.push_back("assumed (--max-acceleration): |qdd_j| <= " + full_precision(options_.max_joint_acceleration) +
                             " m/s^2 or rad/s^2 for every joint");
  } else {
    for (const auto& [key, entry] : bounds_) {
      const int agent = std::get<0>(key), held = std::get<1>(key), closing = std::get<2>(key);
      const std::string who = agent >= 0 ? s_.agents[agent].name + " holding " + s_.objects[held].name
                                         : "every agent of model " + std::get<3>(key)->name() + " holding nothing";
      const std::string where =
          closing > 0 ? ", at most " + full_precision(trajectory_.closing_pivot_reach) + " m from its end-effector" : "";
      // Which holder's model carries a cooperative object is the simulator's convention (docs/formats.md,
      // `closing`): the bound is sound only for a trajectory made by it, so the report says so.
      const std::string role = closing > 0   ? ", its model carrying the object as the group's first holder in agent order"
                               : closing < 0 ? ", its model not carrying the object as a further holder"
                                             : "";
      const std::string others = closing == 0 ? "no contact force on it"
                                              : "no contact force on it but the closing constraints' wrenches (each row within "
                                                "the sidecar's closing.force_limit " +
                                                    full_precision(trajectory_.closing_force_limit) + where + ")" + role;
      report_.bounds.push_back(who + ": |qdd| <= A(|qd|) from its URDF (" + entry.bound->basis() + "), assuming its joint torques within " +
                               "the sidecar's effort_limits, gravity " + list(options_.gravity) + " m/s^2 and " + others);
    }
    for (std::size_t i = 0; i < s_.agents.size(); ++i)
      report_.bounds.push_back(s_.agents[i].name + ": largest acceleration bound used over an interval " +
                               list(largest_acceleration_[i]) + " (m/s^2, rad/s^2)");
  }
  report_.bounds.push_back("free objects: proven only over intervals where their recorded pose does not change and no body "
                           "comes into contact (gravity balanced by the ground); an object grasped between two samples rests until the "
                           "grasp (its grasper passes through it until the rigid attach, as in the plant) and then moves "
                           "rigidly with the grasper's end-effector");
}

Report Checker::run(const SampleProgress& progress) {
  report_.mode = options_.strict ? Mode::kStrict : Mode::kSample;
  report_.scenario = s_.name;
  report_.epsilon = epsilon_;
  report_.samples = static_cast<int>(samples_.size());
  report_.options = options_;
  prepare_rounds();
  E_.resize(model_.num_elements());
  sides_.assign(static_cast<std::size_t>(model_.num_elements()) * s_.regions.size(), SideRecord{});
  acceleration_.resize(s_.agents.size());
  grasp_reference_.assign(s_.agents.size(), Pose::Identity());
  largest_acceleration_.clear();
  for (const scenario::Agent& agent : s_.agents)
    largest_acceleration_.push_back(Eigen::VectorXd::Zero(agent.chain->num_positions()));
  owner_.assign(s_.objects.size(), -1);
  holders_.assign(s_.objects.size(), {});
  grasp_point_.assign(s_.agents.size(), -1);

  report_.rounds.resize(rules_.size());
  for (std::size_t r = 0; r < rules_.size(); ++r) {
    report_.rounds[r].index = static_cast<int>(r);
    report_.rounds[r].actions = round_text(s_, rules_[r].actions);
    report_.rounds[r].lyapunov = "skipped: the round was not executed";
  }
  for (std::size_t k = 0; k < samples_.size(); ++k) {
    const TrajectorySample& sample = samples_[k];
    const int r = sample.round;
    const bool round_start = k == 0 || samples_[k - 1].round != r;
    const bool round_end = k + 1 == samples_.size() || samples_[k + 1].round != r;
    RoundReport& round_report = report_.rounds[r];
    const internal::RoundRules& rules = rules_[r];
    E_prev_ = E_;
    pose_sample(k);
    update_owner(k);
    if (round_start) {
      round_first_step_ = static_cast<long>(k);
      round_report.t_start = sample.t;
      items_stale_ = true;
      lyapunov_samples_ = lyapunov_missing_ = 0;
      V_min_ = std::numeric_limits<double>::infinity();
    }
    // A round split into sub-rounds (sidecar `sub_rounds`, docs/formats.md): the navigation function
    // is renormalized at each split, so Lemma 1's V restarts at the first sample after a split time.
    if (!round_start) {
      for (const scenario::RoundRecord& record : trajectory_.rounds)
        for (const scenario::SubRoundRecord& split : record.sub_rounds)
          if (record.index == r && samples_[k - 1].t <= split.t && split.t < sample.t)
            V_min_ = std::numeric_limits<double>::infinity();
    }
    round_report.t_end = sample.t;
    ++round_report.samples;
    if (items_stale_) {
      items_ = internal::round_items(s_, model_, rules, holders_, epsilon_, tolerances_);
      reference_bound_.clear();
      items_stale_ = false;
      values_prev_valid_ = false;
    }
    if (round_start) check_boundary(k, rules, true);
    check_grasp_columns(k, rules);
    check_grasp_rigidity(k);
    check_grasp_points(k);
    if (k > 0) check_repeated_time(k);
    check_joint_limits(k, round_report);
    evaluate_items(k, round_report);
    if (options_.strict && k > 0) check_interval(k, round_report);
    if (round_end) check_boundary(k, rules, false);

    check_lyapunov(k, rules, round_report);
    value_prev_.swap(value_);
    exact_prev_.swap(exact_);
    values_prev_valid_ = true;
    if (progress) progress(static_cast<int>(k) + 1, static_cast<int>(samples_.size()));
  }
  if (options_.strict) state_bounds();
  for (const Violation& v : report_.unproven)
    if (v.round >= 0 && v.round < static_cast<int>(report_.rounds.size())) {
      report_.rounds[v.round].verdict = Verdict::kUnproven;
      ++report_.rounds[v.round].unproven;
    }
  for (const Violation& v : report_.violations)
    if (v.round >= 0 && v.round < static_cast<int>(report_.rounds.size())) {
      report_.rounds[v.round].verdict = Verdict::kFail;
      ++report_.rounds[v.round].violations;
    }
  for (RoundReport& round : report_.rounds) round.pass = round.verdict == Verdict::kPass;
  report_.verdict = !report_.violations.empty() ? Verdict::kFail
                    : !report_.unproven.empty() ? Verdict::kUnproven
                                                : Verdict::kPass;
  report_.pass = report_.verdict == Verdict::kPass;
  for (auto* entries : {&report_.violations, &report_.unproven})
    std::stable_sort(entries->begin(), entries->end(), [](const Violation& a, const Violation& b) { return a.t_first < b.t_first; });
  return report_;
}

}  // namespace

Report verify(const Scenario& scenario, const Trajectory& trajectory, const std::vector<scenario::Round>& expected_rounds,
              const Options& options, const SampleProgress& progress) {
  validate_input(scenario, trajectory);
  const auto require_option = [](bool holds, const char* name, const char* rule, double value) {
    require_input(holds, std::string("verify options: ") + name + " must be " + rule + " (got " + full_precision(value) + ")");
  };
  require_option(options.clearance_slack >= 0, "clearance_slack", ">= 0", options.clearance_slack);
  require_option(options.containment_tolerance >= 0, "containment_tolerance", ">= 0", options.containment_tolerance);
  require_option(options.max_joint_acceleration >= 0, "max_joint_acceleration", ">= 0", options.max_joint_acceleration);
  require_option(options.min_subinterval > 0, "min_subinterval", "> 0", options.min_subinterval);
  require_option(options.max_bisection_depth >= 0, "max_bisection_depth", ">= 0", options.max_bisection_depth);
  for (int axis = 0; axis < 3; ++axis)
    require_option(std::isfinite(options.gravity[axis]), "gravity", "finite", options.gravity[axis]);
  Checker checker(scenario, trajectory, expected_rounds, options);
  return checker.run(progress);
}

}  // namespace ferry::verify
