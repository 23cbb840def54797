# A fragment distribution of one's own (breakage.fragments.expression): a
# class receives in proportion to how much finer than the parent it is,
# g = d_parent - d. For the coarse class (d 2): 0.4 : 0.7 : 1.0 to medium,
# fine and dust, i.e. 0.190, 0.333, 0.476; for medium (d 1.6): 0.3 : 0.6.
name: fragments_expression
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
  fragments: {expression: "d_parent - d"}
  events:
    - {at: [0.1], from: [coarse, medium], fraction: 0.1}
output: {dir: out/laws/fragments_expression}
