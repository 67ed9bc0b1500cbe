# Cooperative transportation (beyond the paper; docs/scenario.md, "Cooperative objects"): three
# agents, a 1 m bar that takes two carriers and a 0.1 m cube that takes one, four regions. The bar
# must shuttle between bay_a and bay_b forever, which only a1 and a2 together can do (the two bays
# take two agents each), while a third agent shuttles the cube between cell_c and cell_d.
# `ferry run` executes it (the group's navigation function, docs/control.md "Cooperative groups")
# and `ferry demo` runs it after the two paper experiments.
name: coop-transport
workspace: {center: [0, 0, 0], radius: 11.0}
regions:
  - {name: bay_a, center: [-4, -4, 0.2], radius: 1.6, capacity: 2}
  - {name: bay_b, center: [4, 4, 0.2], radius: 1.6, capacity: 2}
  - {name: cell_c, center: [4, -4, 0.2], radius: 1.6}
  - {name: cell_d, center: [-4, 4, 0.2], radius: 1.6}
agents:
  - name: a1
    model: ../models/paper_agent.urdf
    start: bay_a
    park: [-0.9, 0.7, 1.5707963267948966]
    carry: [-0.17, 0.0, -0.9038499822912326]
  - name: a2
    model: ../models/paper_agent.urdf
    start: bay_a
    park: [-0.9, -0.7, 1.5707963267948966]
    carry: [-0.17, 0.0, -0.9038499822912326]
  - name: a3
    model: ../models/paper_agent.urdf
    start: cell_c
    park: [-0.9, 0.0, 1.5707963267948966]
    carry: [-0.17, 0.0, -0.9038499822912326]
objects:
  - name: bar
    model: ../models/bar_1.0_along_y.urdf
    start: bay_a
    carriers: 2
    spot: [0.3, 0.0, 0.08]
    labels: {bay_a: [bar_a], bay_b: [bar_b]}
    task: "G F (bar_a & F bar_b)"
  - name: box
    model: ../models/cube_0.1.urdf
    start: cell_c
    spot: [0.3465063509461096, 0.0, 0.05]
    labels: {cell_c: [box_c], cell_d: [box_d]}
    task: "G F (box_c & F box_d)"
grasped: {}
control: {kappa: 7, k: 30, d: 10}
simulation: {dt: 0.001, max_round_time: 60, sample_period: 0.002, epsilon: 0.01}
seed: 1
