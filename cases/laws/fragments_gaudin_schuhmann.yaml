# Gaudin-Schuhmann fragments (family: gaudin_schuhmann, m 1): shares in
# proportion to (d/d_parent)^m over the finer classes. For the coarse class
# (d 2): 0.8 : 0.65 : 0.5 to medium, fine and dust, i.e. 0.410, 0.333, 0.256.
name: fragments_gaudin_schuhmann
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
  fragments: {family: gaudin_schuhmann, m: 1}
  events:
    - {at: [0.1], from: [coarse], fraction: 0.1}
output: {dir: out/laws/fragments_gaudin_schuhmann}
