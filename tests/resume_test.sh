#!/usr/bin/env bash
# segcrush resume and signals, as a user meets them (docs/checkpoint.md):
#  - SIGTERM to a running process: exit 143, summary.json valid JSON with
#    status interrupted, run.nc readable by ncdump; resume to the end gives
#    the uninterrupted run's bytes (heun);
#  - refusals (a model key changed, the scene edited, a corrupt or missing
#    checkpoint): exit 2 with the reason, and no file in the directory changes;
#  - a later t_end extends a finished run without a gap or a duplicate;
#  - a physical scene's outputs carry time in seconds and heights in metres.
set -u
. "$(dirname "$0")/shlib.sh" "$1"
sums() { (cd "$1" && find . -type f | sort | xargs sha256sum); }

scene="$cases/thesis/parity_bi.yaml"
long=(--set time.t_end=80 --set output.format=both --checkpoint-every 5)

# the uninterrupted reference
"$bin" run "$scene" --out ref "${long[@]}" --quiet || bad "reference run failed"

# SIGTERM while it runs
"$bin" run "$scene" --out term "${long[@]}" --quiet &
pid=$!
for _ in $(seq 1 400); do [ -f term/checkpoint.nc ] && break; sleep 0.02; done
kill -TERM "$pid" # right after its first checkpoint: well inside the run
wait "$pid"
rc=$?
[ "$rc" = 143 ] && ok || bad "SIGTERM: exit $rc, not 143"
if $py -c 'import json,sys; d=json.load(open(sys.argv[1])); sys.exit(0 if d["status"]=="interrupted" and d["signal"]==15 and d["exit_status"]==143 and "resume" in d else 1)' term/summary.json; then ok; else bad "SIGTERM: summary.json is not valid JSON saying interrupted by signal 15"; fi
ncdump -h term/run.nc > /dev/null 2>&1 && ok || bad "SIGTERM: run.nc is not readable by ncdump"
[ ! -e term/run.nc.tmp ] && ok || bad "SIGTERM: run.nc.tmp left behind"
t_stop=$($py -c 'import json; print(json.load(open("term/summary.json"))["final_time"])')
$py -c "import sys; sys.exit(0 if 0 < $t_stop < 80 else 1)" && ok || bad "SIGTERM: stopped at t = $t_stop, not inside the run"
"$bin" resume term --quiet && ok || bad "resume after SIGTERM failed"
for f in column.csv segregation.csv; do cmp -s ref/$f term/$f && ok || bad "resumed $f differs from the uninterrupted run"; done
[ "$(ncdump -v phi,time ref/run.nc | sed -n '/^data:/,$p')" = "$(ncdump -v phi,time term/run.nc | sed -n '/^data:/,$p')" ] && ok || bad "resumed run.nc data differ"
$py -c 'import json,sys; d=json.load(open(sys.argv[1])); sys.exit(0 if d["status"]=="completed" and d["final_time"]==80 else 1)' term/summary.json && ok || bad "resumed summary.json does not say completed at t = 80"

# the same signal twice at once (as timeout(1) sends it to the process and
# then to its group): one request, the run stops as cleanly as after one
for how in kill timeout; do
  if [ "$how" = kill ]; then
    "$bin" run "$scene" --out twice "${long[@]}" --quiet &
    pid=$!
    for _ in $(seq 1 400); do [ -f twice/checkpoint.nc ] && break; sleep 0.02; done
    kill -TERM "$pid"
    sleep 0.005 # two signals sent at once are merged by the kernel; this one arrives while the run stops
    kill -TERM "$pid"
    wait "$pid"
    rc=$?
  else
    rm -rf twice
    timeout --preserve-status 1 "$bin" run "$scene" --out twice "${long[@]}" --set time.t_end=2000 --quiet
    rc=$?
  fi
  [ "$rc" = 143 ] && ok || bad "doubled SIGTERM ($how): exit $rc, not 143"
  $py -c 'import json,sys; d=json.load(open(sys.argv[1])); sys.exit(0 if d["status"]=="interrupted" else 1)' twice/summary.json && ok || bad "doubled SIGTERM ($how): summary.json does not say interrupted"
  [ ! -e twice/summary.json.tmp ] && [ ! -e twice/run.nc.tmp ] && ok || bad "doubled SIGTERM ($how): temporary files left: $(ls twice)"
done

