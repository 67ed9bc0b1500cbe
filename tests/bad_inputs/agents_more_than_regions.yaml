# Three agents in two regions: Def. 7 (i) allows one agent per region, checked before any model loads.
name: three-agents-two-regions
workspace: {center: [0, 0, 0], radius: 6.0}
regions:
  - {name: pi1, center: [-2, -3, 0.2], radius: 1.0}
  - {name: pi2, center: [2, 3, 0.2], radius: 1.0}
checks: {region_workspace_clearance: false}
agents:
  - {name: a1, model: no_such_model.urdf, start: pi1, park: [0, 0, 0]}
  - {name: a2, model: no_such_model.urdf, start: pi2, park: [0, 0, 0]}
  - {name: a3, model: no_such_model.urdf, start: pi2, park: [0, 0, 0]}
