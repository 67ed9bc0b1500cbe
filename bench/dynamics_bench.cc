// Steps per second of the dynamics plant (dt = 1 ms, Bullet multibodies in double precision):
// the Fig. 2 scene (3 agents, a1 holding o1 as a fixed link of its multibody;
// assets/scenarios/paper_sec5_transitions.yaml) and the same scene grown to 8 agents. Each step applies
// gravity compensation to every agent, as the control law (6) does; "StepOnly" keeps the torques fixed
// to time Bullet alone. In the initial state o1 rests on the ground while held (box–plane contact rows
// for the solver); "Lifted" raises a1's arm to θ = 0.15 rad, the carrying pose of the Fig. 2 transport,
// where nothing touches. The argument is the solver's iteration count (the plant's default is 20; it
// matters only while something touches). Rate = items_per_second.
#include <benchmark/benchmark.h>

#include <cmath>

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

BENCHMARK(BM_Fig2Scene)->Arg(20)->Arg(10);
BENCHMARK(BM_Fig2Scene_StepOnly)->Arg(20);
BENCHMARK(BM_Fig2Scene_Lifted)->Arg(20);
BENCHMARK(BM_EightAgents)->Arg(20)->Arg(10);
BENCHMARK(BM_EightAgents_StepOnly)->Arg(20);

}  // namespace
