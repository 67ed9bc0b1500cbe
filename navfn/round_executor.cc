#include "navfn/round_executor.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <random>
#include <sstream>

#include "common/errors.h"
#include "dynamics/cooperative_group.h"
#include "dynamics/manipulation.h"
#include "dynamics/rigid_body_terms.h"
#include "navfn/cooperative_navigation.h"
#include "scenario/cooperative_grasp.h"
#include "geometry/region_queries.h"

namespace ferry::navfn {
namespace {

using scenario::ActionType;

std::string format_point(const geometry::Vec3& p) {
  std::ostringstream out;
  out.precision(4);
  out << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
  return out.str();
}

std::string format_time(double t) {
  std::ostringstream out;
  out.precision(6);
  out << t;
  return out.str();
}

std::string join(const std::vector<std::string>& items, const std::string& separator) {
  std::string out;
  for (const std::string& item : items) out += (out.empty() ? "" : separator) + item;
  return out;
}

// Largest margin beyond ε that arrival asks for (m), when the goal configuration has it to spare.
constexpr double kArrivalSpare = 1e-3;

bool is_motion(ActionType type) { return type == ActionType::kGoto || type == ActionType::kTransport; }
bool is_manipulation(ActionType type) { return type == ActionType::kGrasp || type == ActionType::kRelease; }

class RoundRunner {
 public:
  RoundRunner(dynamics::Plant& plant, const scenario::DiscreteState& state, const scenario::Round& round, int index,
              const ExecutorOptions& options, std::vector<scenario::TrajectorySample>& samples)
      : plant_(plant),
        scenario_(plant.scenario()),
        state_(state),
        round_(round),
        index_(index),
        options_(options),
        samples_(samples),
        gains_(control_gains(scenario_.control, scenario_.workspace)) {
    const std::string problem = scenario::check_round(scenario_, state, round);
    require_input(problem.empty(), "round " + std::to_string(index) + ": " + problem);
    const double sample_ratio = scenario_.simulation.sample_period / plant.dt();
    sample_steps_ = std::max(1L, std::lround(sample_ratio));
    // Dense sampling's threshold on |q̇|² (moving_fast); none at one step per sample, where every
    // step is a sample anyway.
    const double fast_speed = options.dense_sampling_motion / scenario_.simulation.sample_period;
    fast_speed_squared_ = sample_steps_ > 1 ? fast_speed * fast_speed : INFINITY;
    max_steps_ = std::lround(scenario_.simulation.max_round_time / plant.dt());
    for (const scenario::Action& action : round) has_motion_ = has_motion_ || is_motion(action.type);
  }

  RoundOutcome run() {
    const auto wall_start = std::chrono::steady_clock::now();
    outcome_.t_start = plant_.time();
    start_step_ = plant_.step_count();
    for (int i = 0; i < plant_.num_agents(); ++i) saturated_at_start_.push_back(plant_.saturated_steps(i));
    outcome_.time_to_goal.assign(plant_.num_agents(), std::nan(""));
    find_groups();
    if (has_motion_) prepare_navigation();
    start_manipulation();

    bool finished = outcome_.status != RoundStatus::kDone;  // contact at the start, or an unreachable grasp
    while (!finished) {
      const long step = plant_.step_count() - start_step_;
      read_joint_states();
      // A sample every sample period and, while some agent moves fast, at every step (dense
      // sampling: ExecutorOptions::dense_sampling_motion); the end conditions only at the period, so
      // that the extra samples change nothing but the record.
      const bool periodic = step % sample_steps_ == 0;
      const bool sample_now = periodic || moving_fast();
      // The objects' poses only where they are read: at a sample (its record, the arrival test) and
      // at the round's end.
      if (sample_now) read_object_poses();
      static const NavigationValue kNoMotion;
      const NavigationValue& value = has_motion_ ? evaluator_->evaluate(moving_q()) : kNoMotion;
      // V of Lemma 1 at every sample (the mass matrices are not needed for control).
      const double V = has_motion_ && sample_now ? lyapunov(value) : std::nan("");
      if (step == 0) outcome_.V_start = V;
      if (has_motion_ && sample_now) {
        if (have_previous_V_) outcome_.max_V_increase = std::max(outcome_.max_V_increase, V - previous_V_);
        previous_V_ = V;
        have_previous_V_ = true;
      }
      if (sample_now) record_sample(value, V);

      // Contacts are checked every step; arrival, stuck and timeout at the sample period.
      finished = check_contact(value) || (periodic && check_termination(value, step));
      if (finished) {
        if (!sample_now) {
          read_object_poses();
          record_sample(value, has_motion_ ? lyapunov(value) : std::nan(""));
        }
        break;
      }
      apply_torques(value);
      plant_.step();
      const std::vector<dynamics::Contact> contacts = plant_.contacts();
      if (!contacts.empty()) {
        const dynamics::Contact& c = contacts.front();
        std::ostringstream detail;
        detail << "plant contact " << c.name_a << " – " << c.name_b << " at " << format_point(c.p_W) << ", depth "
               << c.penetration << " m, t = " << format_time(plant_.time());
        finish(RoundStatus::kCollision, detail.str());
        read_state();
        record_sample(has_motion_ ? evaluate_navigation(scene_, moving_q()) : NavigationValue(), std::nan(""));
        finished = true;
      }
    }
    outcome_.t_end = plant_.time();
    for (const MovingAgent& agent : scene_.agents) {
      outcome_.saturated_steps += plant_.saturated_steps(agent.agent) - saturated_at_start_[agent.agent];
    }
    outcome_.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    return outcome_;
  }

