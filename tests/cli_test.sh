#!/usr/bin/env bash
# Command-line behaviour: every scene-validation error path gives
# FILE:LINE:COL, the key and what is allowed, exit status 2 and no output;
# --set and --out; the resolved scene reproduces a run bit for bit.
set -u
SEGCRUSH=$(realpath "${1:?usage: cli_test.sh path/to/segcrush}")
SEGCRUSH_TEST_SOURCE=$(realpath "$(dirname "$0")")  # tests/ of the source tree
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work" || exit 1
# results go to a file: checks run in pipelines (subshells) too
: > "$work/results"
ok() { echo P >> "$work/results"; }
bad() { echo F >> "$work/results"; echo "FAIL: $*" >&2; }

good_scene() {
  cat <<'YAML'
name: cli
species:
  sizes: [1.5, 1.2, 1.0]
params: {C: 2, D: 0.2, P0: 0.5}
grid: {nz: 10}
initial:
  phi: [0.3, 0.3, 0.4]
time: {t_end: 0.05, output_dt: 0.01}
solver: {method: heun, dt: 0.001}
YAML
}

# expect_error NAME 'line:col' 'substring' [extra segcrush args...] < scene
expect_error() {
  local name=$1 where=$2 want=$3
  shift 3
  cat > "$name.yaml"
  rm -rf "out_$name"
  "$SEGCRUSH" run "$name.yaml" --out "out_$name" "$@" > "$name.stdout" 2> "$name.stderr"
  local rc=$?
  local msg
  msg=$(cat "$name.stderr")
  if [ $rc -ne 2 ]; then bad "$name: exit $rc, expected 2 ($msg)"; return; fi
  case "$where" in
    --set*) prefix="$where: error: " ;;
    *) prefix="$name.yaml:$where: error: " ;;
  esac
  if [[ "$msg" != "$prefix"* ]]; then bad "$name: message '$msg' does not start with '$prefix'"; return; fi
  if [[ "$msg" != *"$want"* ]]; then bad "$name: message '$msg' lacks '$want'"; return; fi
  if [ -e "out_$name" ]; then bad "$name: output directory was created"; return; fi
  ok
}

expect_error unknown_key 2:1 "unknown key 'nam' (allowed: name, constants, species, flux, params, physical, grid, initial, time, solver, velocity, breakage, observe, output)" <<'YAML'
name: x
nam: y
YAML

good_scene | sed 's/grid: {nz: 10}/grid: {nz: 10, ny: 4}/' | expect_error unknown_nested 5:16 "in grid: unknown key 'ny' (allowed: nz, nx, lx)"
good_scene | sed 's/C: 2,/C: abc,/' | expect_error wrong_type 4:13 "params.C must be a finite number (got 'abc')"
good_scene | sed 's/C: 2,/C: "2",/' | expect_error quoted_number 4:13 "params.C must be a finite number"
good_scene | sed '/^grid/d' | expect_error missing_key 1:1 "missing required key 'grid'"
# a growth limit at or below the hold band lets no step grow (ARKODE holds every factor under step_hold)
good_scene | sed 's/solver: {method: heun, dt: 0.001}/solver: {method: imex, max_growth: 1.2}/' |
  expect_error growth_in_hold 9:36 "solver.max_growth = 1.2 is not above solver.step_hold = 1.5"
good_scene | sed 's/solver: {method: heun, dt: 0.001}/solver: {method: erk}/' |
  expect_error hold_over_growth "--set solver.step_hold:1:1" "solver.max_growth = 20 is not above solver.step_hold = 30" --set solver.step_hold=30
good_scene | sed 's/sizes: \[1.5, 1.2, 1.0\]/sizes: [1.5, 0, 1.0]/' | expect_error size_zero 3:16 "species.sizes[1] must be > 0 (got 0)"
good_scene | sed 's/sizes: \[1.5, 1.2, 1.0\]/sizes: [1.5]/' | expect_error one_species 3:10 "at least 2 species"
good_scene | sed 's/phi: \[0.3, 0.3, 0.4\]/phi: [0.5, 0.5]/' | expect_error phi_length 7:8 "initial.phi has 2 entries; it needs one per species (3)"
good_scene | sed 's/phi: \[0.3, 0.3, 0.4\]/phi: [0.7, 0.4, -0.1]/' | expect_error phi_negative 7:19 "initial.phi[2] must be >= 0"
good_scene | sed 's/phi: \[0.3, 0.3, 0.4\]/phi: [0.3, 0.3, 0.5]/' | expect_error phi_sum 7:8 "sums to 1.1; volume fractions must sum to 1 within 1e-9"
good_scene | sed 's/nz: 10/nz: 2/' | expect_error nz_small 5:12 "grid.nz must be >= 3"
good_scene | sed 's/nz: 10/nz: 10.5/' | expect_error nz_fraction 5:12 "grid.nz must be a whole number"
good_scene | sed 's/output_dt: 0.01/output_dt: 0.0015/' | expect_error output_dt 8:32 "time.output_dt = 0.0015 is not a whole multiple of solver.dt = 0.001"
good_scene | sed 's/t_end: 0.05,/t_end: 0.0505,/' | expect_error t_end_multiple 8:15 "time.t_end = 0.0505 is not a whole multiple of solver.dt"
good_scene | sed 's/method: heun/method: rk4/' | expect_error bad_method 9:18 "solver.method: 'rk4' is not allowed (allowed: heun|erk|imex|bdf)"
good_scene | sed 's/, dt: 0.001//' | expect_error heun_no_dt 9:9 "missing required key 'dt'"
good_scene | sed 's/D: 0.2,/D: -0.2,/' | expect_error negative_D 4:19 "params.D must be >= 0"
good_scene | sed 's/^species:$/species:\n  B: [[0, 0.5, 0.6], [-0.5, 0, 0.3], [-0.6, -0.31, 0]]/' | expect_error b_antisym2 3:45 "species.B is not antisymmetric: B[3][2] = -0.31 but B[2][3] = 0.3"
good_scene | sed 's/^species:$/species:\n  B: [[0, 1.2, 0.6], [-1.2, 0, 0.3], [-0.6, -0.3, 0]]/' | expect_error ill_posed 3:6 "|B| = 1.2 > 1 for species s1 and s2"
good_scene | sed 's/^species:$/species:\n  law: {alpha: 0.2}\n  B: [[0, 0.5, 0.6], [-0.5, 0, 0.3], [-0.6, -0.3, 0]]/' | expect_error law_and_b 4:6 "give either law or B, not both"
good_scene | sed 's/^species:$/species:\n  names: [a, b, a]/' | expect_error dup_name 3:17 "species name 'a' is given twice"
good_scene | sed 's/  phi: \[0.3, 0.3, 0.4\]/  layers: [{top: 0.5, phi: [1, 0, 0]}, {top: 0.9, phi: [0, 0, 1]}]/' | expect_error layers_short 7:46 "the last layer's top is 0.9; it must reach the top plate"
good_scene | sed 's/  phi: \[0.3, 0.3, 0.4\]/  layers: [{top: 0.5, phi: [1, 0, 0]}, {top: 0.4, phi: [0, 0, 1]}]/' | expect_error layers_order 7:46 "must be above the layer below"
good_scene | sed 's/  phi: \[0.3, 0.3, 0.4\]/  layers: [{top: 0.5, phi: [1, 0, 0]}, {phi: [0, 0, 1]}]/' | expect_error layer_no_top 7:40 "missing required key 'top'"
good_scene | sed 's/^name: cli$/name: cli\nname: again/' | expect_error dup_key 2:1 "duplicate key 'name'"
good_scene | sed 's/^name: cli$/name: a\/b/' | expect_error name_chars 1:7 "name 'a/b' has '/'"
good_scene | sed 's/t_end: 0.05,/t_end: 1e300,/' | expect_error too_many_outputs 8:33 "time.t_end / time.output_dt = 1e+302 outputs; at most 1e7 are allowed"
good_scene | sed 's/^species:$/species: [1, 2]\nx:/; /^  sizes/d' | expect_error species_not_map 2:10 "species must be a mapping of keys"
good_scene | sed 's/  phi: \[0.3, 0.3, 0.4\]/  phi: 0.3/' | expect_error phi_scalar 7:8 "initial.phi must be a list of numbers"
# heun's explicit stability limit is checked before the run. Here dz = 1/400 and the largest
# effective diffusivity is (D + p(z) (1 + max B phi)) / C = (0.2 + 100.9975 * 1.3634) / 2 = 68.95
# (the large species: 1 + 0.378125 * 0.3 + 0.625 * 0.4), so dz^2 / (2 K) = 4.53e-8
good_scene | sed 's/P0: 0.5/P0: 100/; s/nz: 10/nz: 400/' | expect_error heun_limit 9:28 "dt = 0.001 exceeds the explicit diffusion limit 4.53e-08 of heun at P0 = 100, nz = 400"
# breakage blocks
brk() { good_scene; printf 'breakage:\n  fragments: {%s}\n  events:\n    - {%s}\n' "$1" "$2"; }
brk 'to: s3' 'at: [0.01], from: [s1], fraction: 1' | expect_error brk_fraction 13:42 "fraction must be >= 0 and < 1 (got 1)"
brk 'to: s1' 'at: [0.01], from: [s2], fraction: 0.1' | expect_error brk_not_finer 11:19 "the receiver s1 (d = 1.5) is not finer than the parent s2 (d = 1.2)"
brk 'matrix: [[0, 0, 0], [0.5, 0, 0], [0.4, 1, 0]]' 'at: [0.01], from: [s1], fraction: 0.1' | expect_error brk_column 11:23 "the column of parent s1 sums to 0.9"
brk 'matrix: [[0, 0, 0], [0, 0, 1], [1, 1, 0]]' 'at: [0.01], from: [s3], fraction: 0.1' | expect_error brk_matrix_coarser 11:42 "sends volume from s3 (d = 1) to s2 (d = 1.2), which is not finer"
brk 'to: s3' 'at: [0.01], from: [s9], fraction: 0.1' | expect_error brk_unknown 13:27 "no species 's9'"
brk 'to: s3' 'at: [0.5], from: [s1], fraction: 0.1' | expect_error brk_late 13:13 "an event at t = 0.5 is outside (0, t_end = 0.05]"
brk 'to: s3' 'at: [0.0105], from: [s1], fraction: 0.1' | expect_error brk_step 13:13 "is not a whole multiple of solver.dt = 0.001 (heun applies events at step boundaries)"
brk 'to: s3' 'from: [s1], fraction: 0.1' | expect_error brk_no_time 13:7 "needs exactly one of at and every"
brk 'to: s3' 'at: [0.01], from: [s1, s2], fraction: [0.1]' | expect_error brk_fraction_count 13:46 "has 1 entries; it needs one per parent (2) or one number"
brk 'to: s3' 'when: load, at: [0.01], species: [s1], strength: {sigma_ref: 2}, fraction: 0.1' | expect_error brk_load_at 13:7 "when: load takes species, strength and fraction (not at, every or from)"
brk 'to: s3' 'when: load, species: [s1], fraction: 0.1' | expect_error brk_load_strength 13:7 "when: load needs species and strength"
brk 'to: s3' 'when: crush, species: [s1], strength: {sigma_ref: 2}, fraction: 0.1' | expect_error brk_when 13:14 "'crush' is not allowed (allowed: load|reversal)"
brk 'to: s3' 'when: reversal, from: [s1], fraction: 0.1' | expect_error brk_reversal_no_velocity 13:14 "when: reversal needs a velocity with sign changes (velocity.profile: cyclic, table or expression); this scene's is none"
printf 'name: [x\n' | expect_error yaml_syntax 2:1 "(YAML syntax)"
# hostile files are refused at once: aliases (exponential expansion), deep nesting, a second document
{ echo 'a0: &a0 [1,1,1,1,1,1,1,1,1,1]'; for i in 1 2 3 4 5 6 7; do p=$((i-1)); echo "a$i: &a$i [*a$p,*a$p,*a$p,*a$p,*a$p,*a$p,*a$p,*a$p,*a$p,*a$p]"; done; } | expect_error aliases 2:10 "anchors and aliases (*name) are not allowed"
{ printf 'a: '; printf '%.0s[' $(seq 1 200000); } | expect_error deep 1:67 "nesting deeper than 64 levels"
{ good_scene; printf -- '---\ngarbage: [1, 2\n'; } | expect_error two_documents 10:1 "a scene file holds one YAML document"
good_scene | sed 's/^name: cli$/name: ../' | expect_error dots_name 1:7 "name '..' is only dots"
good_scene | sed 's/^species:$/species:\n  law: {alpha: 1e308}/' | expect_error infinite_b 3:8 "non-finite entry" --set flux.pressure=off
good_scene | sed 's/t_end: 0.05, output_dt: 0.01/t_end: 500000.0004, output_dt: 1/' | expect_error fraction_of_step 8:15 "is not a whole multiple of solver.dt"
: | expect_error empty_file 1:1 "the file is empty"
good_scene | expect_error set_range "--set params.C:1:1" "params.C must be > 0 (got -1)" --set params.C=-1
good_scene | expect_error set_not_map "--set params.C.x:1:8" "'C' is not a mapping" --set params.C.x=1
good_scene | expect_error set_unknown2 "--set params.E:1:1" "in params: unknown key 'E'" --set params.E=1

