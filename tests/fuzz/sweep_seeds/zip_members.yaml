name: zipped
scene: base.yaml
vary:
  params.C: [2, 4]
  grid.nz: [8, 16]
combine: zip
members:
  - {name: slow, set: {params.C: 8, solver.method: heun, solver.dt: 0.001}}
  - {set: {initial.phi: [0.3, 0.7]}}
