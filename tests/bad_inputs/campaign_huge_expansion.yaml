name: huge
base: ../../assets/scenarios/paper_sec5_transitions.yaml
sweep:
  control.kappa: {from: 1, to: 1000, step: 1}
  control.k: {from: 1, to: 1000, step: 1}
