# The scene the worked example of docs/fit.md fits: two sizes (2 and 1),
# mixed half and half, in the total pressure form; D and the law's alpha
# are what the fit (fit.yaml) determines from profiles.csv. The values
# here (D = 0.1, alpha = 0.2) are the ones profiles.csv was made from.
name: fit_bidisperse
species: {sizes: [2, 1], names: [large, small], law: {alpha: 0.2, s0: 4}}
flux: {pressure: total}
params: {C: 2, D: 0.1, P0: 0.2}
grid: {nz: 20}
initial: {phi: [0.5, 0.5]}
time: {t_end: 1, output_dt: 0.25}
solver: {method: erk, rtol: 1e-6}
output: {dir: out/fit_bidisperse}
