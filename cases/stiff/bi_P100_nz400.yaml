# Stiff case (high confining pressure, what imex and bdf are for): the
# confining pressure makes the pressure diffusion dominate, (P0 + 1 - z)/C up
# to 50.5; heun would need dt ~ dz^2 C / (2 (D + P0 + 1)). Bi-disperse,
# sharply layered: large grains below small ones (inverted).
name: stiff_bi_P100_nz400
species:
  sizes: [1.5, 1.0]
  names: [large, small]
flux: {segregation: pairwise, pressure: total}
params: {C: 2, D: 0.1, P0: 100}
grid: {nz: 400}
initial:
  layers:
    - {top: 0.5, phi: [1, 0]}
    - {top: 1, phi: [0, 1]}
time: {t_end: 0.5, output_dt: 0.05}
solver: {method: imex, rtol: 1e-6, atol: 1e-9, local_speed: field}
output: {dir: out/stiff/bi_P100_nz400}