# refusals: exit 2, a reason, nothing changed
refuse() { # what, expected words, resume arguments...
  local what="$1" words="$2"
  shift 2
  local before after out rc
  before=$(sums ref)
  out=$("$bin" resume ref "$@" 2>&1)
  rc=$?
  after=$(sums ref)
  [ "$rc" = 2 ] && ok || bad "$what: exit $rc, not 2 ($out)"
  case "$out" in *"$words"*) ok ;; *) bad "$what: message lacks '$words': $out" ;; esac
  [ "$before" = "$after" ] && ok || bad "$what: the directory changed"
}
refuse "changed B" "cannot change on resume" --set 'species.B=[[0, 0.5], [-0.5, 0]]' --set time.t_end=90
refuse "changed nz" "cannot change on resume" --set grid.nz=40 --set time.t_end=90
refuse "nothing left" "nothing is left to run"
cp ref/scene.resolved.yaml "$work/scene.keep"
sed -i 's/C: 2/C: 3/' ref/scene.resolved.yaml
refuse "edited scene" "is not the scene the checkpoint was written with" --set time.t_end=90
cp "$work/scene.keep" ref/scene.resolved.yaml
cp ref/checkpoint.nc "$work/ck.keep"
# one byte of the stored state flipped (found by its bytes in the file)
$py - ref/checkpoint.nc <<'PY'
import sys, subprocess, struct
path = sys.argv[1]
cdl = subprocess.run(["ncdump", "-p", "17,17", "-v", "state", path], capture_output=True, text=True).stdout
vals = [float(x) for x in cdl.split("state =")[1].split(";")[0].replace("\n", " ").split(",")]
blob = open(path, "rb").read()
at = blob.find(struct.pack("<%dd" % len(vals), *vals))
assert at >= 0, "state bytes not found"
b = bytearray(blob)
b[at + 3] ^= 0x10
open(path, "wb").write(bytes(b))
PY
refuse "corrupt checkpoint" "corrupt" --set time.t_end=90
mv "$work/ck.keep" ref/checkpoint.nc
mv ref/checkpoint.nc "$work/ck.keep"
refuse "missing checkpoint" "no checkpoint" --set time.t_end=90
mv "$work/ck.keep" ref/checkpoint.nc

# a later t_end extends the finished run: the same as one run to the later end
"$bin" run "$scene" --out longer --set time.t_end=100 --set output.format=both --checkpoint-every 5 --quiet || bad "the longer run failed"
"$bin" resume ref --set time.t_end=100 --quiet && ok || bad "resume --set time.t_end=100 failed"
for f in column.csv segregation.csv; do cmp -s ref/$f longer/$f && ok || bad "extended $f differs from one run to t = 100"; done
rows=$($py -c "import csv; t=[float(r['t']) for r in csv.DictReader(open('ref/segregation.csv'))]; d=[b-a for a,b in zip(t,t[1:])]; print(len(t), min(d) > 0.0099 and max(d) < 0.0101)")
[ "$rows" = "10001 True" ] && ok || bad "extended segregation.csv: $rows (want 10001 rows 0.01 apart)"

# a physical scene carries time in seconds and heights in metres beside the
# non-dimensional ones: t_s = T t, z_m = s z (here T = 2 s, s = 0.25 m)
cat > phys.yaml <<'YAML'
name: phys
species: {sizes: [1.5, 1.0]}
physical: {s: 0.25, T: 2, c: 80, d: 0.5, rho: 1600, stress: 2000}
grid: {nz: 8}
initial: {phi: [0.5, 0.5]}
time: {t_end: 1, output_dt: 0.25}
solver: {method: erk}
breakage: {fragments: {to: s2}, events: [{at: [0.5], from: [s1], fraction: 0.1}]}
output: {format: both}
YAML
"$bin" run phys.yaml --out phys --quiet || bad "physical run failed"
$py - phys <<'PY' && ok || bad "physical scene: t_s / z_m columns wrong"
import csv, sys
d = sys.argv[1]
col = list(csv.DictReader(open(d + "/column.csv")))
assert col and all(abs(float(r["t_s"]) - 2 * float(r["t"])) <= 1e-15 * max(1, float(r["t_s"])) for r in col)
assert all(abs(float(r["z_m"]) - 0.25 * float(r["z"])) <= 1e-16 for r in col)
for name in ("segregation.csv", "events.csv", "sizes.csv"):
    rows = list(csv.DictReader(open(d + "/" + name)))
    assert rows and all(float(r["t_s"]) == 2 * float(r["t"]) for r in rows), name
PY
ncdump -v time_seconds,z_metres phys/run.nc | grep -q 'time_seconds = 0, 0.5, 1, 1.5, 2 ;' && ok || bad "run.nc time_seconds wrong"
ncdump -h phys/run.nc | grep -q 'z_metres:units = "m"' && ok || bad "run.nc z_metres has no unit m"
"$bin" run "$scene" --out nophys --set time.t_end=0.1 --quiet
head -1 nophys/column.csv | grep -q '_s' && bad "a non-physical scene has dimensional columns" || ok

finish resume_test
