# Thesis Fig. 3.7/3.8 as one sweep: the template (B 0.9, C 20, D 0, P0 0.1;
# large below small, 50 % each) and one parameter changed per row, the same
# runs as fig3_7_<row>.yaml. The segregation distance of every row in one
# picture (thesis Fig. 3.8): build/segcrush sweep cases/thesis/shearbox/fig3_7.yaml --plot
name: fig3_7
scene: fig3_7_template.yaml
members:
  - {name: template, set: {}}
  - {name: C10, set: {params.C: 10}}
  - {name: C40, set: {params.C: 40}}
  - {name: D0.01, set: {params.D: 0.01}}
  - {name: D0.05, set: {params.D: 0.05}}
  - {name: P0_0, set: {params.P0: 0}}
  - {name: P0_0.5, set: {params.P0: 0.5}}
  - {name: B0.3, set: {species.B: [[0, 0.3], [-0.3, 0]]}}
  - {name: B0.6, set: {species.B: [[0, 0.6], [-0.6, 0]]}}
plot: {species: large}