 private:
  void prepare_navigation() {
    read_state();
    NavigationOptions nav = options_.navigation;
    nav.kappa = scenario_.control.kappa;
    nav.gamma_scale = 1.0;
    // A cooperative group's own bodies contribute many factors to β that its motion hardly changes
    // (a holder's base near the object, the holders' bases near each other, arms near their limits at
    // the grasp): β(q̃₀) ≈ 6e-4 for coop_transport.yaml's bar, so that with γ(q̃₀) = 1 the group
    // started with φ = 0.9999 and ∇φ ∝ β, and crept for 40 s. A plateau floor of 1 scales γ to
    // γ(q̃₀) = β(q̃₀)^{1/κ} instead (another constant scale: the NF property and Lemma 1 hold as for
    // any gamma_scale), which starts φ at 2^{−1/κ}: the group moves off at once (docs/control.md
    // "Cooperative groups").
    if (!cooperative_transports(scenario_, round_).empty()) nav.plateau_floor = std::max(nav.plateau_floor, 1.0);
    scene_ = build_navigation_scene(scenario_, state_, round_, q_, object_poses_, nav);
    const NavigationValue start = evaluate_navigation(scene_, moving_q());
    if (start.contact) {
      finish(RoundStatus::kCollision, "contact at the round start: " + start.min_factor_pair);
      return;
    }
    normalize_gamma_at(scene_, moving_q());
    start_pull_ = largest_pull(evaluate_navigation(scene_, moving_q()));
    evaluator_ = std::make_unique<NavigationEvaluator>(scene_);
    // Arrival asks for margin ε plus half the spare margin of the goal configuration (at most
    // kArrivalSpare): an agent declared arrived at margin exactly ε left the next round (a grasp,
    // holding still) no room, and Def. 4's region test failed by 4e-8 m after the hand-over.
    const double epsilon = scenario_.simulation.epsilon;
    for (const MovingAgent& agent : scene_.agents) {
      const double goal_margin = geometry::containment_margin(moving_bodies(agent, agent.q_goal),
                                                              scenario_.regions[agent.goal_region].ball);
      arrival_margin_.push_back(epsilon + std::clamp(0.5 * (goal_margin - epsilon), 0.0, kArrivalSpare));
    }
    stuck_anchor_.assign(scene_.agents.size(), geometry::Vec3::Zero());
    stuck_since_.assign(scene_.agents.size(), -1);  // no observation yet
  }

  // The cooperative groups formed before this round (docs/control.md "Cooperative groups"): their
  // holders get the group's gravity compensation.
  void find_groups() {
    for (int j = 0; j < plant_.num_objects(); ++j) {
      std::vector<int> holders = dynamics::group_holders(plant_, j);
      if (holders.size() >= 2) groups_.push_back({j, std::move(holders)});
    }
  }

  // Grasps and releases run the dynamics module's controllers (Def. 4 and its mirror) alongside the
  // motion; a cooperative object's holders grasp it each at its own grasp point and are joined into
  // one group (dynamics::form_group) when all of them are there, and the group is dissolved at the
  // first step of its joint release.
  void start_manipulation() {
    manipulation_.resize(round_.size());
    for (size_t i = 0; i < round_.size(); ++i) {
      const scenario::Action& action = round_[i];
      const bool cooperative = action.object >= 0 && scenario_.objects[action.object].carriers > 1;
      if (action.type == ActionType::kGrasp && cooperative) {
        start_cooperative_grasp(action.object, action.from);
      } else if (action.type == ActionType::kGrasp) {
        manipulation_[i].start_grasp(plant_, action.agent, action.object, action.from);
      } else if (action.type == ActionType::kRelease && cooperative) {
        if (std::find(dissolving_.begin(), dissolving_.end(), action.object) == dissolving_.end()) {
          dissolving_.push_back(action.object);
        }
        manipulation_[i].start_cooperative_release(plant_, action.agent, action.object, action.from);
      } else if (action.type == ActionType::kRelease) {
        manipulation_[i].start_release(plant_, action.agent, action.from);
      }
    }
  }

