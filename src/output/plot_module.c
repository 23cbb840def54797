/* segcrush_plot.so's one exported symbol (plot_module.h, module.h). */
#include "output/plot_module.h"

__attribute__((visibility("default"))) const sc_plot_module sc_module_plot = {
    SC_MODULE_HEADER(sc_plot_module), sc_plot_loglog,  sc_plot_semilogx,        sc_plot_run,      sc_plot_snapshots,
    sc_plot_tribreak,                 sc_plot_workprec, sc_plot_small_multiples, sc_plot_distance, sc_plot_sweep_distance,
    sc_plot_linear,                   sc_plot_fit};
