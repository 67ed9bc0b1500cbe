# Two cooperative groups at once (beyond the paper; docs/control.md, "Two groups at once"): four
# agents and two 1 m bars that each take two carriers (carriers: 2), on a ring of six regions that
# each take two agents (capacity: 2). Both bars get a random recurrence G F (x & F y), so most rounds
# move both groups. The transports are long (the ring's radius is 8 m) and slow near their goals, so
# rounds get 240 s. 4 seeds: 4 of 4 pass strict verification (0 violations, 0 unproven) since the
# executor samples every step while motion is fast (dense sampling); see docs/control.md.
name: coop_two_bars
generator:
  layout: {shape: ring, regions: 6, radius: 1.6, spacing: 1.25, capacity: 2}
  agents:
    count: 4
    model: ../models/paper_agent.urdf
    park: [[-0.9, 0.7, 1.5707963267948966], [-0.9, -0.7, 1.5707963267948966], [-0.9, 0.0, 1.5707963267948966], [1.0, 0.0, 1.5707963267948966]]
    carry: [-0.17, 0.0, -0.9038499822912326]
  objects: {count: 2, model: ../models/bar_1.0_along_y.urdf, spot: [0.3, 0.0, 0.08], carriers: 2}
  object_tasks: recurrence
set: {simulation.max_round_time: 240}
seeds: {from: 1, to: 4}
keep: failures
limits: {time: 900, memory: 4096}
