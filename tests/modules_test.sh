#!/usr/bin/env bash
# NetCDF, PLplot (with libgd), MPI, LAPACK and muparser are loaded only when a run needs them (src/output/module.h):
#  - a run that writes neither run.nc nor pictures loads no NetCDF, HDF5,
#    PLplot, gd, MPI or LAPACK library (the dynamic loader's own account, LD_DEBUG=libs),
#    and runs where no module can be found at all;
#  - a run with run.nc, a checkpoint or --plot loads them and writes the files;
#  - a module that cannot be found is an error that names it, with the exit
#    status README gives: 3 for a file that cannot be written (run.nc, a
#    checkpoint, a picture), 2 for a checkpoint a resume cannot read.
set -u
. "$(dirname "$0")/shlib.sh" "$1"
scene="$cases/thesis/parity_bi.yaml"
quick=(--set time.t_end=0.05 --quiet)
heavy='lib(netcdf|hdf5|plplot|gd\.so|curl|gnutls|ldap|icuuc|mpi|open-pal|hwloc|lapack|blas|gfortran|muparser)'

LD_DEBUG=libs "$bin" run "$scene" --out plain "${quick[@]}" 2> plain.libs && ok || bad "plain run failed"
loaded=$(grep -Eo "calling init: [^ ]+" plain.libs | grep -Ec "$heavy")
[ "$loaded" = 0 ] && ok || bad "a run without run.nc or pictures loaded: $(grep -Eo "calling init: [^ ]+" plain.libs | grep -E "$heavy" | tr '\n' ' ')"
grep -q "calling init: .*libsundials_arkode" plain.libs && ok || bad "LD_DEBUG=libs shows no library at all (cannot check)"

LD_DEBUG=libs "$bin" run "$scene" --out nc "${quick[@]}" --set output.format=both 2> nc.libs && ok || bad "run.nc run failed"
grep -Eq "calling init: .*libnetcdf" nc.libs && grep -q "calling init: .*segcrush_netcdf.so" nc.libs && ok || bad "a run.nc run did not load the NetCDF module"
grep -Eq "calling init: .*libplplot" nc.libs && bad "a run.nc run loaded PLplot" || ok
ncdump -h nc/run.nc > /dev/null 2>&1 && ok || bad "run.nc not readable"
cmp -s plain/column.csv nc/column.csv && ok || bad "column.csv differs with run.nc written beside it"

LD_DEBUG=libs "$bin" run "$scene" --out pic "${quick[@]}" --plot 2> pic.libs && ok || bad "--plot run failed"
grep -Eq "calling init: .*libplplot" pic.libs && ! grep -Eq "calling init: .*libnetcdf" pic.libs && ok || bad "a --plot run did not load PLplot alone"
grep -Eq "calling init: .*libgd\.so" pic.libs && ok || bad "a --plot run did not load libgd with the plot module (cannot check that a plain run does not)"
[ -s pic/plots/all_species.png ] && ok || bad "no picture"

# LAPACK's dgeev only for matrices above Francis QR's size (the exact speed of
# 18 species is a 17 x 17 matrix): loaded then, and the run completes
sizes=$(seq -s, 1 0.05 1.85)
cat > many.yaml <<YAML
name: many
species: {sizes: [$sizes], law: {alpha: 0.2, s0: 4}}
flux: {pressure: off}
grid: {nz: 8}
initial: {phi: [$(printf '%s,' $(yes 0.0555555555555556 | head -17))0.0555555555555548]}
time: {t_end: 0.002, output_dt: 0.001}
solver: {method: heun, dt: 0.001, local_speed: eigen}
YAML
LD_DEBUG=libs "$bin" run many.yaml --out many --quiet 2> many.libs && ok || bad "18-species eigen run failed: $(grep -v "^ *[0-9]*:" many.libs | head -3)"
grep -q "calling init: .*segcrush_lapack.so" many.libs && grep -Eq "calling init: .*liblapack" many.libs && ok || bad "an 18-species eigen run did not load the LAPACK module"
out=$(SEGCRUSH_MODULE_DIR="$work/none" "$bin" run many.yaml --out many_nomod --quiet 2>&1)
rc=$?
# the pre-flight check meets it first, on the initial state: a located error, nothing written
[ "$rc" = 2 ] && [ ! -e many_nomod ] && ok || bad "an 18-species eigen run without the LAPACK module: exit $rc, not 2, or output left: $out"
case "$out" in *"many.yaml:"*"segcrush_lapack.so could not be loaded"*) ok ;; *) bad "message: $out" ;; esac

