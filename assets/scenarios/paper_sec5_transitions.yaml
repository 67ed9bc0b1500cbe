# Verginis & Dimarogonas (IFAC 2017), Sec. 5, first experiment (Fig. 2): three simultaneous actions
# under the control law (6): a1 transports o1 from pi1 to pi2 while a2 goes from pi2 to pi1 and a3
# from pi3 to pi4. All three paths cross near the origin.
name: paper-sec5-transitions
workspace: {center: [0, 0, 0], radius: 10.0}
regions:
  - {name: pi1, center: [-4, -4.5, 0.2], radius: 1.0}
  - {name: pi2, center: [4, 4.5, 0.2], radius: 1.0}
  - {name: pi3, center: [6, -4, 0.2], radius: 1.0}
  - {name: pi4, center: [-6, 4, 0.2], radius: 1.0}
# The paper's own regions pi3 and pi4 lie 7.21 m from the workspace centre, beyond its partition
# condition |p_k - p_0| < r_0 - 3 r_k = 7 m (Sec. 3). We keep the paper's numbers and relax only
# that condition; every region still lies inside the workspace and the pairwise condition holds.
checks: {region_workspace_clearance: false}
agents:
  - name: a1
    model: ../models/paper_agent.urdf
    start: pi1
    park: [-0.17, 0.0, 1.5707963267948966]
    carry: [-0.17, 0.0, -0.9038499822912326]
  - name: a2
    model: ../models/paper_agent.urdf
    start: pi2
    park: [-0.17, 0.0, 1.5707963267948966]
    carry: [-0.17, 0.0, -0.9038499822912326]
  - name: a3
    model: ../models/paper_agent.urdf
    start: pi3
    park: [-0.17, 0.0, 1.5707963267948966]
    carry: [-0.17, 0.0, -0.9038499822912326]
objects:
  - name: o1
    model: ../models/cube_0.1.urdf
    start: pi1
    spot: [0.3465063509461096, 0.0, 0.05]
grasped: {a1: o1}
rounds:
  - {a1: {transport: o1, to: pi2}, a2: {goto: pi1}, a3: {goto: pi4}}
control: {kappa: 7, k: 30, d: 10}
# Samples every 2 ms: strict verification proves each interval between samples from the URDF's joint
# acceleration bound, which does not settle over 10 ms (docs/verification.md §4).
simulation: {dt: 0.001, max_round_time: 120, sample_period: 0.002, epsilon: 0.01}
seed: 1
