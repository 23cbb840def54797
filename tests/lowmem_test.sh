#!/usr/bin/env bash
# Memory running out while a run is set up (an address-space limit): exit 1,
# and the message says nothing was written instead of naming a directory
# that does not exist. Skipped where the limit cannot be set or the binary
# cannot start under it (sanitizer builds reserve far more address space).
set -u
bin="$(cd "$(dirname "$1")" && pwd)/$(basename "$1")"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
limit=80000 # KiB: the libraries fit (no NetCDF or PLplot: they load only when used), a two-million-cell operator does not
if ! (ulimit -v $limit && "$bin" --version > /dev/null 2>&1); then
  echo "lowmem_test: segcrush cannot start under a $limit KiB address-space limit here: skipped"
  exit 77
fi
cat > mem.yaml <<'YAML'
name: mem
species: {sizes: [1.5, 1.0]}
flux: {pressure: off}
grid: {nz: 1000, nx: 2000}
initial: {phi: [0.5, 0.5]}
time: {t_end: 0.001}
solver: {method: erk}
YAML
out=$(ulimit -v $limit; "$bin" run mem.yaml --out memout --quiet 2>&1)
rc=$?
pass=0 fail=0
if [ $rc = 1 ]; then pass=$((pass + 1)); else fail=$((fail + 1)); echo "FAIL: exit $rc, not 1: $out"; fi
case "$out" in
  *"out of memory"*"nothing was written"*) pass=$((pass + 1)) ;;
  *) fail=$((fail + 1)); echo "FAIL: message: $out" ;;
esac
case "$out" in *"kept in"*) fail=$((fail + 1)); echo "FAIL: claims output was kept: $out" ;; *) pass=$((pass + 1)) ;; esac
[ ! -e memout ] && pass=$((pass + 1)) || { fail=$((fail + 1)); echo "FAIL: memout was created"; }
echo "lowmem_test: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