# muparser with the first law written as an expression, and a scene error naming its module when it is missing
LD_DEBUG=libs "$bin" run "$scene" --out expr "${quick[@]}" --set 'species.law={expression: "0.2*(s-4)^2*(s-1)"}' 2> expr.libs && ok || bad "a run with an expression failed"
grep -q "calling init: .*segcrush_expr.so" expr.libs && grep -Eq "calling init: .*libmuparser" expr.libs && ok || bad "a run with an expression did not load the expression module"
cmp -s plain/column.csv expr/column.csv && ok || bad "the cubic law as an expression changed column.csv"
out=$(SEGCRUSH_MODULE_DIR="$work/none" "$bin" run "$scene" --out expr_nomod "${quick[@]}" --set 'species.law={expression: "0.2*(s-4)^2*(s-1)"}' 2>&1)
rc=$?
[ "$rc" = 2 ] && [ ! -e expr_nomod ] && ok || bad "an expression without its module: exit $rc, not 2, or output left: $out"
case "$out" in *"--set species.law:1:"*"an expression in the scene needs the module segcrush_expr.so, which cannot be loaded"*) ok ;; *) bad "message: $out" ;; esac

# no module anywhere: SEGCRUSH_MODULE_DIR is then the only place looked in
export SEGCRUSH_MODULE_DIR="$work/none"
"$bin" run "$scene" --out nomod "${quick[@]}" && ok || bad "a csv run needs a module"
out=$("$bin" run "$scene" --out nomod_nc "${quick[@]}" --set output.format=netcdf 2>&1)
rc=$?
[ "$rc" = 3 ] && ok || bad "run.nc without its module: exit $rc, not 3: $out"
case "$out" in *"run.nc needs the module segcrush_netcdf.so, which cannot be loaded"*"$work/none"*) ok ;; *) bad "message: $out" ;; esac
out=$("$bin" run "$scene" --out nomod_pic "${quick[@]}" --plot 2>&1)
rc=$?
[ "$rc" = 3 ] && ok || bad "--plot without its module: exit $rc, not 3: $out"
case "$out" in *"needs the module segcrush_plot.so"*) ok ;; *) bad "message: $out" ;; esac
[ -s nomod_pic/column.csv ] && ok || bad "the run's tables are not kept when only the pictures fail"
out=$("$bin" run "$scene" --out nomod_ck "${quick[@]}" --checkpoint-every 0.01 2>&1)
rc=$?
[ "$rc" = 3 ] && ok || bad "a checkpoint without its module: exit $rc, not 3: $out"
case "$out" in *"checkpoint.nc needs the module segcrush_netcdf.so"*) ok ;; *) bad "message: $out" ;; esac
unset SEGCRUSH_MODULE_DIR
"$bin" run "$scene" --out ck --set time.t_end=0.1 --quiet --checkpoint-every 0.05 && ok || bad "checkpointed run failed"
out=$(SEGCRUSH_MODULE_DIR="$work/none" "$bin" resume ck --set time.t_end=0.2 2>&1)
rc=$?
[ "$rc" = 2 ] && ok || bad "resume without its module: exit $rc, not 2: $out"
case "$out" in *"segcrush_netcdf.so"*) ok ;; *) bad "message: $out" ;; esac
# the module next to a copy of the executable (an installed layout) is found there
mkdir -p inst/bin inst/lib/segcrush
cp "$bin" inst/bin/ && cp "$(dirname "$bin")/segcrush_netcdf.so" inst/lib/segcrush/
LD_DEBUG=libs inst/bin/segcrush run "$scene" --out inst_nc "${quick[@]}" --set output.format=netcdf 2> inst.libs && ok || bad "installed layout: run.nc run failed"
grep -q "calling init: $work/inst/bin/../lib/segcrush/segcrush_netcdf.so" inst.libs && ok || bad "installed layout: the module was not taken from lib/segcrush"
finish modules_test
