# A 500 kg cube: holding it, the arm joint needs about 1060 N m against gravity, beyond its 100 N m
# effort limit; the run would saturate the torque and time out.
name: paper-sec5-ltl
workspace: {center: [0, 0, 0], radius: 6.0}
regions:
  - {name: pi1, center: [-2, -3, 0.2], radius: 1.0}
  - {name: pi2, center: [2, 3, 0.2], radius: 1.0}
# The paper's regions lie 3.61 m from the workspace centre, beyond its own partition condition
# |p_k - p_0| < r_0 - 3 r_k = 3 m (Sec. 3). We keep the paper's numbers and relax only that condition.
checks: {region_workspace_clearance: false}
agents:
  - name: a1
    model: ../../assets/models/paper_agent.urdf
    start: pi1
    park: [-0.17, 0.0, 1.5707963267948966]
    carry: [-0.17, 0.0, -0.9038499822912326]
    labels: {pi1: [red], pi2: [blue]}
    task: "G F (red & F blue)"
  - name: a2
    model: ../../assets/models/paper_agent.urdf
    start: pi2
    park: [-0.17, 0.0, 1.5707963267948966]
    carry: [-0.17, 0.0, -0.9038499822912326]
    labels: {pi1: [green], pi2: [yellow]}
    task: "G F (green & F yellow)"
objects:
  - name: o1
    model: object_heavy.urdf
    start: pi1
    spot: [0.3465063509461096, 0.0, 0.05]
    labels: {pi1: [goal1], pi2: [goal2]}
    task: "G F (goal1 & F goal2)"
grasped: {}
control: {kappa: 7, k: 30, d: 10}
simulation: {dt: 0.001, max_round_time: 60, sample_period: 0.01, epsilon: 0.01}
seed: 1
