#!/usr/bin/env bash
# segcrush fit on the command line: the worked example of cases/fit gives
# the same fit.json and fit.csv byte for byte with one worker and two, and
# converges near the parameters its data were made from; bad fit files
# exit 2 with file:line:col and write nothing. With --mpi MPIEXEC instead:
# under mpirun -np 2 the same fit.json, fit.csv and residuals.csv byte for
# byte as -j 1, a bad fit file refused once with exit 2 and nothing written,
# and -j with mpirun refused.
# Usage: fit_test.sh SEGCRUSH SOURCE_DIR [--mpi MPIEXEC]
set -u
seg=$1 src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fails=0
fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }

if [ "${3:-}" = "--mpi" ]; then
  mpiexec=${4:?--mpi needs the mpiexec path}
  # In a sanitizer build the ranks run without leak checking: OpenMPI's
  # MPI_Init leaves its own allocations at exit, many in the components it
  # loads and unloads, whose stacks LeakSanitizer cannot name (so no
  # suppression can); the address and undefined-behaviour checks stay.
  mpi() { ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0" "$mpiexec" --allow-run-as-root --oversubscribe -np 2 "$@"; }
  "$seg" fit "$src/cases/fit/fit.yaml" --out "$work/j1" -j 1 --quiet 2>"$work/e1" || fail "-j 1 exit $?: $(cat "$work/e1")"
  mpi "$seg" fit "$src/cases/fit/fit.yaml" --out "$work/mpi" --plot 2>"$work/emp" || fail "mpirun -np 2 exit $?: $(cat "$work/emp")"
  for f in fit.json fit.csv residuals.csv best/column.csv; do
    cmp -s "$work/j1/$f" "$work/mpi/$f" || fail "$f differs between -j 1 and mpirun -np 2"
  done
  [ -f "$work/mpi/plots/chi2.png" ] || fail "mpirun: --plot drew no chi2.png"
  [ "$(grep -c 'segcrush: fit: wrote' "$work/emp")" = 1 ] || fail "mpirun: not one rank reporting: $(cat "$work/emp")"
  printf 'scene: %s\ndata: %s\nfre: {}\n' "$src/cases/fit/bidisperse.yaml" "$src/cases/fit/profiles.csv" >"$work/bad.yaml"
  mpi "$seg" fit "$work/bad.yaml" --out "$work/bad" 2>"$work/ebad"
  rc=$?
  [ $rc -eq 2 ] || fail "mpirun, bad fit file: exit $rc"
  [ "$(grep -c "bad.yaml:3:1: error: unknown key 'fre'" "$work/ebad")" = 1 ] || fail "mpirun, bad fit file: $(cat "$work/ebad")"
  [ ! -e "$work/bad" ] || fail "mpirun, bad fit file: wrote its directory"
  # ranks that see different files (a data file missing on one node): every rank stops with exit 2 and the
  # refusing rank's message, whichever rank it is (before, the others waited for ever)
  mkdir "$work/node"
  cp "$src/cases/fit/fit.yaml" "$src/cases/fit/bidisperse.yaml" "$work/node/"
  for r in 0 1; do
    timeout 120 "$mpiexec" --allow-run-as-root --oversubscribe -np 2 env ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0" \
      sh -c 'if [ "${OMPI_COMM_WORLD_RANK:-$PMIX_RANK}" = "$0" ]; then exec "$1" fit "$2/node/fit.yaml" --out "$2/split$0"; else exec "$1" fit "$3/cases/fit/fit.yaml" --out "$2/split$0"; fi' \
      $r "$seg" "$work" "$src" 2>"$work/esplit$r"
    rc=$?
    [ $rc -eq 2 ] || fail "mpirun, rank $r without the data file: exit $rc (124: a hang): $(cat "$work/esplit$r")"
    grep -q "profiles.csv" "$work/esplit$r" || fail "mpirun, rank $r without the data file: no message naming it: $(cat "$work/esplit$r")"
    [ ! -e "$work/split$r/fit.json" ] || fail "mpirun, rank $r without the data file: wrote fit.json"
  done
  mpi "$seg" fit "$src/cases/fit/fit.yaml" --out "$work/mj" -j 2 2>"$work/emj"
  rc=$?
  [ $rc -eq 2 ] && grep -q "do not combine" "$work/emj" || fail "mpirun with -j 2: exit $rc: $(cat "$work/emj")"
  [ $fails -eq 0 ] && echo "fit_test --mpi: all checks passed"
  exit $((fails > 0))
fi

"$seg" fit "$src/cases/fit/fit.yaml" --out "$work/j1" -j 1 --quiet 2>"$work/e1" || fail "-j 1 exit $?: $(cat "$work/e1")"
"$seg" fit "$src/cases/fit/fit.yaml" --out "$work/j2" -j 2 --quiet 2>"$work/e2" || fail "-j 2 exit $?: $(cat "$work/e2")"
cmp -s "$work/j1/fit.json" "$work/j2/fit.json" || fail "fit.json differs between -j 1 and -j 2"
cmp -s "$work/j1/fit.csv" "$work/j2/fit.csv" || fail "fit.csv differs between -j 1 and -j 2"
[ -f "$work/j1/best/column.csv" ] || fail "best/column.csv missing"
# --plot with a scene that writes run.nc only: the best run writes the tables the pictures read too
"$seg" fit "$src/cases/fit/fit.yaml" --out "$work/nc" --plot --set output.format=netcdf --quiet 2>"$work/enc" ||
  fail "--plot with output.format netcdf: exit $?: $(cat "$work/enc")"
for f in best/run.nc best/column.csv plots/chi2.png plots/residuals.png plots/fit_t0.5.png; do
  [ -s "$work/nc/$f" ] || fail "--plot with output.format netcdf: no $f"
done
cmp -s "$work/j1/fit.json" "$work/nc/fit.json" || fail "--plot with output.format netcdf: another fit.json"
# alpha (truth 0.2) within 3 standard errors; D is the weakly determined one
/usr/bin/python3 - "$work/j1/fit.json" <<'PY' || fails=$((fails + 1))
import json, sys
j = json.load(open(sys.argv[1]))
a = j["parameters"]["species.law.alpha"]
ok = j["status"] == "converged" and abs(a["value"] - 0.2) <= 3 * a["stderr"] and j["dof"] == 22
ok = ok and abs(j["chi2_dof"] - j["chi2"] / 22) <= 1e-15 * j["chi2"]
if not ok:
    print("FAIL: fit.json:", j["status"], a, j["dof"], j["chi2"], j["chi2_dof"], file=sys.stderr)
    sys.exit(1)
PY

# refused: exit 2, the place, nothing written
refuse() { # name expected-prefix fit-text
  printf '%s' "$3" >"$work/$1.yaml"
  "$seg" fit "$work/$1.yaml" --out "$work/out_$1" --quiet 2>"$work/err_$1"
  local rc=$?
  [ $rc -eq 2 ] || fail "$1: exit $rc, expected 2"
  grep -q "^$work/$2" "$work/err_$1" || fail "$1: message '$(cat "$work/err_$1")' does not start with $2"
  [ ! -e "$work/out_$1" ] || fail "$1: wrote its output directory"
}
cp "$src/cases/fit/bidisperse.yaml" "$src/cases/fit/profiles.csv" "$work/"
refuse unknown "unknown.yaml:3:1: error: unknown key 'fre'" $'scene: bidisperse.yaml\ndata: profiles.csv\nfre: {}\n'
refuse method "method.yaml:4:19: error: method 'nm'" $'scene: bidisperse.yaml\ndata: profiles.csv\nfree: {params.D: {start: 0.05}}\noptions: {method: nm}\n'
refuse key "key.yaml:3:" $'scene: bidisperse.yaml\ndata: profiles.csv\nfree: {params.Dx: {start: 0.05}}\n'
printf 't,z,species,value\n0.25,0.5,large,0.5\n0.3,0.5,large,0.5\n0.37,0.5,large,0.5\n' >"$work/offgrid.csv"
refuse offgrid "offgrid.csv:" $'scene: bidisperse.yaml\ndata: offgrid.csv\nfree: {params.D: {start: 0.05}}\n'
"$seg" fit "$work/nothere.yaml" --quiet 2>/dev/null; [ $? -eq 2 ] || fail "a missing fit file: not exit 2"

[ $fails -eq 0 ] && echo "fit_test: all checks passed"
exit $((fails > 0))
