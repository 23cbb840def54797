# The thesis' 25 ten-species runs (sections 4.4-4.5, Tables 4.1/4.2) as one
# sweep: five size distributions {1, linspace(a, b, 9)}, listed largest first
# (Fig. 4.8 caption: phi_1 the largest, phi_10 the smallest; Appendix D in
# descending size), times five (D, P0) settings; the same runs as
# cases/thesis/ten_<dist>_D<D>_P<P0>.yaml, named alike.
#   build/segcrush sweep cases/thesis/batch.yaml -j 2 --plot
#   build/segcrush sweep cases/thesis/batch.yaml --set flux.pressure=total
name: thesis_batch
scene: batch_base.yaml
vary:
  species:
    - {sizes: [1.6, 1.575, 1.55, 1.525, 1.5, 1.475, 1.45, 1.425, 1.4, 1], law: {alpha: 0.2, s0: 4}}
    - {sizes: [2.9, 2.8625, 2.825, 2.7875, 2.75, 2.7125, 2.675, 2.6375, 2.6, 1], law: {alpha: 0.2, s0: 4}}
    - {sizes: [2.4, 2.3, 2.2, 2.1, 2, 1.9, 1.8, 1.7, 1.6, 1], law: {alpha: 0.2, s0: 4}}
    - {sizes: [3.4, 3.1125, 2.825, 2.5375, 2.25, 1.9625, 1.675, 1.3875, 1.1, 1], law: {alpha: 0.2, s0: 4}}
    - {sizes: [1.8, 1.725, 1.65, 1.575, 1.5, 1.425, 1.35, 1.275, 1.2, 1], law: {alpha: 0.2, s0: 4}}
  params:
    - {C: 2, D: 0.1, P0: 0.1}
    - {C: 2, D: 0.1, P0: 0.2}
    - {C: 2, D: 0.1, P0: 0.5}
    - {C: 2, D: 0.2, P0: 0.1}
    - {C: 2, D: 0.5, P0: 0.1}
combine: grid
labels:
  species: [small_rich, large_rich, peak, broad, realistic]
  params: [D0.1_P0.1, D0.1_P0.2, D0.1_P0.5, D0.2_P0.1, D0.5_P0.1]
# the small multiples: the dust (s10) per member, a row per distribution
plot: {species: s10, rows: species, columns: params}
