# Cooperative transportation over generated rings (beyond the paper; docs/campaigns.md, "Cooperative
# objects"): two agents and a 1 m bar that only both together can carry (carriers: 2), on rings of
# four and of five regions that each take two agents (capacity: 2). Agents and the bar start in
# random distinct regions; the bar's task is a random recurrence G F (x & F y) over two regions other
# than its start, so every instance needs the joint grasp, cooperative transports and the joint
# release. 2 ring sizes x 25 seeds = 50 instances.
name: coop_ring
generator:
  layout: {shape: ring, regions: 4, radius: 1.6, spacing: 1.25, capacity: 2}
  agents:
    count: 2
    model: ../models/paper_agent.urdf
    park: [[-0.9, 0.7, 1.5707963267948966], [-0.9, -0.7, 1.5707963267948966]]
    carry: [-0.17, 0.0, -0.9038499822912326]
  objects: {count: 1, model: ../models/bar_1.0.urdf, spot: [0.3, -0.95, 0.04], carriers: 2}
  object_tasks: recurrence
sweep:
  generator.layout.regions: [4, 5]
seeds: {from: 1, to: 25}
keep: failures
limits: {time: 600, memory: 4096}
