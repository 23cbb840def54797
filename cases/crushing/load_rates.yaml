# Load-driven crushing coupled to segregation, with continuous rates. The
# load a grain carries, (P0 + 1 - z)(1 + sum_mu B_num phi_mu), is largest for
# coarse grains deep in the column; above its strength
# sigma_nu = sigma_ref (d_nu / d_ref)^(-3/m) it crushes at
# k = k0 (load/sigma - 1)^2 into the finest class. Segregation lifts the
# coarse grains to where the load is small, and the fines it makes sink.
# What happens: near the top the coarse load stays below its strength, near
# the base it exceeds it, so the coarse class crushes from below while the
# pressure diffusion keeps bringing it down; the dust grows and collects at
# the base; the fine class, too strong to crush here, stays at 0.20.
# Facts (tests/cases_test.py runs this case and checks each):
#   steps: 696
#   coarse, depth mean at t = 1: 0.365
#   coarse, depth mean at t = 4: 0.260
#   dust, depth mean at t = 4: 0.24
#   dust at the base at t = 4: 0.30
#   dust at the top at t = 4: 0.17
#   fine, depth mean at t = 4: 0.200
#   events.csv rows: 0
name: crushing_load_rates
species:
  sizes: [2.0, 1.6, 1.3, 1.0]
  names: [coarse, medium, fine, dust]
flux: {segregation: pairwise, pressure: total}
params: {C: 2, D: 0.05, P0: 1.0}
grid: {nz: 40}
initial: {phi: [0.4, 0.3, 0.2, 0.1]}
time: {t_end: 4, output_dt: 0.02}
solver: {method: imex, rtol: 1e-6, atol: 1e-9}
breakage:
  fragments: {to: dust}
  rates:
    k0: 0.5
    exponent: 2
    strength: {sigma_ref: 3.0, d_ref: 1.0, weibull_m: 3}
output: {dir: out/crushing/load_rates}