# list elements by index: errors at the index, with the list's length; nothing written
layered_scene() { good_scene | sed 's/  phi: \[0.3, 0.3, 0.4\]/  layers: [{top: 0.5, phi: [1, 0, 0]}, {top: 1, phi: [0, 0.5, 0.5]}]/'; }
layered_scene | expect_error set_index_range "--set initial.layers[2].top:1:15" "index 2 is out of range: initial.layers has 2 elements (indices 0 to 1)" --set 'initial.layers[2].top=0.4'
good_scene | expect_error set_index_sizes "--set species.sizes[3]:1:14" "species.sizes has 3 elements (indices 0 to 2)" --set 'species.sizes[3]=1.1'
good_scene | expect_error set_index_negative "--set species.sizes[-1]:1:14" "negative index [-1]: list elements are counted from 0" --set 'species.sizes[-1]=1.1'
good_scene | expect_error set_index_word "--set species.sizes[last]:1:14" "index [last] is not a whole number" --set 'species.sizes[last]=1.1'
good_scene | expect_error set_index_scalar "--set params.C[0]:1:8" "'C' is not a list (it has no element [0])" --set 'params.C[0]=1'
good_scene | expect_error set_index_nolist "--set breakage.events[0].fraction:1:10" "breakage.events is not given" --set 'breakage.events[0].fraction=0.1'
layered_scene | expect_error set_index_unknown "--set initial.layers[1].tip:1:1" "in initial.layers[1]: unknown key 'tip' (allowed: top, phi)" --set 'initial.layers[1].tip=1'
layered_scene | expect_error set_index_value "--set initial.layers[0].top:1:1" "initial.layers[0].top must be > 0 and <= 1 (got 2)" --set 'initial.layers[0].top=2'
# ... and one element changed alone: a layer's top and a size
layered_scene > layered.yaml
"$SEGCRUSH" run layered.yaml --out runL --quiet --set 'initial.layers[0].top=0.3' --set 'species.sizes[2]=1.1' || bad "indexed --set run"
py_resolved() { /usr/bin/python3 -c "import sys, yaml; print(repr(yaml.safe_load(open(sys.argv[1]))[sys.argv[2]]))" "$@"; }
if [ "$(py_resolved runL/scene.resolved.yaml initial)" = "{'layers': [{'top': 0.3, 'phi': [1, 0, 0]}, {'top': 1, 'phi': [0, 0.5, 0.5]}]}" ] &&
   [ "$(sed -n 's/^  sizes: //p' runL/scene.resolved.yaml)" = "[1.5, 1.2, 1.1]" ] &&
   [ "$(sed -n 4p runL/column.csv | cut -d, -f3-)" = "1,0,0" ] && [ "$(sed -n 5p runL/column.csv | cut -d, -f3-)" = "0,0.5,0.5" ]; then ok
else bad "indexed --set: $(grep -A3 '^initial' runL/scene.resolved.yaml; head -5 runL/column.csv)"; fi

# a sweep over one event's strength by index: each member's scene changes that event alone (the first
# stays as written), and only the weak member breaks coarse grains: at t = 0 their load
# (P0 + 1 - z)(1 + sum B phi) = (2 - z)(1 + 0.3238) (the cubic law's B of coarse over medium, fine,
# dust: 0.378, 0.652, 0.8) exceeds the strength sigma_ref (2/1)^-1 = 2 below z = 0.489: in the 10 cells
# of centre 0.025 .. 0.475, moving 5 % of phi 0.4 in each, 10 x 0.05 x 0.02 = 0.01 of volume
cat > trig.yaml <<'YAML'
name: trig
species: {sizes: [2.0, 1.6, 1.3, 1.0], names: [coarse, medium, fine, dust]}
params: {C: 2, D: 0.05, P0: 1.0}
grid: {nz: 20}
initial: {phi: [0.4, 0.3, 0.2, 0.1]}
time: {t_end: 0.1, output_dt: 0.02}
solver: {method: imex}
breakage:
  fragments: {to: dust}
  events:
    - {when: load, species: [medium], strength: {sigma_ref: 50}, fraction: 0.05}
    - {when: load, species: [coarse], strength: {sigma_ref: 5.36}, fraction: 0.05}
YAML
cat > trig_sweep.yaml <<'YAML'
name: trig_sweep
scene: trig.yaml
vary:
  breakage.events[1].strength.sigma_ref: [4, 50]
