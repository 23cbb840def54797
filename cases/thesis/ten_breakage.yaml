# Thesis section 5.5, Figs. 5.5/5.6: ten classes [1, 10..19] under the law of
# eq. 5.11 (alpha 0.001, s0 20), events every 0.04 from 0.04 to 0.16 breaking
# 5 % of every parent into the size-1 dust; t in [0, 0.2]. C, D and P0 as in
# the thesis' section 4.3 runs (not given for this figure). sizes.csv holds the
# depth-integrated distribution and its CDF at every output (Fig. 5.5).
# Facts (tests/cases_test.py runs this case and checks each): four events
# times ten parents; each takes 5 % of what is left, 0.1 x 0.05 at first.
#   events.csv rows: 40
#   event 1: t 0.04, s2, 20 cells, volume 0.005
#   event 11: t 0.08, s2, 20 cells, volume 0.00475
name: thesis_ten_breakage
species:
  sizes: [1, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19]
  law: {alpha: 0.001, s0: 20}
flux: {segregation: pairwise, pressure: total}
params: {C: 2, D: 0.2, P0: 0.5}
grid: {nz: 20}
initial: {phi: [0.0, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1]}
time: {t_end: 0.2, output_dt: 0.01}
solver: {method: heun, dt: 0.0005}
breakage:
  fragments: {to: s1}
  events:
    - {every: 0.04, from_time: 0.04, until: 0.16, from: [s2, s3, s4, s5, s6, s7, s8, s9, s10, s11], fraction: 0.05}
output: {dir: out/thesis/ten_breakage}
