# The logarithmic size-ratio law Bf(s) = alpha ln s (species.law family: log):
# sizes [2, 1.5, 1] give B = 0.3 ln 2 = 0.2079 between the largest and the
# smallest, 0.3 ln 1.5 and 0.3 ln(4/3) between the neighbours.
name: law_log
species:
  sizes: [2, 1.5, 1]
  law: {family: log, alpha: 0.3}
params: {C: 2, D: 0.1, P0: 0.1}
grid: {nz: 20}
initial: {phi: [0.3333333333333333, 0.3333333333333333, 0.3333333333333334]}
time: {t_end: 1, output_dt: 0.1}
solver: {method: heun, dt: 0.001}
output: {dir: out/laws/size_ratio_log}
