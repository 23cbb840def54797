# The base scene of cases/thesis/batch.yaml (thesis sections 4.4-4.5,
# Tables 4.1/4.2): ten species listed largest first as the thesis numbers
# them (s1 the largest, s10 the dust), phi = 0.1 each, t in [0, 2.4] with heun
# at dt = 0.001, nz = 20, the thesis' pressure form (the dust is the species
# not evolved). The sweep replaces species and params per member.
name: thesis_batch_base
species:
  sizes: [1.6, 1.575, 1.55, 1.525, 1.5, 1.475, 1.45, 1.425, 1.4, 1]
  law: {alpha: 0.2, s0: 4}
flux: {segregation: pairwise, pressure: thesis}
params: {C: 2, D: 0.1, P0: 0.1}
grid: {nz: 20}
initial:
  phi: [0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1]
time: {t_end: 2.4, output_dt: 0.01}
solver: {method: heun, dt: 0.001, local_speed: eigen}
# what section 4.5 asks of each member, at every output and reduced in
# summary.json and sweep.csv (final, min, max, t_min, t_max, t90): the dust
# in the lowest and the highest cell, and the height of the coarsest class
observe:
  - {name: dust_base, kind: phi, species: s10, z: 0}
  - {name: dust_top, kind: phi, species: s10, z: 1}
  - {name: coarse_height, kind: centroid, species: s1}
