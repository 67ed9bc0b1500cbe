name: three-two-five
workspace: {center: [0, 0, 0], radius: 8.0}
regions:
  - {name: pi1, center: [4.0, 0.0, 0.2], radius: 1.0}
  - {name: pi2, center: [1.236, 3.804, 0.2], radius: 1.0}
  - {name: pi3, center: [-3.236, 2.351, 0.2], radius: 1.0}
  - {name: pi4, center: [-3.236, -2.351, 0.2], radius: 1.0}
  - {name: pi5, center: [1.236, -3.804, 0.2], radius: 1.0}
agents:
  - {name: a1, model: ../../assets/models/paper_agent.urdf, start: pi1, labels: {pi1: [a1home], pi3: [a1far]}, task: "G F (a1far & F a1home)"}
  - {name: a2, model: ../../assets/models/paper_agent.urdf, start: pi2, labels: {pi2: [a2home]}, task: "G F a2home"}
  - {name: a3, model: ../../assets/models/paper_agent.urdf, start: pi4, labels: {pi4: [a3home]}, task: "G F a3home"}
objects:
  - {name: o1, model: ../../assets/models/cube_0.1.urdf, start: pi1, labels: {pi1: [goal1], pi5: [goal2]}, task: "F goal2"}
  - {name: o2, model: ../../assets/models/cube_0.1.urdf, start: pi2, labels: {pi2: [goal3], pi3: [goal4]}, task: "F goal4"}
simulation: {dt: 0.001, max_round_time: 60, sample_period: 0.002, epsilon: 0.01}
