# The bundled small campaign (README, docs/campaigns.md): teams of 1 to 4 agents on a ring of four
# regions; the first agent starts holding the cube; one round in which every agent goes to a random
# distinct region (the holder carries the cube there), six seeds per team size. 24 instances, under
# a minute on two cores.
name: small
generator:
  layout: {shape: ring, regions: 4, radius: 1.0, spacing: 1.2}
  agents:
    count: 2
    model: ../models/paper_agent.urdf
    park: [-0.17, 0.0, 1.5707963267948966]
    carry: [-0.17, 0.0, -0.9038499822912326]
  objects: {count: 1, model: ../models/cube_0.1.urdf, spot: [0.3465063509461096, 0.0, 0.05]}
  grasped: 1
  goals: permutation
sweep:
  generator.agents.count: [1, 2, 3, 4]
seeds: {from: 1, to: 6}
set:
  simulation.max_round_time: 60
keep: failures
limits: {time: 300, memory: 4096}
