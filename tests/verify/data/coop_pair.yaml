# A cooperative group for the verifier's tests (tests/verify/cooperative_test.cc): two paper agents
# carry a 1 m bar (carriers: 2) from bay_a to bay_b, both of capacity 2: a joint grasp, a joint
# transport, a joint release. The trajectories are built synthetically (forward kinematics).
name: coop-pair
workspace: {center: [0, 0, 0], radius: 11.0}
regions:
  - {name: bay_a, center: [-4, -2, 0.2], radius: 1.6, capacity: 2}
  - {name: bay_b, center: [4, -2, 0.2], radius: 1.6, capacity: 2}
  - {name: cell_c, center: [0, 5, 0.2], radius: 1.6}
agents:
  - name: a1
    model: ../../../assets/models/paper_agent.urdf
    start: bay_a
    park: [-0.9, 0.7, 1.5707963267948966]
    carry: [-0.17, 0.0, -0.9038499822912326]
  - name: a2
    model: ../../../assets/models/paper_agent.urdf
    start: bay_a
    park: [-0.9, -0.7, 1.5707963267948966]
    carry: [-0.17, 0.0, -0.9038499822912326]
objects:
  - name: bar
    model: bar_along_y.urdf
    start: bay_a
    carriers: 2
    spot: [0.3, 0.0, 0.04]
rounds:
  - {a1: {grasp: bar}, a2: {grasp: bar}}
  - {a1: {transport: bar, to: bay_b}, a2: {transport: bar, to: bay_b}}
  - {a1: {release: bar}, a2: {release: bar}}
control: {kappa: 7, k: 30, d: 10}
simulation: {dt: 0.001, max_round_time: 60, sample_period: 0.002, epsilon: 0.01}
seed: 1
