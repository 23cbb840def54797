# Thesis section 5.3, Fig. 5.3: quad-disperse column with three scheduled
# breakage events early on, at t = 0.05, 0.1 and 0.2, breaking 1 %, 5 % and
# 10 % of each of the three larger classes into the smallest. The thesis
# gives no C, D, P0 for this figure: those of its section 4.3 are used, with
# uniform fractions, and the total pressure form.
# Facts (tests/cases_test.py runs this case and checks each): each event
# takes its fraction of what is left of each parent, so the volumes moved
# grow as the fractions do.
#   events.csv rows: 9
#   event 1: t 0.05, d1.4, 20 cells, volume 0.0025
#   event 4: t 0.1, d1.4, 20 cells, volume 0.012375
#   event 9: t 0.2, d0.6, 20 cells, volume 0.0235125
name: thesis_quad_breakage
species:
  sizes: [1.4, 1.0, 0.6, 0.4]
  names: [d1.4, d1.0, d0.6, d0.4]
flux: {segregation: pairwise, pressure: total}
params: {C: 2, D: 0.2, P0: 0.5}
grid: {nz: 20}
initial: {phi: [0.25, 0.25, 0.25, 0.25]}
time: {t_end: 4, output_dt: 0.01}
solver: {method: heun, dt: 0.001}
breakage:
  fragments: {to: d0.4}
  events:
    - {at: [0.05], from: [d1.4, d1.0, d0.6], fraction: 0.01}
    - {at: [0.1], from: [d1.4, d1.0, d0.6], fraction: 0.05}
    - {at: [0.2], from: [d1.4, d1.0, d0.6], fraction: 0.10}
output: {dir: out/thesis/quad_breakage}
