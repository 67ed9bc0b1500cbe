// Steps per second of the dynamics plant (dt = 1 ms, Bullet multibodies in double precision):
// the Fig. 2 scene (3 agents, a1 holding o1 as a fixed link of its multibody;
// assets/scenarios/paper_sec5_transitions.yaml) and the same scene grown to 8 agents. Each step applies
// gravity compensation to every agent, as the control law (6) does; "StepOnly" keeps the torques fixed
// to time Bullet alone. In the initial state o1 rests on the ground while held (box–plane contact rows
// for the solver); "Lifted" raises a1's arm to θ = 0.15 rad, the carrying pose of the Fig. 2 transport,
// where nothing touches. The argument is the solver's iteration count (the plant's default is 20; it
// matters only while something touches). Rate = items_per_second.
// "CooperativeGroup" is the scene of the cooperative round of assets/scenarios/coop_transport.yaml
// (issue 19): a1 and a2 hold the 1 m bar as one closed chain (a1 attaches it, a2's grasp closes the
// chain with a btMultiBodyFixedConstraint) and a3 holds the box, every arm at θ = 0 (both objects in
// the air), each holder's torques those of the held pose, fixed: Bullet's own step in that scene.
#include <benchmark/benchmark.h>

#include <cmath>
#include <optional>
#include <vector>

#include "dynamics/cooperative_group.h"
#include "dynamics/plant.h"
#include "scenario/scenario.h"