YAML
"$SEGCRUSH" sweep trig_sweep.yaml --out sw_trig --quiet 2> sw_trig.err || bad "indexed vary sweep: $(cat sw_trig.err)"
/usr/bin/python3 - <<'PY' 2> sw_trig.py.err
import csv, yaml
rows = {r["member"]: r for r in csv.DictReader(open("sw_trig/sweep.csv"))}
assert sorted(rows) == ["sigma_ref=4", "sigma_ref=50"], sorted(rows)
assert rows["sigma_ref=4"]["breakage.events[1].strength.sigma_ref"] == "4", rows
assert rows["sigma_ref=4"]["events"] == "1" and rows["sigma_ref=50"]["events"] == "0", rows
for m, s in (("sigma_ref=4", 4), ("sigma_ref=50", 50)):
    ev = yaml.safe_load(open("sw_trig/members/%s/scene.resolved.yaml" % m))["breakage"]["events"]
    assert [e["strength"]["sigma_ref"] for e in ev] == [50, s] and ev[1]["species"] == ["coarse"], ev
ev = list(csv.DictReader(open("sw_trig/members/sigma_ref=4/events.csv")))
assert len(ev) == 1 and ev[0]["species"] == "coarse" and ev[0]["cells"] == "10" and float(ev[0]["t"]) == 0, ev
assert abs(float(ev[0]["volume_moved"]) - 0.01) < 1e-15, ev
PY
if [ -s sw_trig.py.err ]; then bad "indexed vary sweep: $(tail -2 sw_trig.py.err)"; else ok; fi
# an index out of range in vary: at the sweep file's key, nothing written
sed 's/events\[1\]/events[2]/' trig_sweep.yaml > trig_far.yaml
"$SEGCRUSH" sweep trig_far.yaml --out sw_far 2> sw_far.err; rc=$?
if [ $rc -eq 2 ] && [ ! -e sw_far ] && grep -q "^trig_far.yaml:4:18: error: index 2 is out of range: breakage.events has 2 elements (indices 0 to 1)" sw_far.err; then ok
else bad "vary index out of range: rc $rc $(cat sw_far.err)"; fi

# missing file and bad options: exit 2, nothing written
"$SEGCRUSH" run nosuch.yaml --out out_nosuch 2> nosuch.err; rc=$?
if [ $rc -eq 2 ] && grep -q "^segcrush: command line: the scene file 'nosuch.yaml' cannot be opened" nosuch.err && [ ! -e out_nosuch ]; then ok; else bad "missing file: rc $rc"; fi
"$SEGCRUSH" run --frobnicate 2> opt.err; rc=$?
if [ $rc -eq 2 ] && grep -q "unknown option '--frobnicate'" opt.err; then ok; else bad "unknown option: rc $rc"; fi
"$SEGCRUSH" --help > help.out; rc=$?
if [ $rc -eq 0 ] && grep -q "usage: segcrush run" help.out && grep -q "exit status" help.out; then ok; else bad "--help: rc $rc"; fi
# every command takes --help (stdout, exit 0)
for c in run check resume sweep fit plot convergence workprec tribreak distance keys; do
  "$SEGCRUSH" $c --help > help_$c.out 2> help_$c.err; rc=$?
  if [ $rc -eq 0 ] && grep -q "usage: segcrush run" help_$c.out && [ ! -s help_$c.err ]; then ok; else bad "$c --help: rc $rc, $(cat help_$c.err)"; fi
done
"$SEGCRUSH" keys > keys.out; rc=$?
if [ $rc -eq 0 ] && grep -q "solver.local_speed" keys.out && grep -q "eigen|gershgorin|field" keys.out; then ok; else bad "keys: rc $rc"; fi

# docs/scenes.md is the parser's own key table
"$SEGCRUSH" keys --markdown > keys.md
if cmp -s keys.md "$(dirname "$SEGCRUSH_TEST_SOURCE")/docs/scenes.md"; then ok; else bad "docs/scenes.md differs from segcrush keys --markdown (regenerate it)"; fi

# a good run: shape of column.csv, exact output times (the doubles nearest k/100, in their shortest
# round-trip text), the resolved scene reproduces it bit for bit
good_scene > good.yaml
"$SEGCRUSH" check good.yaml --set --help > /dev/null 2>&1; rc=$?
if [ $rc -eq 2 ]; then ok; else bad "--set --help: rc $rc, expected 2 (a --set without key=value, not the usage)"; fi
if "$SEGCRUSH" check good.yaml > check.out && grep -q "ok (scene 'cli', 3 species, 10 cells" check.out; then ok; else bad "check"; fi
"$SEGCRUSH" run good.yaml --out runA --quiet; rc=$?
if [ $rc -ne 0 ]; then bad "good run: exit $rc"; fi
lines=$(wc -l < runA/column.csv)
if [ "$lines" -eq $((1 + 6 * 10)) ]; then ok; else bad "column.csv has $lines lines, expected 61"; fi
if [ "$(head -1 runA/column.csv)" = "t,z,s1,s2,s3" ]; then ok; else bad "header $(head -1 runA/column.csv)"; fi
times=$(cut -d, -f1 runA/column.csv | tail -n +2 | uniq | tr '\n' ' ')
if [ "$times" = "0 0.01 0.02 0.03 0.04 0.05 " ]; then ok; else bad "output times: $times"; fi
"$SEGCRUSH" run runA/scene.resolved.yaml --out runB --quiet || bad "rerun of the resolved scene"
if cmp -s runA/column.csv runB/column.csv; then ok; else bad "the resolved scene does not reproduce the run"; fi
grep -q '"exit_status": 0' runA/summary.json && grep -q '"steps": 50' runA/summary.json && grep -q '"rhs_evals": 101' runA/summary.json && ok || bad "summary.json"
# --set reaches the run and the resolved scene
"$SEGCRUSH" run good.yaml --out runC --quiet --set params.P0=0.25 --set solver.local_speed=field || bad "--set run"
if grep -q "P0: 0.25" runC/scene.resolved.yaml && grep -q "local_speed: field" runC/scene.resolved.yaml && ! cmp -s runA/column.csv runC/column.csv; then ok; else bad "--set not applied"; fi
# only the terms a scene enables are built: D = 0 and no pressure leave segregation alone
"$SEGCRUSH" run good.yaml --out runE --quiet --set params.D=0 --set flux.pressure=off || bad "pairwise-only run"
if grep -q '"active_terms": \["segregation"\]' runE/summary.json && grep -q '"active_terms": \["segregation", "diffusion", "pressure"\]' runA/summary.json; then ok; else bad "active terms"; fi
# erk writes at exactly k * output_dt
"$SEGCRUSH" run good.yaml --out runD --quiet --set solver.method=erk || bad "erk run"
times=$(cut -d, -f1 runD/column.csv | tail -n +2 | uniq | tr '\n' ' ')
if [ "$times" = "0 0.01 0.02 0.03 0.04 0.05 " ]; then ok; else bad "erk output times: $times"; fi

# imex and bdf report their Newton and KLU work in summary.json
for m in imex bdf; do
  "$SEGCRUSH" run good.yaml --out run_$m --quiet --set solver.method=$m || bad "$m run"
  if grep -qE '"newton_iters": [1-9][0-9]*' run_$m/summary.json && grep -qE '"klu_factorizations": [1-9]' run_$m/summary.json \
     && grep -qE '"jacobian_evals": [1-9]' run_$m/summary.json && grep -q "\"method\": \"$m\"" run_$m/summary.json; then ok; else bad "$m summary"; fi
done
grep -qE '"rhs_implicit": [1-9]' run_imex/summary.json && ok || bad "imex counts implicit RHS evaluations"
grep -q '"heun_dt_limit_estimate"' runA/summary.json && ok || bad "heun records its limit"

# plots: one PNG per species and the panel, at the sizes asked for (width and height from the IHDR chunk)
png_size() { od -An -tu1 -j16 -N8 "$1" | awk '{ printf "%dx%d", $1*16777216+$2*65536+$3*256+$4, $5*16777216+$6*65536+$7*256+$8 }'; }
"$SEGCRUSH" run good.yaml --out runP --quiet --plot; rc=$?
if [ $rc -eq 0 ] && [ "$(ls runP/plots | tr '\n' ' ')" = "all_species.png phi_s1.png phi_s2.png phi_s3.png terminal_profiles.png " ] \
   && [ "$(png_size runP/plots/phi_s2.png)" = "900x600" ] && [ "$(png_size runP/plots/all_species.png)" = "1800x460" ]; then ok; else bad "run --plot: rc $rc, $(ls runP/plots 2>&1 | tr '\n' ' ')"; fi
