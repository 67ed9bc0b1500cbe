name: negative-gain
base: ../../assets/scenarios/paper_sec5_transitions.yaml
sweep:
  control.k: [30, -1]