namespace {

using ferry::dynamics::Plant;
using ferry::scenario::Scenario;

Scenario fig2_scene() { return ferry::scenario::load_scenario(FERRY_ASSETS_DIR "/scenarios/paper_sec5_transitions.yaml"); }

// The Fig. 2 scene with agents added, each parked alone in a new 1 m region on a 4 m ring around
// the origin (a1 keeps o1).
Scenario scene_with_agents(int num_agents) {
  Scenario scenario = fig2_scene();
  const ferry::scenario::Agent model = scenario.agents[1];
  for (int i = static_cast<int>(scenario.agents.size()); i < num_agents; ++i) {
    const double angle = 2 * M_PI * i / num_agents;
    ferry::scenario::Region region;
    region.name = "ring" + std::to_string(i);
    region.ball = ferry::geometry::Ball(ferry::geometry::Vec3(4 * std::cos(angle), 4 * std::sin(angle), 0.2), 1.0);
    scenario.regions.push_back(region);
    ferry::scenario::Agent agent = model;
    agent.name = "a" + std::to_string(i + 1);
    agent.start_region = static_cast<int>(scenario.regions.size()) - 1;
    scenario.agents.push_back(agent);
    scenario.initial_grasp.push_back(-1);
    scenario.grasp_transform.push_back(scenario.grasp_transform[1]);
  }
  return scenario;
}

// state.range(0): constraint/contact solver iterations (PlantOptions::solver_iterations).
void run_steps(benchmark::State& state, const Scenario& scenario, bool gravity_compensation, bool lifted = false) {
  ferry::dynamics::PlantOptions options;
  options.solver_iterations = static_cast<int>(state.range(0));
  Plant plant(scenario, options);
  if (lifted) {
    Eigen::VectorXd q = plant.q(0);
    q[2] = 0.15;
    plant.set_agent_state(0, q, Eigen::VectorXd::Zero(q.size()));
  }
  for (int i = 0; i < plant.num_agents(); ++i) plant.set_torques(i, plant.gravity_compensation(i));
  for (auto _ : state) {
    if (gravity_compensation) {
      for (int i = 0; i < plant.num_agents(); ++i) plant.set_torques(i, plant.gravity_compensation(i));
    }
    plant.step();
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["agents"] = plant.num_agents();
}

void BM_Fig2Scene(benchmark::State& state) { run_steps(state, fig2_scene(), true); }
void BM_Fig2Scene_StepOnly(benchmark::State& state) { run_steps(state, fig2_scene(), false); }
void BM_Fig2Scene_Lifted(benchmark::State& state) { run_steps(state, fig2_scene(), true, true); }
void BM_EightAgents(benchmark::State& state) { run_steps(state, scene_with_agents(8), true); }
void BM_EightAgents_StepOnly(benchmark::State& state) { run_steps(state, scene_with_agents(8), false); }

// a1 and a2 1 m apart along y in bay_a with parallel arms at θ = 0 (their θ axes one line), the bar
// across their end-effector origins, the group formed there (state.range(1) = 1), or (0) a1 holding
// the bar alone with a2's arm where it would close the chain, its collisions with the bar ignored as
// a closed grasp's are: the difference is the closing constraint's cost. a3 holds the box.
void BM_CooperativeGroup(benchmark::State& state) {
  ferry::dynamics::PlantOptions options;
  options.solver_iterations = static_cast<int>(state.range(0));
  const bool closed = state.range(1) != 0;
  Plant plant(ferry::scenario::load_scenario(FERRY_ASSETS_DIR "/scenarios/coop_transport.yaml"), options);
  const int bar = plant.scenario().object_index("bar"), box = plant.scenario().object_index("box");
  const auto end_effector_origin = [&](int agent) {
    const ferry::geometry::KinematicChain& chain = *plant.scenario().agents[agent].chain;
    return ferry::geometry::Vec3(chain.link_poses(plant.q(agent))[chain.end_effector_link()].translation());
  };
  const Eigen::VectorXd q1 = plant.q(0), q2 = plant.q(1);
  const double x = q1[0], y = (q1[1] + q2[1]) / 2;
  plant.set_agent_state(0, Eigen::Vector3d(x, y + 0.5, 0), Eigen::Vector3d::Zero());
  plant.set_agent_state(1, Eigen::Vector3d(x, y - 0.5, 0), Eigen::Vector3d::Zero());
  ferry::geometry::Pose X_WO = ferry::geometry::Pose::Identity();  // the bar's long axis is its frame's y
  X_WO.translation() = (end_effector_origin(0) + end_effector_origin(1)) / 2;
  plant.set_object_pose(bar, X_WO);
  std::optional<ferry::dynamics::CooperativeGroup> group;
  if (closed) {
    group.emplace(plant, std::vector<int>{0, 1}, bar);
  } else {
    plant.attach(0, bar);
    plant.ignore_collisions(1, bar, true);
  }
  // a3 holds the box at its end-effector origin, its arm at θ = 0 too.
  Eigen::VectorXd q3 = plant.q(2);
  q3[2] = 0;
  plant.set_agent_state(2, q3, Eigen::VectorXd::Zero(q3.size()));
  ferry::geometry::Pose X_WB = ferry::geometry::Pose::Identity();
  X_WB.translation() = end_effector_origin(2);
  plant.set_object_pose(box, X_WB);
  plant.attach(2, box);
  // The torques of the held pose, fixed (everything stays at rest), so that only Bullet is timed.
  const std::vector<Eigen::VectorXd> torques =
      closed ? group->gravity_compensation() : std::vector<Eigen::VectorXd>{plant.gravity_compensation(0), plant.gravity_compensation(1)};
  plant.set_torques(0, torques[0]);
  plant.set_torques(1, torques[1]);
  plant.set_torques(2, plant.gravity_compensation(2));
  for (auto _ : state) plant.step();
  state.SetItemsProcessed(state.iterations());
  if (closed) state.counters["grasp_error_m"] = group->grasp_error(1).first;
  state.counters["contacts"] = static_cast<double>(plant.contacts().size());  // besides objects on the ground
  state.counters["bar_z"] = plant.object_pose(bar).translation().z();  // 0.08 when it lies on the ground
}

BENCHMARK(BM_Fig2Scene)->Arg(20)->Arg(10);
BENCHMARK(BM_CooperativeGroup)->Args({20, 1})->Args({10, 1})->Args({5, 1})->Args({1, 1})->Args({20, 0});
BENCHMARK(BM_Fig2Scene_StepOnly)->Arg(20);
BENCHMARK(BM_Fig2Scene_Lifted)->Arg(20);
BENCHMARK(BM_EightAgents)->Arg(20)->Arg(10);
BENCHMARK(BM_EightAgents_StepOnly)->Arg(20);

}  // namespace
