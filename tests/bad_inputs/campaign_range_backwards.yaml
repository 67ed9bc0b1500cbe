name: backwards
base: ../../assets/scenarios/paper_sec5_transitions.yaml
sweep:
  simulation.dt: {from: 0.01, to: 0.001, step: 0.001}