  // The joint grasp of `object` in `region` by the round's grasping agents, started once for all of
  // them at the grasp points and configurations of scenario::plan_joint_grasp.
  void start_cooperative_grasp(int object, int region) {
    if (std::any_of(pending_groups_.begin(), pending_groups_.end(), [&](const Group& g) { return g.object == object; })) return;
    Group group{object, {}};
    std::vector<Eigen::VectorXd> q_holders;
    for (size_t i = 0; i < round_.size(); ++i) {
      if (round_[i].type != ActionType::kGrasp || round_[i].object != object) continue;
      group.holders.push_back(static_cast<int>(i));
      q_holders.push_back(plant_.q(static_cast<int>(i)));
    }
    const scenario::JointGrasp grasp =
        scenario::plan_joint_grasp(scenario_, object, region, plant_.object_pose(object), group.holders, q_holders);
    for (size_t k = 0; k < group.holders.size(); ++k) {
      if (grasp.q[k].size() == 0) {
        finish(RoundStatus::kStuck, scenario_.agents[group.holders[k]].name + " cannot reach its grasp point " +
                                        format_point(grasp.p_W[k]) + " of " + scenario_.objects[object].name +
                                        " within its joint limits");
        return;
      }
    }
    for (size_t k = 0; k < group.holders.size(); ++k) {
      manipulation_[group.holders[k]].start_cooperative_grasp(plant_, group.holders[k], object, region, grasp.q[k]);
    }
    pending_groups_.push_back(std::move(group));
  }

  // Forms every pending group whose holders have all settled onto their grasp configurations, to
  // kGroupFormingTolerance rather than the grasp controller's settling tolerance: the chain closes at
  // the holders' relative pose as it is, and one that does not fit the group's motions jams. Two
  // paper_agents whose θ axes are δ apart cannot turn their arms together; each radian they turn
  // bends the closing constraint by δ (docs/control.md "Cooperative groups": δ = 2.5e-5 m, from a
  // holder settled 2.5e-5 m off its goal, gave 1.1–1.9e-5 m in the campaign, over the verifier's
  // closed_grasp_tolerance of 1e-5 m).
  void form_ready_groups() {
    constexpr double kGroupFormingTolerance = 1e-7;  // m, rad: every |q − q_grasp|
    for (auto group = pending_groups_.begin(); group != pending_groups_.end();) {
      const bool ready = std::all_of(group->holders.begin(), group->holders.end(), [&](int agent) {
        const dynamics::ManipulationController& grasp = manipulation_[agent];
        return grasp.status() == dynamics::ManipulationStatus::kSucceeded &&
               (plant_.q(agent) - grasp.goal()).cwiseAbs().maxCoeff() <= kGroupFormingTolerance;
      });
      if (!ready) {
        ++group;
        continue;
      }
      dynamics::form_group(plant_, group->holders, group->object);
      groups_.push_back(std::move(*group));
      group = pending_groups_.erase(group);
    }
  }

  // ḡ of agent i for its torque: the group's share for a holder of a cooperative group
  // (dynamics::group_gravity_compensation), else the plant's g_i or ḡ_{i,j} of (6b). The groups'
  // shares are computed once per step, by compute_group_gravity.
  void compute_group_gravity() {
    for (const Group& group : groups_) {
      const std::vector<Eigen::VectorXd> shares = dynamics::group_gravity_compensation(plant_, group.holders, group.object);
      for (size_t k = 0; k < group.holders.size(); ++k) group_gravity_[group.holders[k]] = shares[k];
    }
  }
  bool in_group(int agent) const {
    return std::any_of(groups_.begin(), groups_.end(), [&](const Group& g) {
      return std::find(g.holders.begin(), g.holders.end(), agent) != g.holders.end();
    });
  }

  void read_state() {
    read_joint_states();
    read_object_poses();
  }
  void read_joint_states() {  // in place: this runs every step
    q_.resize(plant_.num_agents());
    qd_.resize(plant_.num_agents());
    for (int i = 0; i < plant_.num_agents(); ++i) plant_.joint_state(i, q_[i], qd_[i]);
  }
  // Dense sampling: some agent's |q̇| (mixed m/s and rad/s, as rest_speed) times the sample period
  // exceeds dense_sampling_motion, at this step's q̇.
  bool moving_fast() const {
    return std::any_of(qd_.begin(), qd_.end(),
                       [&](const Eigen::VectorXd& qd) { return qd.squaredNorm() > fast_speed_squared_; });
  }
  void read_object_poses() {
    object_poses_.resize(plant_.num_objects());
    for (int j = 0; j < plant_.num_objects(); ++j) object_poses_[j] = plant_.object_pose(j);
  }

