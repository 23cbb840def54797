# A stress partition of one's own: F = phi (1 + Bphi) d, the thesis' eq. 2.15
# weighted by grain size, normalised over the species (f = F / sum F). For
# sizes [2, 1], B 0.5 and phi = [0.3, 0.7]: F = [0.3 x 1.35 x 2, 0.7 x 0.85 x 1]
# = [0.81, 0.595], so the coarse grains carry f = 0.81/1.405 = 0.5765 of the
# overburden (0.405 under eq. 2.15).
name: stress_partition_expression
species: {sizes: [2, 1], names: [large, small], B: [[0, 0.5], [-0.5, 0]]}
flux: {pressure: total, stress_partition: {expression: "phi*(1 + Bphi)*d"}}
params: {C: 2, D: 0.1, P0: 0.2}
grid: {nz: 20}
initial: {layers: [{top: 0.5, phi: [0.8, 0.2]}, {top: 1, phi: [0.2, 0.8]}]}
time: {t_end: 2, output_dt: 0.1}
solver: {method: imex}
output: {dir: out/laws/stress_partition_expression}
