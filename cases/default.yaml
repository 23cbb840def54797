# The built-in default scene (segcrush run with no scene): the thesis'
# 10-species 'realistic' distribution, sizes [1, linspace(1.2, 1.8, 9)],
# D = 0.1, P0 = 0.1 (thesis section 4.4, Table 4.1), in the total pressure
# form, so it is not the thesis' Fig. D.21 computation: that one is the
# thesis form with the sizes largest first, cases/thesis/ten_realistic_D0.1_P0.1.yaml.
# In the total form the order of the sizes does not change the result.
name: realistic
species:
  sizes: [1, 1.2, 1.275, 1.35, 1.425, 1.5, 1.575, 1.65, 1.725, 1.8]
  law: {alpha: 0.2, s0: 4}
flux: {segregation: pairwise, pressure: total}
params: {C: 2, D: 0.1, P0: 0.1}
grid: {nz: 20}
initial:
  phi: [0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1]
time: {t_end: 2.4, output_dt: 0.01}
solver: {method: heun, dt: 0.001, local_speed: eigen}
output: {dir: out/realistic}
