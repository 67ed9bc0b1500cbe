# a1 gives no 'carry', so it is derived, but the cube's spot floats 0.9 m above the floor, beyond the
# arm's reach: the error must point at the agent and name the end-effector and the object's frame.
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
    model: ../../assets/models/paper_agent.urdf
    start: pi1
    park: [-0.17, 0.0, 1.56072912326]
  - name: a3
    model: ../../assets/models/paper_agent.urdf
    start: pi3
    park: [-0.17, 0.0, 1.5707963267948966]
    carry: [-0.17, 0.0, -0.9038499822912326]
objects:
  - name: o1
    model: ../../assets/models/cube_0.1.urdf
    start: pi1
    spot: [0.0, 0.0, 0.9]
grasped: {a1: o1}
rounds:
  - {a1: {transport: o1, to: pi2}, a2: {goto: pi1}, a3: {goto: pi4}}
control: {kappa: 7, k: 30, d: 10}
simulation: {dt: 0.001, max_round_time: 120, sample_period: 0.01, epsilon: 0.01}
seed: 1