"$SEGCRUSH" plot runA --out replot 2> plot.err; rc=$?
if [ $rc -eq 0 ] && [ -s replot/all_species.png ] && [ "$(ls replot | grep -vc segcrush.manifest)" -eq 5 ] && [ ! -e replot/sizes_cdf.png ]; then ok; else bad "plot RUN_DIR: rc $rc"; fi
"$SEGCRUSH" plot nosuchdir 2> plot2.err; rc=$?
if [ $rc -eq 2 ] && grep -q "nosuchdir/scene.resolved.yaml: cannot open" plot2.err && [ ! -e nosuchdir ]; then ok; else bad "plot of a missing run: rc $rc"; fi
head -c 200 runA/column.csv > runBad.csv; mkdir -p runBad && cp runA/scene.resolved.yaml runBad/ && mv runBad.csv runBad/column.csv
"$SEGCRUSH" plot runBad 2> plot3.err; rc=$?
if [ $rc -eq 2 ] && grep -q "column.csv" plot3.err && [ ! -e runBad/plots ]; then ok; else bad "plot of a truncated run: rc $rc $(cat plot3.err)"; fi
# rows cut short: a number that fills the whole line buffer (160 + 32 n
# characters, no comma after it), a row that stops after a fraction
for row in "$(printf '%0255d' 1)" "0,0.1,0.5" "0,0.1,0.5;0.5,0.5"; do
  mkdir -p runCut && cp runA/scene.resolved.yaml runCut/ && { head -1 runA/column.csv; printf '%s' "$row"; } > runCut/column.csv
  "$SEGCRUSH" plot runCut 2> plot4.err; rc=$?
  if [ $rc -eq 2 ] && grep -q "column.csv:2: malformed row" plot4.err && [ ! -e runCut/plots ]; then ok; else bad "plot of a cut row '${row:0:20}': rc $rc $(cat plot4.err)"; fi
  rm -rf runCut
done

# NetCDF: ncdump -h shows the CF structure
# (an earlier csv run's column.csv there is removed: the run's manifest lists it)
"$SEGCRUSH" run good.yaml --out runN --quiet || bad "csv run before the netcdf run"
"$SEGCRUSH" run good.yaml --out runN --quiet --set output.format=netcdf || bad "netcdf run"
"$SEGCRUSH" run good.yaml --out runNP --quiet --plot --set output.format=netcdf 2> np.err; rc=$?
if [ $rc -eq 2 ] && grep -q "plot draws from column.csv" np.err && [ ! -e runNP ]; then ok; else bad "--plot with netcdf only: rc $rc"; fi
hdr=$(ncdump -h runN/run.nc 2>&1)
if [ ! -e runN/column.csv ] && [[ "$hdr" == *"time = UNLIMITED ; // (6 currently)"* ]] && [[ "$hdr" == *"double phi(time, species, z)"* ]] \
   && [[ "$hdr" == *"string species(species)"* ]] && [[ "$hdr" == *'phi:coordinates = "species_size"'* ]] && [[ "$hdr" == *':Conventions = "CF-1.8"'* ]] && [[ "$hdr" == *":P0 = 0.5"* ]]; then ok; else bad "ncdump -h: $hdr"; fi

# difference maps: species matched by name, mismatched runs refused before anything is written
"$SEGCRUSH" plot runA --diff runB --out diffAB 2> /dev/null; rc=$?
if [ $rc -eq 0 ] && [ "$(ls diffAB | tr '\n' ' ')" = "all_species_diff.png diff_s1.png diff_s2.png diff_s3.png segcrush.manifest " ]; then ok; else bad "plot --diff: rc $rc"; fi
"$SEGCRUSH" run good.yaml --out runZ --quiet --set grid.nz=12 || bad "nz 12 run"
"$SEGCRUSH" plot runA --diff runZ --out diffAZ 2> diff.err; rc=$?
if [ $rc -eq 2 ] && grep -q "differ in cells" diff.err && [ ! -e diffAZ ]; then ok; else bad "plot --diff of mismatched runs: rc $rc"; fi

# a breakage run writes events.csv, sizes.csv and its event count
brk 'to: s3' 'every: 0.01, from: [s1, s2], fraction: 0.05' > brk.yaml
"$SEGCRUSH" run brk.yaml --out runBrk --quiet || bad "breakage run"
if [ "$(wc -l < runBrk/events.csv)" -eq 11 ] && [ "$(head -1 runBrk/events.csv)" = "t,kind,species,cells,volume_moved" ] \
   && [ "$(wc -l < runBrk/sizes.csv)" -eq $((1 + 6 * 3)) ] && grep -q '"breakage": {"events": 5,' runBrk/summary.json \
   && tail -1 runBrk/sizes.csv | awk -F, '{ d = $5 - 1; exit !(d < 1e-12 && d > -1e-12) }'; then ok; else bad "breakage outputs"; fi
[ ! -e runA/events.csv ] && ok || bad "a run without breakage writes no events.csv"
# sizes.csv is the depth-integrated volume per class (the mean of column.csv over the cells) and its running
# sum in ascending size: per output, sizes ascending, volume = the column mean, cdf = the running sum of the
# volumes, cdf non-decreasing and its last value 1 to 1e-12 (what sizes_cdf.png draws)
awk -F, -v n=3 -v nz=10 '
  FNR == 1 { file++; next }
  file == 1 { for (k = 3; k <= NF; k++) mean[$1, k - 2] += $k / nz; next }
  { j = (FNR - 2) % n; if (j == 0) { run = 0; last = -1; prev = -1e300 }
    q = substr($2, 2) + 0   # species s<q>: its column in column.csv
    d = $4 - mean[$1, q]; if (d < 0) d = -d; if (d > 1e-14) { print "volume of " $2 " at t " $1 " is " $4 ", column mean " mean[$1, q]; bad = 1 }
    run += $4; d = $5 - run; if (d < 0) d = -d; if (d > 1e-14) { print "cdf of " $2 " at t " $1 " is " $5 ", running sum " run; bad = 1 }
    if ($5 < last - 1e-15) { print "cdf falls at t " $1 " " $2; bad = 1 }
    if ($3 + 0 < prev) { print "sizes not ascending at t " $1; bad = 1 }
    last = $5; prev = $3 + 0
    if (j == n - 1) { d = $5 - 1; if (d < 0) d = -d; if (d > 1e-12) { print "last cdf at t " $1 " is " $5; bad = 1 } ; rows++ } }
  END { if (rows != 6) { print rows " outputs in sizes.csv"; bad = 1 } exit bad }' runBrk/column.csv runBrk/sizes.csv > cdf.err \
  && ok || bad "sizes.csv CDF: $(head -3 cdf.err)"
# a breakage run's pictures: the CDF and the terminal profiles, real PNGs (signature bytes 137 P N G 13 10 26 10)
is_png() { [ -s "$1" ] && [ "$(od -An -tu1 -N8 "$1" | tr -s ' ')" = " 137 80 78 71 13 10 26 10" ]; }
"$SEGCRUSH" plot runBrk 2> /dev/null; rc=$?
if [ $rc -eq 0 ] && is_png runBrk/plots/sizes_cdf.png && is_png runBrk/plots/terminal_profiles.png \
   && [ "$(png_size runBrk/plots/sizes_cdf.png)" = "1000x720" ] && [ "$(png_size runBrk/plots/terminal_profiles.png)" = "1000x720" ]; then ok; else bad "plot of a breakage run: rc $rc, $(ls runBrk/plots 2>&1 | tr '\n' ' ')"; fi
printf 'not a png' > fake.png; ! is_png fake.png && ok || bad "is_png accepts a non-PNG"
# own colour ranges by default (--own-range: the same, accepted as before); --common-range: the shared 0-1 bar,
# a different picture; both together refused; a malformed sizes.csv is refused before anything is drawn
"$SEGCRUSH" plot runBrk --own-range --out ownR 2> /dev/null; rc=$?
"$SEGCRUSH" plot runBrk --common-range --out commonR 2> /dev/null; rc2=$?
if [ $rc -eq 0 ] && [ $rc2 -eq 0 ] && is_png ownR/all_species.png && is_png ownR/sizes_cdf.png && cmp -s ownR/all_species.png runBrk/plots/all_species.png \
   && is_png commonR/all_species.png && ! cmp -s commonR/all_species.png runBrk/plots/all_species.png; then ok; else bad "plot --own-range/--common-range: rc $rc $rc2"; fi