  // The moving agents' configurations, in scene order (in place: this runs every step).
  const std::vector<Eigen::VectorXd>& moving_q() {
    moving_q_.resize(scene_.agents.size());
    for (size_t a = 0; a < scene_.agents.size(); ++a) moving_q_[a] = q_[scene_.agents[a].agent];
    return moving_q_;
  }

  double lyapunov(const NavigationValue& value) const {
    // From the link poses φ was just evaluated at (this step's q).
    double kinetic = 0;
    for (size_t a = 0; a < scene_.agents.size(); ++a) {
      kinetic += plant_.kinetic_energy(scene_.agents[a].agent, evaluator_->link_poses(static_cast<int>(a)));
    }
    return lyapunov_value(gains_, value.phi, kinetic);
  }

  void record_sample(const NavigationValue& value, double V) {
    scenario::TrajectorySample sample;
    sample.t = plant_.time();
    sample.round = index_;
    sample.q = q_;
    sample.qd = qd_;
    sample.grasp.reserve(plant_.num_agents());
    for (int i = 0; i < plant_.num_agents(); ++i) {  // a group's closing holders hold its object too
      sample.grasp.push_back(plant_.grasped_object(i) >= 0 ? plant_.grasped_object(i) : plant_.closed_grasp_object(i));
    }
    sample.object_pose = object_poses_;
    if (has_motion_) {
      sample.phi = value.phi;
      sample.V = V;
    }
    samples_.push_back(std::move(sample));
  }

  void finish(RoundStatus status, std::string detail) {
    outcome_.status = status;
    outcome_.detail = std::move(detail);
  }

  // Defs. 1–2 with margin ε (and the spare of arrival_margin_) for scene agent a (and its carried
  // object at its simulated pose), at rest; at the q of this step's evaluation of φ.
  bool arrived(size_t a) const {
    const MovingAgent& agent = scene_.agents[a];
    if (qd_[agent.agent].norm() >= options_.rest_speed) return false;  // cheap test first
    const geometry::Ball& goal = scenario_.regions[agent.goal_region].ball;
    const double epsilon = arrival_margin_[a];
    const geometry::KinematicChain& chain = *agent.chain;
    if (!geometry::inside_ball(chain.posed_ellipsoids(evaluator_->link_poses(static_cast<int>(a))), goal, epsilon)) {
      return false;
    }
    if (agent.carried_object >= 0) {
      std::vector<geometry::Ellipsoid> object;
      for (const geometry::Ellipsoid& e : agent.carried_ellipsoids_O) {
        object.push_back(e.transformed(object_poses_[agent.carried_object]));
      }
      if (!geometry::inside_ball(object, goal, epsilon)) return false;
    }
    return true;
  }

  bool check_contact(const NavigationValue& value) {
    if (!has_motion_ || !value.contact) return false;
    std::ostringstream detail;
    detail << "non-positive factor " << value.min_factor_pair << " (separation " << value.min_factor_separation
           << " m) at t = " << format_time(plant_.time());
    finish(RoundStatus::kCollision, detail.str());
    return true;
  }

  bool check_termination(const NavigationValue& value, long step) {
    bool all_arrived = true;
    arrived_.resize(scene_.agents.size());  // once per sample: the stuck and timeout tests read it too
    for (size_t a = 0; a < scene_.agents.size(); ++a) {
      const MovingAgent& agent = scene_.agents[a];
      const bool here = arrived_[a] = arrived(a);
      all_arrived = all_arrived && here;
      if (here && std::isnan(outcome_.time_to_goal[agent.agent])) {
        outcome_.time_to_goal[agent.agent] = plant_.time() - outcome_.t_start;
      }
    }
    bool manipulation_complete = true;
    for (size_t i = 0; i < round_.size(); ++i) {
      if (!is_manipulation(round_[i].type)) continue;
      const dynamics::ManipulationStatus status = manipulation_[i].status();
      if (status == dynamics::ManipulationStatus::kFailed) {
        finish(RoundStatus::kStuck, scenario_.agents[i].name + " could not " + action_name(round_[i].type) + ": " +
                                        manipulation_[i].failure());
        return true;
      }
      manipulation_complete = manipulation_complete && status == dynamics::ManipulationStatus::kSucceeded;
    }
    manipulation_complete = pending_groups_.empty() && manipulation_complete;
    if (all_arrived && manipulation_complete) {
      finish(has_motion_ ? RoundStatus::kReached : RoundStatus::kDone, sub_round_summary());
      return true;
    }
    if (has_motion_ && check_stuck(value)) return true;
    if (step - sub_round_start_step_ >= max_steps_) {
      if (split("timeout after " + format_time(scenario_.simulation.max_round_time) + " s")) return false;
      std::vector<std::string> unfinished;
      for (size_t a = 0; a < scene_.agents.size(); ++a) {
        if (arrived_[a]) continue;
        const MovingAgent& agent = scene_.agents[a];
        const geometry::Vec3 p = tracked_point(agent, q_[agent.agent]);
        std::ostringstream item;
        item << agent.name << " at " << format_point(p) << ", " << (p - agent.goal_point_W).norm() << " m from its goal";
        unfinished.push_back(item.str());
      }
      for (size_t i = 0; i < round_.size(); ++i) {
        if (is_manipulation(round_[i].type) &&
            manipulation_[i].status() != dynamics::ManipulationStatus::kSucceeded) {
          unfinished.push_back(scenario_.agents[i].name + " has not completed its " + action_name(round_[i].type));
        }
      }
      std::ostringstream detail;
      detail << "not finished after " << scenario_.simulation.max_round_time << " s: " << join(unfinished, "; ");
      finish(RoundStatus::kTimeout, detail.str());
      return true;
    }
    return false;
  }

