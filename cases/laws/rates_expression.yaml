# A crushing rate of one's own (breakage.rates.expression): k = k1 gamma_dot
# load / strength, crushing that needs shear and grows with the load, under
# Couette shear U 0.5 (gamma_dot 0.5 everywhere). With k1 0.4 a coarse grain
# in cell i (load (P0 + 1 - z_i)(1 + Bphi), strength 3 x 2^-1 = 1.5) crushes
# at 0.4 x 0.5 x load / 1.5.
name: rates_expression
constants: {k1: 0.4}
species:
  sizes: [2.0, 1.6, 1.3, 1.0]
  names: [coarse, medium, fine, dust]
flux: {segregation: pairwise, pressure: total}
params: {C: 2, D: 0.05, P0: 1.0}
grid: {nz: 20}
initial: {phi: [0.4, 0.3, 0.2, 0.1]}
velocity: {profile: couette, U: 0.5}
time: {t_end: 1, output_dt: 0.1}
solver: {method: imex}
breakage:
  fragments: {to: dust}
  rates:
    expression: "k1*gamma_dot*load/strength"
    strength: {sigma_ref: 3.0, d_ref: 1.0, weibull_m: 3}
output: {dir: out/laws/rates_expression}
