name: typo
base: ../../assets/scenarios/paper_sec5_transitions.yaml
seeds: [1, 2]
sweeps:
  control.kappa: [5, 7]
