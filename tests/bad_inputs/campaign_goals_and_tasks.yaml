name: both
generator:
  layout: {shape: grid, rows: 2, columns: 2}
  agents: {count: 2, model: ../../assets/models/paper_agent.urdf, park: [-0.17, 0.0, 1.5707963267948966]}
  goals: permutation
  tasks: recurrence
