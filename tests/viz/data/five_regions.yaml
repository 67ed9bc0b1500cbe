# Five regions close together in a small workspace, with long label sets, written as a newcomer
# would (names, regions, models, starts, labels and rounds; park, carry and spot derived): the
# label placement of Figs. 2 and 4 (tests/viz/figures_test.cc) must keep every region's labels
# apart and off the workspace outline.
name: five-regions
workspace: {center: [0, 0, 0], radius: 5.6}
regions:
  - {name: dock, center: [0.000, 3.000, 0.2], radius: 0.8}
  - {name: shelf_west, center: [-2.853, 0.927, 0.2], radius: 0.8}
  - {name: bench_sw, center: [-1.763, -2.427, 0.2], radius: 0.8}
  - {name: bench_se, center: [1.763, -2.427, 0.2], radius: 0.8}
  - {name: shelf_east, center: [2.853, 0.927, 0.2], radius: 0.8}
agents:
  - name: a1
    model: ../../../assets/models/paper_agent.urdf
    start: dock
    labels: {dock: [a1_home, charging], shelf_west: [a1_pick_west], bench_sw: [a1_assembly_sw],
             bench_se: [a1_assembly_se], shelf_east: [a1_pick_east]}
  - name: a2
    model: ../../../assets/models/paper_agent.urdf
    start: bench_se
    labels: {dock: [a2_home], shelf_west: [a2_pick_west, inventory], bench_sw: [a2_assembly_sw],
             bench_se: [a2_assembly_se], shelf_east: [a2_pick_east]}
objects:
  - name: crate
    model: ../../../assets/models/cube_0.1.urdf
    start: shelf_west
    labels: {dock: [crate_shipped], shelf_west: [crate_stored], bench_sw: [crate_at_sw],
             bench_se: [crate_at_se], shelf_east: [crate_east]}
rounds:
  - {a1: {goto: shelf_west}, a2: {goto: shelf_east}}
  - {a1: {grasp: crate}}
