# The thesis' breakage as a family (breakage.fragments family: all_to_dust):
# every broken grain joins the finest class, as fragments: {to: dust} does.
# At t = 0.1 a tenth of the coarse class (0.04 of the volume) becomes dust.
name: fragments_all_to_dust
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
  fragments: {family: all_to_dust}
  events:
    - {at: [0.1], from: [coarse], fraction: 0.1}
output: {dir: out/laws/fragments_all_to_dust}
