#!/usr/bin/env bash
# The layering of src/ (README "Layout"): the run description (src/config)
# includes nothing of the project; physics, numerics, integrators and outputs
# never include the YAML layer (src/scene) or libyaml; only src/scene reads
# YAML and only src/integrate includes SUNDIALS; NetCDF, PLplot,
# MPI and muparser are called only from the files of their loadable modules
# (src/output/module.h).
set -u
src="$(cd "$(dirname "$0")/../src" && pwd)"
pass=0 fail=0
check() { # description, offending lines (empty: pass)
  if [ -z "$2" ]; then pass=$((pass + 1)); else fail=$((fail + 1)); printf 'FAIL: %s:\n%s\n' "$1" "$2"; fi
}
lower="$src/config $src/physics $src/numerics $src/integrate $src/output"
check "a lower layer includes src/scene" "$(grep -nE '#include +"(\.\./)?(scene/|ynode\.h|reader\.h|csvgrid\.h)' -r $lower)"
check "a lower layer includes libyaml" "$(grep -nE '#include +<yaml\.h>' -r $lower)"
check "src/config includes project headers" "$(grep -nE '#include +"' -r "$src/config" | grep -v '"config\.h"')"
check "libyaml outside src/scene" "$(grep -nE '#include +<yaml\.h>' -r "$src" | grep -v "^$src/scene/")"
check "SUNDIALS outside src/integrate" "$(grep -nE '#include +<(arkode|cvode|sundials|sunlinsol|sunmatrix|nvector)/' -r "$src" | grep -v "^$src/integrate/")"
check "NetCDF outside segcrush_netcdf.so's files" "$(grep -nE '#include +<netcdf' -r "$src" | grep -vE "^$src/output/netcdf_(run|checkpoint)\.c:")"
check "MPI outside the files of segcrush_mpi.so and segcrush_fitmpi.so" "$(grep -nE '#include +<mpi\.h>' -r "$src" | grep -vE "^$src/(sweep/sweep_mpi|fit/fit_mpi)\.c:")"
check "PLplot outside segcrush_plot.so's files" "$(grep -nE '#include +<plplot/' -r "$src" | grep -vE "^$src/output/((plot|lines)\.c|plot_text\.h):")"
check "plot_text.h (PLplot) included outside segcrush_plot.so's files" "$(grep -nE '#include +"(output/)?plot_text\.h"' -r "$src" | grep -vE "^$src/output/(plot|lines)\.c:")"
check "LAPACK outside segcrush_lapack.so's file" "$(grep -nE '#include +<(lapacke|lapack|cblas)' -r "$src" | grep -v "^$src/numerics/lapack_module\.c:")"
check "muparser outside segcrush_expr.so's file" "$(grep -nE '#include +<muParser' -r "$src" | grep -v "^$src/physics/expr_module\.c:")"
echo "layers_test: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
