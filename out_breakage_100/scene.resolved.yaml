name: brk
species:
  sizes: [1.5, 1.2, 1.0]
  names: [L, M, S]
  law:
    alpha: 0.2
    s0: 4
params:
  C: 2
  D: 0.2
  P0: 0.5
grid:
  nz: 16
initial:
  layers:
  - top: 0.5
    phi: [0.5, 0.3, 0.2]
  - top: 1
    phi: [0.2, 0.3, 0.5]
time:
  t_end: 1
  output_dt: 0.05
solver:
  method: heun
  dt: 0.001
  rtol: 1e-6
  atol: 1e-9
  local_speed: eigen
  erk_table: dormand_prince
  imex_table: ark324
  predictor: 0
  bdf_max_order: 5
  lsetup_frequency: 0
  phi_tol: 1e-6
  max_steps: 10000000
output:
  dir: out_breakage_100
  format: csv
breakage:
  fragments:
    to: S
  events:
  - every: 0.01
    from: [L, M]
    fraction: [0.01, 0.02]
flux:
  segregation: pairwise
  pressure: total
velocity:
  profile: none
  U: 1
  beta: 1.0816
  T: 1