"$SEGCRUSH" plot runBrk --own-range --common-range --out bothR 2> both.err; rc=$?
if [ $rc -eq 2 ] && grep -q "contradict" both.err && [ ! -e bothR ]; then ok; else bad "--own-range --common-range: rc $rc"; fi
mkdir -p runBrkBad && cp runBrk/column.csv runBrk/scene.resolved.yaml runBrkBad/ && head -5 runBrk/sizes.csv > runBrkBad/sizes.csv
"$SEGCRUSH" plot runBrkBad 2> bad_sizes.err; rc=$?
if [ $rc -eq 2 ] && grep -q "sizes.csv: 4 rows is not a whole number of outputs of 3 classes" bad_sizes.err && [ ! -e runBrkBad/plots ]; then ok; else bad "plot with a truncated sizes.csv: rc $rc $(cat bad_sizes.err)"; fi
sed '3s/,s2,/,s9,/; 3s/1.2,/1.7,/' runBrk/sizes.csv > runBrkBad/sizes.csv
"$SEGCRUSH" plot runBrkBad 2> bad_sizes.err; rc=$?
if [ $rc -eq 2 ] && grep -q "rows out of order" bad_sizes.err; then ok; else bad "plot with sizes out of order: rc $rc $(cat bad_sizes.err)"; fi
good_scene > rates.yaml; printf 'breakage:\n  fragments: {to: s3}\n  rates: {k0: 0.5, strength: {sigma_ref: 1.2}}\n' >> rates.yaml
"$SEGCRUSH" run rates.yaml --out runRates --quiet || bad "rates run"
grep -q '"active_terms": \["segregation", "diffusion", "pressure", "breakage_rates"\]' runRates/summary.json && ok || bad "rates term listed"
good_scene | sed 's/^name: cli$/name: cli\nbreakage: {fragments: {to: s3}}/' | expect_error brk_nothing 2:11 "breakage needs events, rates or both"

# the triangle toy model: counts per class and sides, the CDF and its picture
"$SEGCRUSH" tribreak --triangles 10 --p 0.8 --steps 3,10,100 --seed 1 --d10-filter --out tri 2> /dev/null; rc=$?
if [ $rc -eq 0 ] && [ "$(head -1 tri/tribreak.csv)" = "step,class,size,sides,count" ] && [ "$(head -1 tri/cdf.csv)" = "step,size,cdf" ] \
   && [ "$(png_size tri/cdf.png)" = "1000x720" ] && [ "$(grep -c '^3,' tri/tribreak.csv)" -eq 12 ] \
   && awk -F, '$1 == 3 && $2 == 0 { n += $5 } END { exit !(n == 10) }' tri/tribreak.csv; then ok; else bad "tribreak outputs: rc $rc"; fi
# the CDF's last value is all the area; segcrush plot on the directory draws cdf.png again from cdf.csv
awk -F, 'NR > 1 { last[$1] = $3 } END { for (s in last) { d = last[s] - 1; if (d < 0) d = -d; if (d > 1e-12) exit 1 } }' tri/cdf.csv && ok || bad "tribreak cdf does not end at 1"
rm tri/cdf.png; "$SEGCRUSH" plot tri 2> /dev/null; rc=$?
if [ $rc -eq 0 ] && is_png tri/cdf.png && [ ! -e tri/plots ]; then ok; else bad "plot of a tribreak directory: rc $rc"; fi
"$SEGCRUSH" tribreak --steps 3,10,100 --out tri2 2> tri2.err; rc=$?
if [ $rc -eq 1 ] && grep -q "use --d10-filter or fewer steps" tri2.err && grep -q '^10,' tri2/tribreak.csv; then ok; else bad "tribreak without the filter: rc $rc"; fi
"$SEGCRUSH" tribreak --p 1.5 --out tri3 2> tri3.err; rc=$?
if [ $rc -eq 2 ] && [ ! -e tri3 ]; then ok; else bad "tribreak bad p: rc $rc"; fi

# workprec: a row per method and setting, a PNG, the reference check
"$SEGCRUSH" workprec good.yaml --out wp --quiet --methods heun,imex,bdf --tols 1e-3,1e-5 --heun-dts 2 --repeats 1; rc=$?
if [ $rc -eq 0 ] && [ "$(head -1 wp/workprec.csv)" = "method,setting,err_max,err_rms,wall_s,rhs_evals,steps,newton_iters,near_reference" ] \
   && [ "$(grep -c '^heun,dt=' wp/workprec.csv)" -eq 2 ] && [ "$(grep -c '^imex,rtol=' wp/workprec.csv)" -eq 2 ] \
   && [ "$(grep -c '^bdf,rtol=' wp/workprec.csv)" -eq 2 ] && [ "$(wc -l < wp/workprec.csv)" -eq 7 ] \
   && [ "$(head -c 4 wp/workprec.png | od -An -c | tr -d ' ')" = "211PNG" ] && grep -q '"max_difference"' wp/workprec.json; then ok; else bad "workprec: rc $rc"; fi
# tighter tolerance, smaller error (imex and bdf rows: 1e-3 then 1e-5)
awk -F, '$1 == "imex" || $1 == "bdf" { e[$1, n[$1]++] = $3 } END { exit !(e["imex", 1] < e["imex", 0] && e["bdf", 1] < e["bdf", 0]) }' wp/workprec.csv && ok || bad "workprec errors do not fall with the tolerance"
rm wp/workprec.png; "$SEGCRUSH" plot wp 2> /dev/null; rc=$?
if [ $rc -eq 0 ] && [ "$(png_size wp/workprec.png)" = "1000x720" ]; then ok; else bad "plot of a workprec directory: rc $rc"; fi
# the reference's tolerance is fixed (1e-9, not min(--tols) / 1000) and said; a row as tight as the reference (bdf at
# its own rtol: the same run, error 0) is marked as within 10x of the reference's own error, a loose one is not; the
# estimate said first counts heun's steps (t_end / dt for each row: the steps column) and a lower bound for erk's
cat > wpnear.yaml <<'YAML'
name: wpnear
species: {sizes: [1.5, 1.0]}
flux: {pressure: off}
params: {C: 2, D: 0.05}
grid: {nz: 20}
initial: {layers: [{top: 0.4, phi: [1, 0]}, {top: 1, phi: [0, 1]}]}
time: {t_end: 1, output_dt: 0.25}
solver: {method: heun, dt: 1e-3}
YAML
"$SEGCRUSH" workprec wpnear.yaml --out wpn --methods heun,erk,bdf --tols 1e-3,1e-9 --heun-dts 2 --repeats 1 2> wpn.err; rc=$?
heun_est=$(sed -n 's/.*will take about .* s: heun \([0-9]*\) steps over its rows, erk at least \([0-9]*\) steps a row.*/\1 \2/p' wpn.err)
if [ $rc -eq 0 ] && grep -q '^workprec: reference bdf at rtol 1e-09 ' wpn.err \
   && python3 -c 'import json, sys; r = json.load(open(sys.argv[1]))["reference"]; sys.exit(r["rtol"] != 1e-9)' wpn/workprec.json \
   && awk -F, -v est="$heun_est" 'BEGIN { split(est, e, " ") } NR == 1 { next }
        $1 == "heun" { hs += $7 } $1 == "erk" { if ($7 < e[2]) low = 1; ne++ }
        $1 == "bdf" && $2 == "rtol=1e-09" { tight = ($3 == 0 && $9 == 1) } $1 == "bdf" && $2 == "rtol=0.001" { loose = ($9 == 0) }
        END { exit !(e[1] > 0 && hs == e[1] && e[2] > 0 && ne == 2 && !low && tight && loose) }' wpn/workprec.csv \
   && grep -q '^bdf  *rtol=1e-09 .* \*$' wpn.err
then ok; else bad "workprec marks and estimate: rc $rc, estimate '$heun_est', $(tr '\n' ' ' < wpn/workprec.csv 2>&1)"; fi
# --ref-rtol sets it, whatever --tols says
"$SEGCRUSH" workprec wpnear.yaml --out wpr --methods bdf --tols 1e-7,1e-3 --ref-rtol 1e-7 --repeats 1 --quiet; rc=$?
if [ $rc -eq 0 ] && python3 -c 'import json, sys; r = json.load(open(sys.argv[1])); sys.exit(not (r["reference"]["rtol"] == 1e-7 and r["near_reference"] == [{"method": "bdf", "setting": "rtol=1e-07"}]))' wpr/workprec.json \
   && grep -q '^bdf,rtol=1e-07,0,0,.*,1$' wpr/workprec.csv; then ok; else bad "workprec --ref-rtol 1e-7: rc $rc"; fi
"$SEGCRUSH" workprec wpnear.yaml --out wpbad --ref-rtol 0 2> wpbad.err; rc=$?
if [ $rc -eq 2 ] && grep -q -- '--ref-rtol takes a tolerance' wpbad.err && [ ! -e wpbad ]; then ok; else bad "workprec --ref-rtol 0: rc $rc"; fi
"$SEGCRUSH" workprec good.yaml --out wp2 --methods rk4 2> wp2.err; rc=$?
if [ $rc -eq 2 ] && grep -q "unknown method 'rk4'" wp2.err && [ ! -e wp2 ]; then ok; else bad "workprec bad method: rc $rc"; fi

