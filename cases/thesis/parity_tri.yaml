# Thesis section 4.3, Fig. 4.4: tri-disperse parity case with the explicit
# matrix B_LS = 0.625, B_LM = 0.378125, B_MS = 0.3136 (sizes 1.5, 1.2, 1.0
# under eq. 4.1), phi = 1/3 each.
name: thesis_parity_tri
species:
  sizes: [1.5, 1.2, 1.0]
  names: [L, M, S]
  B: [[0, 0.378125, 0.625], [-0.378125, 0, 0.3136], [-0.625, -0.3136, 0]]
flux: {segregation: pairwise, pressure: thesis}
params: {C: 2, D: 0.2, P0: 0.5}
grid: {nz: 20}
initial: {phi: [0.3333333333333333, 0.3333333333333333, 0.3333333333333334]}
time: {t_end: 5, output_dt: 0.01}
solver: {method: heun, dt: 0.001, local_speed: eigen}
output: {dir: out/thesis/parity_tri}
