name: bad-path
base: ../../assets/scenarios/paper_sec5_transitions.yaml
sweep:
  control.kapa: [5, 7]
