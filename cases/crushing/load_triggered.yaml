# Load-triggered crushing (when: load), found by the integrator's
# rootfinding. Same column as load_rates.yaml: the load a grain carries,
# (P0 + 1 - z)(1 + sum_mu B_num phi_mu), grows for a coarse grain the more
# fines surround it. Each watched class breaks 5 % into dust in the cells
# where its load first rises through its strength sigma_ref (d/d_ref)^(-3/m);
# it re-arms only after the load has fallen below the strength again.
# What happens: the coarse grains' largest load, in the bottom cell, starts
# just below the coarse strength 5.36 / 2 = 2.68 and grows as segregation
# brings fines down; it crosses the strength once, and 5 % of the coarse
# grains in that one cell turn to dust. The dust raises the coarse load
# there further, so the criterion stays above zero and the event does not
# fire again; the medium grains' load never reaches their strength 3.35.
# Facts (tests/cases_test.py runs this case and checks each):
#   steps: 389
#   events.csv rows: 1
#   event 1: t 0.1975, coarse, 1 cell, volume 4.6e-4
name: crushing_load_triggered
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
  events:
    - when: load
      species: [coarse, medium]
      strength: {sigma_ref: 5.36, d_ref: 1.0, weibull_m: 3}
      fraction: 0.05
output: {dir: out/crushing/load_triggered}