# ---- shear-box keys ----
bi_scene() {
  cat <<'YAML'
name: bi
species: {sizes: [1.5, 1.0], names: [large, small]}
params: {C: 2, D: 0.2, P0: 0.5}
grid: {nz: 10, nx: 4, lx: 2}
initial: {phi: [0.5, 0.5]}
time: {t_end: 0.05, output_dt: 0.01}
solver: {method: heun, dt: 0.0002}
YAML
}
bi_scene | sed 's/names: \[large, small\]/sizes: [1.5, 1.2, 1.0]/; s/sizes: \[1.5, 1.0\], //; s/phi: \[0.5, 0.5\]/phi: [0.3, 0.3, 0.4]/' \
  | sed '/^flux/d' | sed '2a flux: {segregation: asymmetric, kappa: 0.5}' \
  | expect_error asym_three 3:21 "segregation: asymmetric is bi-disperse only; this scene has 3 species"
bi_scene | sed '2a flux: {kappa: 0.5}' | expect_error kappa_alone 3:15 "kappa and A_kappa belong to segregation: asymmetric"
bi_scene | sed '2a flux: {segregation: asymmetric, kappa: 1}' | expect_error kappa_one 3:40 "flux.kappa must be >= 0 and < 1 (got 1)"
bi_scene | sed '2a flux: {shear_rate_B: {B0: 0.3}}' | expect_error srb_no_velocity 3:22 "flux.shear_rate_B needs a velocity profile (velocity.profile is none)"
bi_scene | sed '2a flux: {shear_rate_B: {B0: 0.3}}' | sed '$a velocity: {profile: hyperbolic, U: 20}' \
  | expect_error srb_too_big 3:22 "at the largest shear-rate factor B0 + sqrt|du/dz|"
bi_scene | sed 's/params: {C: 2, D: 0.2, P0: 0.5}/params: {C: 2}\nphysical: {s: 0.1, T: 1, c: 100, rho: 1600}/' \
  | expect_error both_params 3:9 "give either params (C, D, P0) or physical"
bi_scene | sed 's/params: {C: 2, D: 0.2, P0: 0.5}/physical: {s: 0.1, T: 1, c: 100, rho: 1600, C: 3}/' \
  | expect_error physical_C 3:48 "physical.C = 3, but the block gives C = "
bi_scene | sed 's/params: {C: 2, D: 0.2, P0: 0.5}/physical: {s: 0.1, T: 1, rho: 1600}/' \
  | expect_error physical_missing 3:11 "missing required key 'c'"
bi_scene | sed 's/grid: {nz: 10, nx: 4, lx: 2}/grid: {nz: 10}/' | sed '$a output: {field: true}' \
  | expect_error field_1d 8:17 "output.field: true needs a 2D grid (grid.nx > 1)"
bi_scene | sed 's/initial: {phi: \[0.5, 0.5\]}/initial: {phi: [0.5, 0.5], patches: [{x: [1, 3], z: [0, 1], phi: [1, 0]}]}/' \
  | expect_error patch_outside 5:42 "initial.patches[0].x = [1, 3] must be an increasing pair within [0, lx = 2]"
bi_scene | sed 's/initial: {phi: \[0.5, 0.5\]}/initial: {phi: [0.5, 0.5], patches: [{x: [0.1, 0.2], z: [0, 1], phi: [1, 0]}]}/' \
  | expect_error patch_empty 5:38 "initial.patches[0] holds no cell centre"
bi_scene | sed '$a velocity: {profile: table}' | expect_error table_no_file 8:11 "velocity: profile: table needs file"
bi_scene | sed '$a velocity: {profile: table, file: nothere.csv}' | expect_error table_missing 8:34 "file: cannot open"
bi_scene | sed '$a velocity: {profile: plug, file: x.csv}' | expect_error file_not_table 8:33 "velocity.file goes with profile: table"
printf 't,0,1\n0,0,1\n0.01,0,1\n' > short_table.csv
bi_scene | sed '$a velocity: {profile: table, file: short_table.csv}' \
  | expect_error table_short 8:34 "the table covers t in [0, 0.01] but the run needs [0, 0.05]; extend it or set velocity.periodic: true"
# errors inside a CSV name the CSV's line and column, still exit 2 and write nothing
expect_file_error() {
  local name=$1 prefix=$2 want=$3
  cat > "$name.yaml"
  rm -rf "out_$name"
  "$SEGCRUSH" run "$name.yaml" --out "out_$name" > /dev/null 2> "$name.stderr"
  local rc=$? msg
  msg=$(cat "$name.stderr")
  if [ $rc -ne 2 ]; then bad "$name: exit $rc, expected 2 ($msg)"; return; fi
  if [[ "$msg" != *"$prefix: error: "* ]]; then bad "$name: message '$msg' lacks '$prefix: error: '"; return; fi
  if [[ "$msg" != *"$want"* ]]; then bad "$name: message '$msg' lacks '$want'"; return; fi
  if [ -e "out_$name" ]; then bad "$name: output directory was created"; return; fi
  ok
}
printf 't,0,0.5,1\n0,0,0.1,abc\n1,0,0.2,0.4\n' > bad_table.csv
bi_scene | sed '$a velocity: {profile: table, file: bad_table.csv, periodic: true}' \
  | expect_file_error table_bad_cell "bad_table.csv:2:9" "'abc' is not a finite number (column '1'"
printf 't,0,0.5,1\n0,0,0.1,0.2\n0,0,0.2,0.4\n' > bad_times.csv
bi_scene | sed '$a velocity: {profile: table, file: bad_times.csv, periodic: true}' \
  | expect_file_error table_bad_time "bad_times.csv:3:1" "times must increase"
printf 'column,cell,large,small\n0,0,0.5,0.5\n' > short_field.csv
bi_scene | sed 's|initial: {phi: \[0.5, 0.5\]}|initial: {field: short_field.csv}|' \
  | expect_file_error field_short "short_field.csv:1:1" "1 rows for 40 cells (nx 4 x nz 10); every cell must be given once"
printf 'column,cell,large,small\n0,0,0.5,0.5\n3,12,0.5,0.5\n' > bad_cell_field.csv
bi_scene | sed 's|initial: {phi: \[0.5, 0.5\]}|initial: {field: bad_cell_field.csv}|' \
  | expect_file_error field_bad_cell "bad_cell_field.csv:3:3" "column 3, cell 12 is not a cell of the grid (column 0..3, cell 0..9)"
printf 'column,cell,large,small\n0,0,0.5,0.7\n' > bad_sum_field.csv
bi_scene | sed 's|initial: {phi: \[0.5, 0.5\]}|initial: {field: bad_sum_field.csv}|' \
  | expect_file_error field_bad_sum "bad_sum_field.csv:2:5" "the fractions sum to 1.2"
printf 't,0,0.5,x\n0,0,0.1,0.2\n' > bad_header.csv
bi_scene | sed '$a velocity: {profile: table, file: bad_header.csv, periodic: true}' \
  | expect_file_error table_bad_header "bad_header.csv:1:9" "header entry 4, 'x', must be a height in [0, 1]"
mkdir -p a_directory
bi_scene | sed 's|initial: {phi: \[0.5, 0.5\]}|initial: {field: a_directory}|' \
  | expect_error field_directory 5:18 "initial.field: $work/a_directory: the table is a directory; it must be a regular file"
bi_scene | sed 's/params: {C: 2, D: 0.2, P0: 0.5}/physical: {s: 0.1, T: 1e300, c: 1e-10, rho: 1600}/' \
  | expect_error physical_subnormal 3:11 "C must be a positive normal number"
bi_scene | sed 's/C: 2,/C: 1e-310,/' | expect_error params_subnormal 3:13 "params.C = 1e-310 is below the smallest normal number"
# check runs the pre-flight checks too (heun's stability limit)
bi_scene | sed 's/dt: 0.0002/dt: 0.01/' > check_limit.yaml
"$SEGCRUSH" check check_limit.yaml > /dev/null 2> check_limit.stderr
rc=$?
if [ $rc -eq 2 ] && grep -q 'exceeds the explicit diffusion limit' check_limit.stderr; then ok; else bad "check did not refuse heun's dt: exit $rc"; fi
# a 2D run writes field.csv with every cell, and its summary names the active terms with their shares
bi_scene | sed '$a velocity: {profile: cyclic, U: 0.5, T: 0.1}' | sed '$a output: {field: true}' > field2d.yaml
if "$SEGCRUSH" run field2d.yaml --out out_field2d --quiet > /dev/null 2>&1 \
   && [ "$(wc -l < out_field2d/field.csv)" -eq $((1 + 6 * 40)) ] \
   && grep -q '"active_terms": \["segregation", "diffusion", "pressure", "x_transport"\]' out_field2d/summary.json \
   && grep -q '"rhs_time": {"seconds_per_sampled_eval"' out_field2d/summary.json; then ok; else bad "field2d: field.csv rows or summary terms"; fi