  // A local minimum or deadlock: every unfinished moving agent nearly at rest and not getting anywhere.
  bool check_stuck(const NavigationValue& value) {
    const long stuck_steps = std::lround(options_.stuck_time / plant_.dt());
    const long now = plant_.step_count();
    bool all_stuck = true;
    bool any_unfinished = false;
    std::vector<bool>& unfinished = unfinished_;
    unfinished.assign(scene_.agents.size(), false);
    for (size_t a = 0; a < scene_.agents.size(); ++a) {
      const MovingAgent& agent = scene_.agents[a];
      if (arrived_[a]) continue;
      unfinished[a] = any_unfinished = true;
      const geometry::Vec3 p = tracked_point(agent, evaluator_->link_poses(static_cast<int>(a)));
      if (stuck_since_[a] < 0 || qd_[agent.agent].norm() >= options_.rest_speed ||
          (p - stuck_anchor_[a]).norm() > options_.stuck_distance) {
        stuck_anchor_[a] = p;
        stuck_since_[a] = now;
      }
      all_stuck = all_stuck && now - stuck_since_[a] >= stuck_steps;
    }
    if (!any_unfinished || !all_stuck) return false;
    if (escapes_in_sub_round_ < options_.max_escapes) {
      escape(unfinished);
      return false;
    }
    if (split("stalled after " + std::to_string(escapes_in_sub_round_) + " escapes")) return false;
    // The report is written only when it is needed: formatting it at every sample cost ~5 % of a round.
    std::vector<std::string> items;
    for (size_t a = 0; a < scene_.agents.size(); ++a) {
      if (!unfinished[a]) continue;
      const MovingAgent& agent = scene_.agents[a];
      const geometry::Vec3 p = tracked_point(agent, q_[agent.agent]);
      std::ostringstream item;
      item << agent.name << " at " << format_point(p) << ", " << (p - agent.goal_point_W).norm()
           << " m from its goal, |grad phi| = " << value.gradient[a].norm();
      items.push_back(item.str());
    }
    finish(RoundStatus::kStuck, "local minimum or deadlock at t = " + format_time(plant_.time()) + " after " +
                                    std::to_string(outcome_.escapes.size()) + " escapes: " + join(items, "; "));
    return true;
  }

  // The stall escape (docs/control.md): every stalled agent's goal term gets the metric M of
  // escape_goal_metric, its anisotropy drawn from the run's seed, the round and the escape's number.
  // M is scaled down where needed so that the agent's point term does not grow at the current q: γ,
  // φ and V can only fall at the switch, and Lemma 1 holds piecewise with V non-increasing throughout.
  void escape(const std::vector<bool>& stalled) {
    std::seed_seq seed{scenario_.simulation.seed, static_cast<std::uint64_t>(index_),
                       static_cast<std::uint64_t>(outcome_.escapes.size())};
    std::mt19937_64 rng(seed);
    const double anisotropy = std::uniform_real_distribution<double>(0.2, 0.5)(rng);
    scenario::EscapeRecord record;
    record.t = plant_.time();
    for (size_t a = 0; a < scene_.agents.size(); ++a) {
      MovingAgent& agent = scene_.agents[a];
      const geometry::Vec3 error = tracked_point(agent, q_[agent.agent]) - agent.goal_point_W;
      if (!stalled[a] || std::hypot(error.x(), error.y()) < 1e-6) continue;
      geometry::Mat3 metric = escape_goal_metric(-error, anisotropy);
      const double before = agent.goal_metric ? error.dot(*agent.goal_metric * error) : error.squaredNorm();
      const double after = error.dot(metric * error);
      if (after > before) metric *= before / after;
      agent.goal_metric = metric;
      record.agents.push_back(agent.agent);
      stuck_since_[a] = -1;
    }
    std::ostringstream what;
    what.precision(4);
    what << "escape " << outcome_.escapes.size() + 1 << ": goal metric leaning 45 deg left of each agent's goal "
         << "direction, anisotropy " << anisotropy;
    record.what = what.str();
    outcome_.escapes.push_back(std::move(record));
    ++escapes_in_sub_round_;
  }

