# The worked example of docs/fit.md: D and the segregation law's alpha of
# bidisperse.yaml from 24 noisy measurements (profiles.csv).
name: fit_bidisperse
scene: bidisperse.yaml
data: profiles.csv
free:
  params.D: {start: 0.05, min: 0.001, max: 1.0}
  species.law.alpha: {start: 0.12, min: 0.01, max: 0.25}
options: {max_evals: 200, method: lm}
