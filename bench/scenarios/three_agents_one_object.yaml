name: three-one-four
workspace: {center: [0, 0, 0], radius: 7.0}
regions:
  - {name: pi1, center: [3.5, 0, 0.2], radius: 1.0}
  - {name: pi2, center: [0, 3.5, 0.2], radius: 1.0}
  - {name: pi3, center: [-3.5, 0, 0.2], radius: 1.0}
  - {name: pi4, center: [0, -3.5, 0.2], radius: 1.0}
agents:
  - {name: a1, model: ../../assets/models/paper_agent.urdf, start: pi1, labels: {pi1: [a1home], pi3: [a1far]}, task: "G F (a1far & F a1home)"}
  - {name: a2, model: ../../assets/models/paper_agent.urdf, start: pi2, labels: {pi2: [a2home]}, task: "G F a2home"}
  - {name: a3, model: ../../assets/models/paper_agent.urdf, start: pi3, labels: {pi3: [a3home]}, task: "G F a3home"}
objects:
  - {name: o1, model: ../../assets/models/cube_0.1.urdf, start: pi4, labels: {pi4: [goal1], pi2: [goal2]}, task: "G F (goal1 & F goal2)"}
simulation: {dt: 0.001, max_round_time: 60, sample_period: 0.002, epsilon: 0.01}
