# Fragments shared equally among the finer classes (family: uniform): the
# coarse class's broken volume goes a third each to medium, fine and dust.
name: fragments_uniform
species:
  sizes: [2.0, 1.6, 1.3, 1.0]
  names: [coarse, medium, fine, dust]
flux: {segregation: pairwise, pressure: total}
params: {C: 2, D: 0.05, P0: 1.0}
grid: {nz: 20}
initial: {phi: [0.4, 0.3, 0.2, 0.1]}
time: {t_end: 1, output_dt: 0.1}
solver: {method: imex}
breakage:
  fragments: {family: uniform}
  events:
    - {at: [0.1], from: [coarse], fraction: 0.1}
output: {dir: out/laws/fragments_uniform}