  // The largest potential torque Φ₀|∂φ/∂q_j| of any mover's coordinate, relative to its effort limit.
  double largest_pull(const NavigationValue& value) const {
    double pull = 0;
    for (size_t a = 0; a < scene_.agents.size(); ++a) {
      const Eigen::VectorXd relative = gains_.potential_scale * value.gradient[a].cwiseAbs().array() /
                                       plant_.effort_limits(scene_.agents[a].agent).array();
      pull = std::max(pull, relative.maxCoeff());
    }
    return pull;
  }

  // "" for a round run in one piece; otherwise its splits, for the round's detail (report.md shows it).
  std::string sub_round_summary() const {
    if (outcome_.sub_rounds.empty()) return "";
    std::vector<std::string> items;
    for (const scenario::SubRoundRecord& split : outcome_.sub_rounds) {
      std::vector<std::string> names;
      for (const int agent : split.agents) names.push_back(scenario_.agents[agent].name);
      items.push_back("at t = " + format_time(split.t) + " s " + join(names, ", ") + " continued (" + split.why + ")");
    }
    return "in " + std::to_string(items.size() + 1) + " sub-rounds: " + join(items, "; ");
  }

  // Round splitting (docs/control.md): the movers that have not arrived continue as a sub-round of the
  // same round when more movers have arrived than at the previous split. The sub-round keeps the scene
  // (the arrived agents stay movers whose goal terms are ≈ 0, so φ holds them at their goals, and V
  // keeps the kinetic energy of every mover of the round) and renormalizes γ at the current q: φ and V
  // jump up once, to a V below Φ₀ again, and Lemma 1 holds from there (a new segment of the
  // certificate, recorded so that the verifier restarts its V check after it). Returns false when
  // the round cannot be split.
  bool split(const std::string& why) {
    if (!options_.split_rounds) return false;
    std::vector<int> unfinished;
    int arrived_count = 0;
    for (size_t a = 0; a < scene_.agents.size(); ++a) {
      if (arrived_[a]) {
        ++arrived_count;
      } else {
        unfinished.push_back(scene_.agents[a].agent);
      }
    }
    if (unfinished.empty() || arrived_count <= arrived_at_last_split_) return false;
    arrived_at_last_split_ = arrived_count;
    outcome_.sub_rounds.push_back({plant_.time(), unfinished, why});
    // γ = 1 at q gives the remaining agents the whole budget back, but near their goals the pull
    // grows like 1/γ_scale: renormalized fully, it saturated the base joints (1 kN) and the clamp
    // added 2.9 J to V. The scale is doubled back (towards the old one) until the pull is at most
    // the one the round started with.
    const double old_scale = scene_.options.gamma_scale;
    normalize_gamma_at(scene_, moving_q());
    while (scene_.options.gamma_scale < old_scale &&
           largest_pull(evaluate_navigation(scene_, moving_q())) > start_pull_) {
      scene_.options.gamma_scale = std::min(old_scale, 2.0 * scene_.options.gamma_scale);
    }
    sub_round_start_step_ = plant_.step_count() - start_step_;
    escapes_in_sub_round_ = 0;
    stuck_since_.assign(scene_.agents.size(), -1);
    have_previous_V_ = false;  // max_V_increase is within a segment of the certificate
    return true;
  }

