name: grid
scene: base.yaml
vary:
  params.D: [0.1, 0.2, 0.3]
  params.P0: [0.1, 0.5]
labels: {params.D: [low, mid, high]}
plot: {species: large, rows: params.D, columns: params.P0}
