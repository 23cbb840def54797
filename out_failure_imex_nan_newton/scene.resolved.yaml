name: fail
species:
  sizes: [1.5, 1.2, 1.0]
  names: [s1, s2, s3]
  law:
    alpha: 0.2
    s0: 4
params:
  C: 2
  D: 0.2
  P0: 0.5
grid:
  nz: 10
initial:
  phi: [0.3, 0.3, 0.4]
time:
  t_end: 1
  output_dt: 0.01
solver:
  dt: 0.001
  method: imex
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
  dir: out_failure_imex_nan_newton
  format: csv
flux:
  segregation: pairwise
  pressure: total
velocity:
  profile: none
  U: 1
  beta: 1.0816
  T: 1