# physical input: the resolved scene carries the derived groups and reruns bit for bit
bi_scene | sed 's/params: {C: 2, D: 0.2, P0: 0.5}/physical: {s: 0.1, T: 1, c: 196.2, d: 0.1962, rho: 1600, stress: 784.8}/' > phys.yaml
if "$SEGCRUSH" run phys.yaml --out out_phys --quiet > /dev/null 2>&1 \
   && grep -q '^  C: 2$' out_phys/scene.resolved.yaml && grep -q '"from": "physical"' out_phys/summary.json \
   && ! grep -q '^params' out_phys/scene.resolved.yaml \
   && "$SEGCRUSH" run out_phys/scene.resolved.yaml --out out_phys2 --quiet > /dev/null 2>&1 \
   && cmp -s out_phys/column.csv out_phys2/column.csv; then ok; else bad "physical: resolved scene (derived C) or rerun differs"; fi

# segregation distance: 0.6 for 30 % large wholly below the small, 0 for the fully segregated column
for case in "inverted 0.6" "segregated 0"; do  # inverted: 0.3 of large at the base; bands 0.3 off each way: (0.6 + 0.6) / 2
  set -- $case
  if [ "$1" = inverted ]; then lay='[{top: 0.3, phi: [1, 0]}, {top: 1, phi: [0, 1]}]'; else lay='[{top: 0.7, phi: [0, 1]}, {top: 1, phi: [1, 0]}]'; fi
  bi_scene | sed "s/grid: {nz: 10, nx: 4, lx: 2}/grid: {nz: 10}/; s/initial: {phi: \[0.5, 0.5\]}/initial: {layers: $lay}/" > dist_$1.yaml
  "$SEGCRUSH" run dist_$1.yaml --out out_dist_$1 --quiet > /dev/null 2>&1
  d0=$(sed -n 2p out_dist_$1/segregation.csv | cut -d, -f2)
  if awk -v d="$d0" -v w="$2" 'BEGIN { exit !(d - w < 1e-12 && w - d < 1e-12) }'; then ok; else bad "segregation distance of the $1 column: $d0, expected $2"; fi
done

# an output that cannot be opened: exit 3, and neither this run's nor an earlier run's files stay
bi_scene | sed '$a velocity: {profile: cyclic, U: 0.5, T: 0.1}' | sed '$a output: {field: true}' > blocked.yaml
"$SEGCRUSH" run blocked.yaml --out out_blocked --quiet > /dev/null 2>&1
rm out_blocked/field.csv && mkdir -p out_blocked/field.csv/x
"$SEGCRUSH" run blocked.yaml --out out_blocked --quiet --set velocity.U=0.4 > /dev/null 2> blocked.stderr
rc=$?
if [ $rc -eq 3 ] && grep -q 'field.csv: cannot write' blocked.stderr && [ "$(ls out_blocked)" = field.csv ]; then ok; else bad "blocked output: exit $rc, left $(ls out_blocked | tr '\n' ' ')"; fi

# convergence: the logistic steady state (smooth; B 0.625, D 0.05, no pressure) on nz 25..200. Against the finest
# grid the L1 error falls at second order (25 -> 50), and Richardson's order from consecutive differences, which
# needs no reference, is near 2 too (the minmod limiter keeps second order on this monotone profile: test_logistic
# measures 1.95-1.98 against the exact cell averages)
cat > conv.yaml <<'YAML'
name: logistic
species: {sizes: [1.5, 1.0]}
flux: {pressure: off}
params: {C: 2, D: 0.05}
grid: {nz: 25}
initial: {layers: [{top: 0.4, phi: [1, 0]}, {top: 1, phi: [0, 1]}]}
time: {t_end: 30, output_dt: 30}
solver: {method: heun, dt: 1e-3}
YAML
"$SEGCRUSH" convergence conv.yaml --nz 25,50,100,200 --out convOut --quiet; rc=$?
if [ $rc -eq 0 ] && [ "$(head -1 convOut/convergence.csv)" = "nz,err_max,err_l1,observed_order,richardson_order,err_l1_mean,final_err_max,final_err_l1" ] && is_png convOut/convergence.png \
   && awk -F, 'NR == 2 { o1 = $4; r1 = $5; e25 = $3 } NR == 3 { r2 = $5; e50 = $3 } NR == 5 { last = $3 }
       END { exit !(o1 > 1.85 && o1 < 2.15 && r1 > 1.8 && r1 < 2.2 && r2 > 1.8 && r2 < 2.2 && e25 > e50 && last == 0) }' convOut/convergence.csv
then ok; else bad "convergence: rc $rc, $(cat convOut/convergence.csv 2>&1 | tr '\n' ' ')"; fi
# a column already mixed at t_end (two species of one size: diffusion alone, D 0.1, t_end 40): the final state
# agrees across grids to ~1e-10, while the profile on the way there does not. The error is the max over the output
# times; checked against the runs' own column.csv (nz 20 against nz 80 averaged onto 20 cells), and the
# final-state error, all the tool reported before, stays tiny
cat > mixed.yaml <<'YAML'
name: mixing
species: {sizes: [1.0, 1.0]}
flux: {pressure: off}
params: {C: 2, D: 0.1}
grid: {nz: 20}
initial: {layers: [{top: 0.5, phi: [1, 0]}, {top: 1, phi: [0, 1]}]}
time: {t_end: 40, output_dt: 1}
solver: {method: erk}
YAML
"$SEGCRUSH" convergence mixed.yaml --nz 20,40,80 --out convMixed --quiet; rc=$?
for nz in 20 80; do
  "$SEGCRUSH" run mixed.yaml --out mixed$nz --quiet --set grid.nz=$nz --set solver.rtol=1e-9 --set solver.atol=1e-12 > /dev/null
