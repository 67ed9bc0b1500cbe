# The smallest campaign: one agent on a ring of three regions, one round to a random region per seed.
# Used by the tests (a few seconds in all).
name: tiny
generator:
  layout: {shape: ring, regions: 3, radius: 1.0, spacing: 1.2}
  agents: {count: 1, model: ../models/paper_agent.urdf, park: [-0.17, 0.0, 1.5707963267948966]}
  goals: permutation
set:
  simulation.max_round_time: 30
seeds: {from: 1, to: 3}
keep: failures
limits: {time: 120, memory: 4096}
