# The paper's second experiment (Sec. 5, Figs. 3-4) written with only what a newcomer knows: names,
# regions, models, starts, labels and tasks. No agent gives `park` or `carry` and the object gives no
# `spot`: Ferry derives them (docs/scenario.md, "Derived configurations"); `ferry check --explain`
# prints the values it uses.
name: derived-configurations
workspace: {center: [0, 0, 0], radius: 6.0}
regions:
  - {name: pi1, center: [-2, -3, 0.2], radius: 1.0}
  - {name: pi2, center: [2, 3, 0.2], radius: 1.0}
# As in paper_sec5_ltl.yaml, the paper's regions lie beyond its own condition |p_k - p_0| < r_0 - 3 r_k.
checks: {region_workspace_clearance: false}
agents:
  - name: a1
    model: ../models/paper_agent.urdf
    start: pi1
    labels: {pi1: [red], pi2: [blue]}
    task: "G F (red & F blue)"
  - name: a2
    model: ../models/paper_agent.urdf
    start: pi2
    labels: {pi1: [green], pi2: [yellow]}
    task: "G F (green & F yellow)"
objects:
  - name: o1
    model: ../models/cube_0.1.urdf
    start: pi1
    labels: {pi1: [goal1], pi2: [goal2]}
    task: "G F (goal1 & F goal2)"
# Samples every 2 ms, as the bundled scenarios do: strict verification proves each interval between
# samples from the URDF's joint-acceleration bound, which does not settle over 10 ms
# (docs/verification.md §4).
simulation: {dt: 0.001, max_round_time: 60, sample_period: 0.002, epsilon: 0.01}