done
# max over t of sum over species of sum_i |c20 - mean of four c80 cells| dz (dz = 1/20)
l1_by_hand=$(awk -F, 'FNR == 1 { f++; next } f == 1 { a[$1, int((FNR - 2) % 20)] = $3 SUBSEP $4; next }
  { i = int((FNR - 2) % 80 / 4); s[$1, i, 1] += $3 / 4; s[$1, i, 2] += $4 / 4; ts[$1] = 1 }
  END { m = 0; for (t in ts) { e = 0; for (i = 0; i < 20; i++) { split(a[t, i], v, SUBSEP)
          e += (v[1] > s[t, i, 1] ? v[1] - s[t, i, 1] : s[t, i, 1] - v[1]) + (v[2] > s[t, i, 2] ? v[2] - s[t, i, 2] : s[t, i, 2] - v[2]) }
        if (e / 20 > m) m = e / 20 } printf "%.17g", m }' mixed20/column.csv mixed80/column.csv)
if [ $rc -eq 0 ] && awk -F, -v h="$l1_by_hand" 'NR == 2 { e = $3; fin = $8; emax = $2 }
     END { d = e - h; if (d < 0) d = -d; exit !(h > 1e-4 && d < 1e-9 * h && fin < 1e-8 && emax > 1e-4) }' convMixed/convergence.csv
then ok; else bad "convergence of a column mixed at t_end: rc $rc, by hand $l1_by_hand, $(sed -n 2p convMixed/convergence.csv)"; fi
# --observable: the same grids compared by one observable at every output (the centroid of s1, which
# rises from 0.25 to 0.5 as the column mixes): err_max of nz 20 is max over t of |centroid20 - centroid80|,
# by hand from the runs' observables.csv
cat >> mixed.yaml <<'YAML'
observe: [{name: s1_height, kind: centroid, species: s1}]
YAML
"$SEGCRUSH" convergence mixed.yaml --nz 20,40,80 --observable s1_height --out convObs --quiet; rc=$?
for nz in 20 80; do
  "$SEGCRUSH" run mixed.yaml --out mixedObs$nz --quiet --set grid.nz=$nz --set solver.rtol=1e-9 --set solver.atol=1e-12 > /dev/null
done
obs_by_hand=$(paste -d, mixedObs20/observables.csv mixedObs80/observables.csv | awk -F, 'NR > 1 { d = $2 - $4; if (d < 0) d = -d; if (d > m) m = d }
  END { printf "%.17g", m }')
if [ $rc -eq 0 ] && awk -F, -v h="$obs_by_hand" 'NR == 2 { d = $2 - h; if (d < 0) d = -d; exit !(h > 1e-5 && d <= 1e-9 * h) }' convObs/convergence.csv
then ok; else bad "convergence --observable: rc $rc, by hand $obs_by_hand, $(sed -n 2p convObs/convergence.csv 2>&1)"; fi
"$SEGCRUSH" convergence mixed.yaml --nz 20,40,80 --observable nothing --out convObsBad --quiet 2> convObs.err; rc=$?
if [ $rc -eq 2 ] && grep -q "observes no such quantity (its observe: list has s1_height)" convObs.err && [ ! -e convObsBad ]; then ok
else bad "convergence --observable nothing: rc $rc $(cat convObs.err)"; fi
"$SEGCRUSH" convergence conv.yaml --nz 25,40,100 --out convBad --quiet 2> conv.err; rc=$?
if [ $rc -eq 2 ] && grep -q 'multiple of the first' conv.err && [ ! -e convBad ]; then ok; else bad "convergence --nz 25,40,100: rc $rc"; fi
"$SEGCRUSH" convergence conv.yaml --nz 25,x --out convBad --quiet 2> conv.err; rc=$?
if [ $rc -eq 2 ] && grep -q 'segcrush: convergence: --nz' conv.err && [ ! -e convBad ]; then ok; else bad "convergence --nz 25,x: rc $rc"; fi

# x-z snapshots of a 2D run: a patch of large grains in the first half of the box, plug advection; one picture per
# time asked for (the nearest output), every output as a frame with --frames; a 1D run and a run without
# field.csv are refused with nothing written
bi_scene | sed 's/initial: {phi: \[0.5, 0.5\]}/initial: {phi: [0.5, 0.5], patches: [{x: [0, 1], z: [0, 1], phi: [0.8, 0.2]}]}/' \
  | sed '$a velocity: {profile: plug, U: 1}' | sed '$a output: {field: true}' > snap.yaml
"$SEGCRUSH" run snap.yaml --out runSnap --quiet || bad "2D field run"
"$SEGCRUSH" plot runSnap --snapshots 0,0.031,1 --frames --out snapOut 2> snap.err; rc=$?
if [ $rc -eq 0 ] && is_png snapOut/snapshot_t0.png && is_png snapOut/snapshot_t0.03.png && is_png snapOut/snapshot_t0.05.png \
   && [ "$(ls snapOut | grep -c '^snapshot_')" -eq 3 ] && [ "$(ls snapOut/frames | grep -c '^frame_....\.png$')" -eq 6 ] && is_png snapOut/frames/frame_0005.png \
   && [ "$(head -c 6 snapOut/frames/animation.gif)" = GIF89a ] \
   && grep -q 'ffmpeg -framerate 10 -i snapOut/frames/frame_%04d.png' snap.err \
   && [ "$(png_size snapOut/snapshot_t0.png)" = "1200x460" ] && ! cmp -s snapOut/snapshot_t0.png snapOut/snapshot_t0.05.png; then ok
else bad "plot --snapshots: rc $rc, $(ls snapOut 2>&1 | tr '\n' ' ')"; fi
"$SEGCRUSH" plot runA --snapshots 0 --out snap1D 2> snap1.err; rc=$?
if [ $rc -eq 2 ] && grep -q '1D run' snap1.err && [ ! -e snap1D ]; then ok; else bad "--snapshots of a 1D run: rc $rc"; fi
"$SEGCRUSH" plot runSnap --snapshots 0,x --out snapBad 2> snapb.err; rc=$?
if [ $rc -eq 2 ] && grep -q 'snapshots takes' snapb.err && [ ! -e snapBad ]; then ok; else bad "--snapshots 0,x: rc $rc"; fi

# failure modes found by an audit: refusals at a place the user wrote, saying what is wrong
cat > audit.yaml <<'YAML'
name: audit
species: {sizes: [8, 1], names: [big, dust]}
grid: {nz: 10}
initial: {phi: [0.5, 0.5]}
time: {t_end: 0.1}
solver: {method: erk}
YAML
# |B| > 1 from the default law: at species.sizes, not at an implicit node
expect_error audit_B 2:18 "|B| = 22.4" < audit.yaml
# heun by default without dt: at the scene, not at a default node
sed 's/solver: {method: erk}/flux: {pressure: off}/' audit.yaml | expect_error audit_dt 1:1 "method heun (the default) takes a fixed step"
# an every schedule with no time in it
sed 's/solver: {method: erk}/solver: {method: erk}\nflux: {pressure: off}\nbreakage: {fragments: {to: dust}, events: [{every: 0.01, from_time: 0.08, until: 0.02, from: [big], fraction: 0.1}]}/' audit.yaml \
  | expect_error audit_empty 8:52 "gives no event time (from_time is after until)"
# species named like the tables' columns
sed 's/names: \[big, dust\]/names: [big, z]/' audit.yaml | expect_error audit_name 2:39 "species name 'z' is a column of the output tables"
sed 's/names: \[big, dust\]/names: [cell, dust]/' audit.yaml | expect_error audit_name2 2:34 "species name 'cell' is a column"
# subnormal numbers say so
sed 's/time: {t_end: 0.1}/time: {t_end: 1e-320}/' audit.yaml | expect_error audit_subnormal 5:15 "t_end = 1e-320 is below the smallest normal number"
# --out with a newline
"$SEGCRUSH" run audit.yaml --out "$(printf 'a\nb')" --set flux.pressure=off 2> nl.err; rc=$?
if [ $rc -eq 2 ] && grep -q -- "--out: a directory name with a newline is not allowed" nl.err && [ ! -e a ]; then ok; else bad "--out with a newline: rc $rc $(cat nl.err)"; fi
# a missing scene file and a directory given as one: said as the command line's
"$SEGCRUSH" check no_such_scene.yaml 2> ns.err; rc=$?
if [ $rc -eq 2 ] && grep -q "^segcrush: command line: the scene file 'no_such_scene.yaml' cannot be opened: No such file or directory" ns.err; then ok; else bad "missing scene: rc $rc $(cat ns.err)"; fi
mkdir -p adir
"$SEGCRUSH" run adir 2> dir.err; rc=$?
if [ $rc -eq 2 ] && grep -q "^segcrush: command line: the scene file 'adir' is a directory" dir.err; then ok; else bad "directory as scene: rc $rc $(cat dir.err)"; fi

# a six-line scene asking for more memory than the machine has: refused at once, before allocating
cat > huge_in.yaml <<'YAML'
name: huge
species: {sizes: [10, 9, 8, 7, 6, 5, 4, 3, 2, 1.5]}
flux: {pressure: off}
grid: {nz: 10000, nx: 10000}
initial: {phi: [0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1]}
time: {t_end: 1}
solver: {method: erk}
YAML
expect_error huge 4:23 "cells of 10 species need about 206 GB with method erk" < huge_in.yaml
sed 's/method: erk/method: heun, dt: 1e-12/' huge_in.yaml | expect_error huge_heun 4:23 "cells of 10 species need about 86.4 GB with method heun (864 bytes per cell"
# outputs that would not fit on the disk: a warning from check (about 3e4 GB of CSV)
"$SEGCRUSH" check huge_in.yaml --set grid.nx=1 --set time.output_dt=1e-7 > huge.out 2> huge.err; rc=$?
if [ $rc -eq 0 ] && grep -q "warning: huge: the outputs would take about 3e+04 GB" huge.err; then ok; else bad "disk warning: rc $rc $(cat huge.err)"; fi

# --restart-at T: the integrator restarted after the output at T as a resume from a checkpoint there
# starts it, so that a resumed erk run can be compared byte for byte (and a run without it differs)
good_scene | sed 's/method: heun, dt: 0.001/method: erk, rtol: 1e-6/' > erk.yaml
"$SEGCRUSH" run erk.yaml --out rs_ref --restart-at 0.02 --quiet || bad "--restart-at run"
"$SEGCRUSH" run erk.yaml --out rs_ck --set time.t_end=0.02 --checkpoint-every 0.02 --quiet &&
  "$SEGCRUSH" resume rs_ck --set time.t_end=0.05 --quiet || bad "the run to t = 0.02 and its resume"
"$SEGCRUSH" run erk.yaml --out rs_plain --quiet || bad "erk run"
if cmp -s rs_ref/column.csv rs_ck/column.csv && ! cmp -s rs_ref/column.csv rs_plain/column.csv; then ok
else bad "--restart-at 0.02 is not the resumed run, or no restart made a difference"; fi
for T in 0.025 0.05 0 x; do
  "$SEGCRUSH" run erk.yaml --out rs_bad --restart-at $T 2> rs_bad.err; rc=$?
  if [ $rc -eq 2 ] && [ ! -e rs_bad ] && grep -q -- "--restart-at" rs_bad.err; then ok; else bad "--restart-at $T: rc $rc $(cat rs_bad.err)"; fi
done
grep -q -- "--restart-at 0.025 is not an output time before time.t_end = 0.05 (the outputs are the multiples of time.output_dt = 0.01)" rs_bad.err ||
  "$SEGCRUSH" run erk.yaml --out rs_bad --restart-at 0.025 2>&1 | grep -q "is not an output time before time.t_end = 0.05" && ok || bad "--restart-at message"

pass=$(grep -c P "$work/results")
fail=$(grep -c F "$work/results")
echo "cli_test: $pass passed, $fail failed"
[ $fail -eq 0 ]
