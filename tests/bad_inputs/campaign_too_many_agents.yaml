name: crowded
generator:
  layout: {shape: ring, regions: 3}
  agents: {count: 4, model: ../../assets/models/paper_agent.urdf, park: [-0.17, 0.0, 1.5707963267948966]}
  goals: permutation