  // The approach braking of scene agent a (navfn/controller.h approach_braking_damping), 0 when it
  // does not approach anything. Not for a cooperative group's holders: their mutual pairs are within
  // the cutoff at a constant separation, so a holder's speed along its n is no approach.
  double approach_braking(size_t a, const NavigationValue& value) const {
    const double psi = value.min_factor_of_agent[a];
    if (!options_.approach_braking || scene_.agents[a].group >= 0 || !(psi < 1.0)) return 0.0;
    const Eigen::VectorXd& away = value.gradient_log_beta_external[a];
    const double norm = away.norm();
    if (!(norm > 0)) return 0.0;
    const int i = scene_.agents[a].agent;
    const double approach = -away.dot(qd_[i]) / norm;
    if (!(approach > 0)) return 0.0;
    // nᵀB n = 2 T(q̇ = n), the kinetic energy's body sum (dynamics::kinetic_energy), in O(n) from the
    // link poses φ was just evaluated at, instead of forming B (2 % of a Fig. 2 step).
    const double inertia = 2.0 * dynamics::kinetic_energy(*scene_.agents[a].chain, q_[i],
                                                          evaluator_->link_poses(static_cast<int>(a)), away,
                                                          plant_.held_load(i)) /
                           (norm * norm);
    return approach_braking_damping(psi, scene_.options.cutoff * scene_.workspace.radius, approach, inertia);
  }

  void apply_torques(const NavigationValue& value) {
    std::vector<bool>& commanded = commanded_;
    commanded.assign(round_.size(), false);
    // A joint release dissolves its group before the first step, after the round's first sample (which
    // shows the state the previous round ended in, like a single release's detach).
    for (const int object : dissolving_) {
      const auto group = std::find_if(groups_.begin(), groups_.end(), [&](const Group& g) { return g.object == object; });
      dynamics::dissolve_group(plant_, group->holders);
      // Backing off, each arm passes through the object's volume as after a single release (its
      // release controller turns collisions back on when it is clear).
      for (const int agent : group->holders) plant_.ignore_collisions(agent, object, true);
      groups_.erase(group);
    }
    dissolving_.clear();
    if (!groups_.empty()) compute_group_gravity();
    // Into reused vectors (gravity_, damping_force_, torque_): this runs every step.
    for (size_t a = 0; a < scene_.agents.size(); ++a) {
      const int i = scene_.agents[a].agent;
      // ḡ from the link poses φ was just evaluated at (this step's q): computed once, not twice.
      if (!in_group(i)) plant_.gravity_compensation(i, evaluator_->link_poses(static_cast<int>(a)), gravity_);
      const Eigen::VectorXd& gravity = in_group(i) ? group_gravity_[i] : gravity_;
      const double damping = std::max(proximity_damping(gains_, value.min_factor_of_agent[a], options_.proximity_gain),
                                      approach_braking(a, value));
      proximity_damping_force(gains_, damping, value.gradient_log_beta_external[a], qd_[i], damping_force_);
      damped_navigation_torque(gains_, gravity, value.gradient[a], damping_force_, torque_);
      plant_.set_torques(i, torque_);
      commanded[i] = true;
    }
    for (size_t i = 0; i < round_.size(); ++i) {
      if (commanded[i]) continue;
      const int agent = static_cast<int>(i);
      if (is_manipulation(round_[i].type)) {
        plant_.set_torques(agent, manipulation_[i].update(plant_));  // may attach (a grasp), as the next step shows
      } else {
        if (!in_group(agent)) {
          scenario_.agents[agent].chain->link_poses(q_[agent], geometry::Pose::Identity(), link_poses_);
          plant_.gravity_compensation(agent, link_poses_, gravity_);
        }
        const Eigen::VectorXd& gravity = in_group(agent) ? group_gravity_[agent] : gravity_;
        holding_torque(gains_, gravity, qd_[agent], torque_);
        plant_.set_torques(agent, torque_);
      }
    }
    // A group's torques without their squeezing part (dynamics::without_internal_load): it does no
    // work on the chain's motions, so V keeps dV/dt = −Σ q̇ᵀf, and the closing constraints carry
    // (almost) nothing, which keeps every grasp point where it is (the verifier's grasp-rigidity).
    for (const Group& group : groups_) {
      std::vector<Eigen::VectorXd> torques;
      for (const int agent : group.holders) torques.push_back(plant_.torques(agent));
      torques = dynamics::without_internal_load(plant_, group.holders, torques);
      for (size_t k = 0; k < group.holders.size(); ++k) plant_.set_torques(group.holders[k], torques[k]);
    }
    if (!pending_groups_.empty()) form_ready_groups();  // like a single grasp's attach: before the step
  }

