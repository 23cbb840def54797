# Stiff case (high confining pressure, what imex and bdf are for): the thesis'
# 'realistic' 10-species sizes under a confining pressure P0 = 100; sharply
# layered: the five largest classes below, the five smallest above (inverted).
name: stiff_ten_P100_nz400
species:
  sizes: [1, 1.2, 1.275, 1.35, 1.425, 1.5, 1.575, 1.65, 1.725, 1.8]
  law: {alpha: 0.2, s0: 4}
flux: {segregation: pairwise, pressure: total}
params: {C: 2, D: 0.1, P0: 100}
grid: {nz: 400}
initial:
  layers:
    - {top: 0.5, phi: [0, 0, 0, 0, 0, 0.2, 0.2, 0.2, 0.2, 0.2]}
    - {top: 1, phi: [0.2, 0.2, 0.2, 0.2, 0.2, 0, 0, 0, 0, 0]}
time: {t_end: 0.5, output_dt: 0.05}
solver: {method: imex, rtol: 1e-6, atol: 1e-9, local_speed: field}
output: {dir: out/stiff/ten_P100_nz400}
