# Thesis section 4.3, Fig. 4.2: bi-disperse parity case (1D column; the
# thesis ran nx = 10 columns of an x-uniform state, which equal this column).
# Sizes [1.5, 1.0] under eq. 4.1 give B = 0.625. The thesis' own pressure
# form; --set flux.pressure=total for the corrected one (model.md section 3).
name: thesis_parity_bi
species:
  sizes: [1.5, 1.0]
  names: [large, small]
flux: {segregation: pairwise, pressure: thesis}
params: {C: 2, D: 0.2, P0: 0.5}
grid: {nz: 20}
initial: {phi: [0.5, 0.5]}
time: {t_end: 5, output_dt: 0.01}
solver: {method: heun, dt: 0.001, local_speed: eigen}
output: {dir: out/thesis/parity_bi}
