# Three carriers on the 1 m bar (two bays that take three agents): the third holder, at the middle of
# the bar's side, stands on the holder at its near end, so the group can never be formed.
name: coop-transport
workspace: {center: [0, 0, 0], radius: 11.0}
regions:
  - {name: bay_a, center: [-4, -4, 0.2], radius: 1.6, capacity: 3}
  - {name: bay_b, center: [4, 4, 0.2], radius: 1.6, capacity: 3}
  - {name: cell_c, center: [4, -4, 0.2], radius: 1.6}
  - {name: cell_d, center: [-4, 4, 0.2], radius: 1.6}
agents:
  - name: a1
    model: ../../assets/models/paper_agent.urdf
    start: bay_a
    park: [-0.9, 0.7, 1.5707963267948966]
    carry: [-0.17, 0.0, -0.9038499822912326]
  - name: a2
    model: ../../assets/models/paper_agent.urdf
    start: bay_a
    park: [-0.9, -0.7, 1.5707963267948966]
    carry: [-0.17, 0.0, -0.9038499822912326]
  - name: a3
    model: ../../assets/models/paper_agent.urdf
    start: cell_c
    park: [0.2, 0.95, 1.5707963267948966]
    carry: [-0.17, 0.0, -0.9038499822912326]
objects:
  - name: bar
    model: ../../assets/models/bar_1.0.urdf
    start: bay_a
    carriers: 3
    spot: [0.3, -0.95, 0.04]
    labels: {bay_a: [bar_a], bay_b: [bar_b]}
    task: "G F (bar_a & F bar_b)"
  - name: box
    model: ../../assets/models/cube_0.1.urdf
    start: cell_c
    spot: [0.3465063509461096, 0.0, 0.05]
    labels: {cell_c: [box_c], cell_d: [box_d]}
    task: "G F (box_c & F box_d)"
grasped: {}
control: {kappa: 7, k: 30, d: 10}
simulation: {dt: 0.001, max_round_time: 60, sample_period: 0.002, epsilon: 0.01}
seed: 1
