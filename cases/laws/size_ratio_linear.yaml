# The linear size-ratio law Bf(s) = alpha (s - 1) (species.law family: linear):
# sizes [2, 1.5, 1] with alpha 0.4 give B = 0.4, 0.2 and 0.4/3.
name: law_linear
species:
  sizes: [2, 1.5, 1]
  law: {family: linear, alpha: 0.4}
params: {C: 2, D: 0.1, P0: 0.1}
grid: {nz: 20}
initial: {phi: [0.3333333333333333, 0.3333333333333333, 0.3333333333333334]}
time: {t_end: 1, output_dt: 0.1}
solver: {method: heun, dt: 0.001}
output: {dir: out/laws/size_ratio_linear}
