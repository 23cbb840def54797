# van der Vaart et al. (2015), asymmetric flux of Gajjar & Gray (2014)
# (thesis Fig. 3.1c/e): S_r = 0.030, Pe = 29.6 (D_r = D/C), no pressure
# term. kappa = 0.89 is the asymmetry Gajjar & Gray fitted to their
# experiments, whose flux van der Vaart et al. adopt; the thesis does not
# state its value. A_kappa is left to its default, which keeps the flux
# maximum at that of the symmetric flux, S_r/4.
name: vdv_asymmetric
species: {sizes: [1.5, 1.0], names: [large, small], B: [[0, 0.030], [-0.030, 0]]}
flux: {pressure: off, segregation: asymmetric, kappa: 0.89}
params: {C: 1, D: 1.0135135135135136e-3}
grid: {nz: 100}
initial: {layers: [{top: 0.5, phi: [1, 0]}, {top: 1, phi: [0, 1]}]}
time: {t_end: 150, output_dt: 0.5}
solver: {method: erk, rtol: 1.0e-8, atol: 1.0e-11}
