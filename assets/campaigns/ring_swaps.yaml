# The ring-swap family: N = 2 … 8 agents at random distinct regions of a ring of eight, each moving
# to the next region along the ring in one round (with N = 8 every region changes hands at once);
# the first two agents carry a cube each. Five seeds per team size: 35 instances, about 80 s on two
# cores (not run by the tests).
name: ring-swaps
generator:
  layout: {shape: ring, regions: 8, radius: 1.0, spacing: 1.3}
  agents:
    count: 2
    model: ../models/paper_agent.urdf
    park: [-0.17, 0.0, 1.5707963267948966]
    carry: [-0.17, 0.0, -0.9038499822912326]
  objects: {count: 2, model: ../models/cube_0.1.urdf, spot: [0.3465063509461096, 0.0, 0.05]}
  grasped: 2
  goals: rotate
sweep:
  generator.agents.count: {from: 2, to: 8, step: 1}
seeds: {from: 1, to: 5}
set:
  simulation.max_round_time: 120
keep: failures
limits: {time: 1200, memory: 4096}
