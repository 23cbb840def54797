# Thesis sections 4.4-4.5, Tables 4.1/4.2: Small grain rich distribution,
# sizes [1, linspace(1.4, 1.6, 9)], D = 0.1, P0 = 0.2, phi = 0.1 each,
# t in [0, 2.4] in 2400 steps. The thesis' pressure form (drop-last);
# --set flux.pressure=total for the corrected, order-independent one.
name: ten_small_rich_D0.1_P0.2
species:
  sizes: [1, 1.4, 1.425, 1.45, 1.475, 1.5, 1.525, 1.55, 1.575, 1.6]
  law: {alpha: 0.2, s0: 4}
flux: {segregation: pairwise, pressure: thesis}
params: {C: 2, D: 0.1, P0: 0.2}
grid: {nz: 20}
initial:
  phi: [0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1]
time: {t_end: 2.4, output_dt: 0.01}
solver: {method: heun, dt: 0.001, local_speed: eigen}
output: {dir: out/thesis/ten_small_rich_D0.1_P0.2}