  dynamics::Plant& plant_;
  const scenario::Scenario& scenario_;
  const scenario::DiscreteState& state_;
  const scenario::Round& round_;
  int index_;
  const ExecutorOptions& options_;
  std::vector<scenario::TrajectorySample>& samples_;
  ControlGains gains_;
  long sample_steps_ = 1, max_steps_ = 0, start_step_ = 0;
  double fast_speed_squared_ = INFINITY;  // dense sampling (moving_fast): |q̇|² above this
  std::vector<long> saturated_at_start_;  // per agent: Plant::saturated_steps at the round start
  bool has_motion_ = false;
  NavigationScene scene_;
  std::unique_ptr<NavigationEvaluator> evaluator_;  // of scene_, once built
  std::vector<Eigen::VectorXd> moving_q_;
  std::vector<bool> commanded_;  // apply_torques: agents already given a torque this step
  Eigen::VectorXd gravity_, damping_force_, torque_;  // apply_torques: one agent's terms at a time
  std::vector<geometry::Pose> link_poses_;             // apply_torques: a holding agent's X_WL
  std::vector<bool> unfinished_;                       // check_stuck: per scene agent
  std::vector<Eigen::VectorXd> q_, qd_;
  std::vector<geometry::Pose> object_poses_;  // read at the samples only (run)
  std::vector<double> arrival_margin_;  // per scene agent: the containment margin `arrived` asks for (m)
  std::vector<bool> arrived_;           // per scene agent: `arrived` at the current sample
  double previous_V_ = 0;                // V at the previous sample of this sub-round
  bool have_previous_V_ = false;
  long sub_round_start_step_ = 0;        // steps from the round start to the current sub-round's start
  int escapes_in_sub_round_ = 0;
  int arrived_at_last_split_ = 0;        // movers arrived at the last split (0: none yet)
  double start_pull_ = 0;                // largest_pull at the round start
  std::vector<geometry::Vec3> stuck_anchor_;
  std::vector<long> stuck_since_;
  std::vector<dynamics::ManipulationController> manipulation_;
  // Cooperative groups: an object and its holders (the first one attached it).
  struct Group {
    int object = -1;
    std::vector<int> holders;
  };
  std::vector<Group> groups_;          // formed (in the plant)
  std::vector<Group> pending_groups_;  // grasping this round, formed when every holder is at its grasp point
  std::vector<int> dissolving_;        // objects whose groups release them this round, until dissolved
  std::map<int, Eigen::VectorXd> group_gravity_;  // per group holder: its ḡ this step
  RoundOutcome outcome_;
};

std::vector<double> finite_sorted(const std::vector<double>& values) {
  std::vector<double> finite;
  for (const double v : values) {
    if (std::isfinite(v)) finite.push_back(v);
  }
  std::sort(finite.begin(), finite.end());
  return finite;
}
}  // namespace

double median_time_to_goal(const std::vector<double>& time_to_goal) {
  const std::vector<double> t = finite_sorted(time_to_goal);
  if (t.empty()) return std::nan("");
  const size_t n = t.size();
  return n % 2 ? t[n / 2] : 0.5 * (t[n / 2 - 1] + t[n / 2]);
}

double worst_time_to_goal(const std::vector<double>& time_to_goal) {
  const std::vector<double> t = finite_sorted(time_to_goal);
  return t.empty() ? std::nan("") : t.back();
}

RoundOutcome execute_round(dynamics::Plant& plant, const scenario::DiscreteState& state, const scenario::Round& round,
                           int round_index, const ExecutorOptions& options,
                           std::vector<scenario::TrajectorySample>& samples) {
  return RoundRunner(plant, state, round, round_index, options, samples).run();
}

scenario::Trajectory run_rounds(const scenario::Scenario& scenario, const std::vector<scenario::Round>& rounds,
                                const ExecutorOptions& options) {
  dynamics::Plant plant(scenario);
  scenario::Trajectory trajectory;
  trajectory.dt = plant.dt();
  trajectory.seed = scenario.simulation.seed;
  for (int i = 0; i < plant.num_agents(); ++i) trajectory.effort_limits.push_back(plant.effort_limits(i));
  scenario::DiscreteState state = scenario.initial_state();
  for (size_t k = 0; k < rounds.size(); ++k) {
    const RoundOutcome outcome = execute_round(plant, state, rounds[k], static_cast<int>(k), options, trajectory.samples);
    scenario::RoundRecord record;
    record.index = static_cast<int>(k);
    record.actions = rounds[k];
    record.status = outcome.status;
    record.detail = outcome.detail;
    record.t_start = outcome.t_start;
    record.t_end = outcome.t_end;
    record.wall_time = outcome.wall_time;
    record.saturated_steps = outcome.saturated_steps;
    record.time_to_goal = outcome.time_to_goal;
    record.escapes = outcome.escapes;
    record.sub_rounds = outcome.sub_rounds;
    trajectory.rounds.push_back(std::move(record));
    if (options.on_round_end) options.on_round_end(trajectory.rounds.back());
    if (!round_succeeded(outcome.status)) break;
    state = scenario.apply(state, rounds[k]);
  }
  trajectory.closing_force_limit = plant.closing_force_limit();  // the verifier's closed-chain bound
  trajectory.closing_pivot_reach = plant.closing_pivot_reach();
  return trajectory;
}

}  // namespace ferry::navfn
