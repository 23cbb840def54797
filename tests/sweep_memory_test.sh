#!/usr/bin/env bash
# A sweep's process does not hold its members' scenes: each is built,
# validated and freed in turn (and built again when the member runs), so
# validating 10,000 members of an nz 2000 base (about 45 kB of scene each)
# peaks within a few MB of validating 10. The last member has a bad value:
# the sweep stops there, exit 2, at the value's file:line:col, and writes
# nothing, after every member before it was built.
#   sweep_memory_test.sh path/to/segcrush
set -u
bin=$(realpath "${1:?usage: sweep_memory_test.sh path/to/segcrush}")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work" || exit 1
pass=0 fail=0
check() { if eval "$2"; then pass=$((pass + 1)); else fail=$((fail + 1)); echo "FAIL: $1" >&2; fi; }
# the sanitizers' quarantine would hold every freed scene
export ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}quarantine_size_mb=0"

cat > base.yaml <<'YAML'
name: wide
species: {sizes: [1.5, 1.0], names: [large, small]}
params: {C: 2, D: 0.2, P0: 0.5}
grid: {nz: 2000}
initial: {phi: [0.5, 0.5]}
time: {t_end: 0.1, output_dt: 0.02}
solver: {method: imex, dt: 0.001}
YAML
# sweep N: a grid of 100 x N/100 members, then one whose C is negative
sweep() {
  /usr/bin/python3 - "$1" <<'PY'
import sys
n = int(sys.argv[1])
d = ", ".join(repr(0.01 * (i + 1)) for i in range(min(n, 100)))
p = ", ".join(repr(0.005 * (i + 1)) for i in range(max(n // 100, 1)))
with open(f"s{n}.yaml", "w") as f:
    f.write(f"name: s{n}\nscene: base.yaml\nvary:\n  params.D: [{d}]\n  params.P0: [{p}]\n"
            "members:\n  - {name: bad, set: {params.C: -1}}\n")
PY
}
# peak resident set (kB) of one segcrush sweep; its stderr into $1.err
peak() {
  /usr/bin/python3 - "$bin" "$1" <<'PY'
import resource, subprocess, sys
with open(sys.argv[2] + ".err", "w") as err:
    rc = subprocess.run([sys.argv[1], "sweep", sys.argv[2] + ".yaml", "--out", "out_" + sys.argv[2], "--quiet"],
                        stderr=err).returncode
print(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss, rc)
PY
}
sweep 10
sweep 10000
read -r small rc_small < <(peak s10)
read -r big rc_big < <(peak s10000)
check "10 members + a bad one: exit 2 (got $rc_small: $(cat s10.err))" '[ "$rc_small" = 2 ]'
check "10,000 members + a bad one: exit 2 (got $rc_big: $(head -c 300 s10000.err))" '[ "$rc_big" = 2 ]'
check "the bad member is named at its value's line:col (got: $(cat s10000.err))" \
  'grep -q "^s10000.yaml:7:.*note: in sweep member .bad." s10000.err && grep -q "s10000.yaml:7:[0-9]*: error: .*C" s10000.err'
check "nothing written" '[ ! -e out_s10 ] && [ ! -e out_s10000 ]'
growth=$((big - small))
echo "sweep_memory_test: peak RSS $small kB (10 members), $big kB (10,000 members)"
check "validating 10,000 members peaks within 32 MB of validating 10 (grew by $growth kB)" '[ "$growth" -lt 32768 ]'
echo "sweep_memory_test: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
