#!/usr/bin/env bash
# segcrush sweep: grid and zip expansion (counts, names, values in the
# member scenes); members bit-identical to `segcrush run` of their resolved
# scenes; a failing member is recorded, the others run, exit 1; resume skips
# completed unchanged members and reruns changed and failed ones; a bad key
# in one member is refused before anything runs, at its file:line:col;
# -j 2 writes what -j 1 writes. With --mpi MPIEXEC only: 3 MPI ranks write
# what -j 1 writes.
#   sweep_test.sh path/to/segcrush [--mpi path/to/mpiexec]
set -u
SEGCRUSH=$(realpath "${1:?usage: sweep_test.sh path/to/segcrush [--mpi mpiexec]}")
MPIEXEC=
[ "${2:-}" = "--mpi" ] && MPIEXEC=${3:?--mpi needs the mpiexec path}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work" || exit 1
: > "$work/results"
ok() { echo P >> "$work/results"; }
bad() { echo F >> "$work/results"; echo "FAIL: $*" >&2; }
check() { if eval "$2"; then ok; else bad "$1"; fi; }
py() { /usr/bin/python3 -c "$@"; }
summary() {
  pass=$(grep -c P "$work/results"); fail=$(grep -c F "$work/results")
  echo "sweep_test: $pass passed, $fail failed"
  [ "$fail" -eq 0 ]
}


mkdir -p cases/sub
cat > cases/sub/base.yaml <<'YAML'
name: tiny
species: {sizes: [1.5, 1.0], names: [large, small]}
params: {C: 2, D: 0.2, P0: 0.5}
grid: {nz: 20}
initial: {phi: [0.5, 0.5]}
time: {t_end: 0.1, output_dt: 0.02}
solver: {method: heun, dt: 0.001}
YAML
# the base scene relative to the sweep file; a grid of 2 x 3, two explicit
# members (one with a list value), one of them failing at run time (exit 1)
cat > cases/grid.yaml <<'YAML'
name: g
scene: sub/base.yaml
vary:
  params.D: [0.1, 0.3]
  params.P0: [0.1, 0.2, 0.5]
members:
  - {name: wide, set: {params.C: 4, species.sizes: [2, 1]}}
  - {name: stops, set: {solver.method: erk, solver.max_steps: 2}}
YAML

# ---- grid expansion, -j 1 ----
"$SEGCRUSH" sweep cases/grid.yaml --out j1 --quiet 2> j1.stderr
rc=$?
check "grid sweep with a failing member exits 1 (got $rc: $(cat j1.stderr))" '[ $rc -eq 1 ]'
check "the failing member says why on stderr" 'grep -q "member stops: .*max_steps" j1.stderr'
members=$(cd j1/members 2>/dev/null && ls | tr '\n' ' ')
check "grid: 6 + 2 members, named by their values (got: $members)" \
  '[ "$members" = "D=0.1_P0=0.1 D=0.1_P0=0.2 D=0.1_P0=0.5 D=0.3_P0=0.1 D=0.3_P0=0.2 D=0.3_P0=0.5 stops wide " ]'
check "grid: member D=0.3_P0=0.2 runs D = 0.3, P0 = 0.2" \
  'grep -q "^  D: 0.3$" j1/members/D=0.3_P0=0.2/scene.resolved.yaml && grep -q "^  P0: 0.2$" j1/members/D=0.3_P0=0.2/scene.resolved.yaml'
check "explicit member: its set (a list value too) is in its scene" \
  'grep -q "^  C: 4$" j1/members/wide/scene.resolved.yaml && grep -q "sizes: \[2, 1\]" j1/members/wide/scene.resolved.yaml'
check "a member's scene name is the member name" 'grep -q "^name: \"D=0.1_P0=0.5\"" j1/members/D=0.1_P0=0.5/scene.resolved.yaml'
py '
import csv, json, sys
rows = list(csv.DictReader(open("j1/sweep.csv")))
want = ["member", "params.D", "params.P0", "params.C", "species.sizes", "solver.method", "solver.max_steps",
        "status", "exit", "reason", "dir", "wall_s", "steps", "rhs_evals", "segregation_distance",
        "max_sum_error", "max_mass_drift", "events"]
assert list(rows[0].keys()) == want, list(rows[0].keys())
assert len(rows) == 8
by = {r["member"]: r for r in rows}
assert by["D=0.3_P0=0.5"]["params.D"] == "0.3" and by["D=0.3_P0=0.5"]["params.P0"] == "0.5"
# a list value only in sweep.json; scalars as they are
assert by["wide"]["species.sizes"] == "" and by["wide"]["params.D"] == "0.2" and by["wide"]["params.C"] == "4"
assert by["stops"]["solver.method"] == "erk" and by["stops"]["solver.max_steps"] == "2"
assert by["stops"]["status"] == "failed" and by["stops"]["exit"] == "1" and "max_steps" in by["stops"]["reason"]
for m, r in by.items():
    if m != "stops":
        assert r["status"] == "completed" and r["exit"] == "0" and r["reason"] == "completed", r
        assert r["steps"] == "100" and r["dir"] == "members/" + m, r
        assert 0 < float(r["segregation_distance"]) < 1 and float(r["max_sum_error"]) < 1e-12
j = json.load(open("j1/sweep.json"))
assert j["total"] == 8 and j["completed"] == 7 and j["failed"] == 1 and len(j["members"]) == 8
assert j["members"][0]["values"]["params.D"] == "0.1" and "vary:" in j["sweep_text"]
assert [m["values"]["species.sizes"] for m in j["members"] if m["member"] == "wide"] == ["[2, 1]"]
assert all(m["labels"] == {} and "observables" not in m for m in j["members"])
' 2> py.err
check "sweep.csv and sweep.json: columns, rows, values, statuses ($(tail -1 py.err))" '[ ! -s py.err ]'

# ---- every member is bit-identical to segcrush run of its resolved scene ----
same=0
for m in D=0.1_P0=0.1 D=0.3_P0=0.5 wide; do
  "$SEGCRUSH" run "j1/members/$m/scene.resolved.yaml" --out "single_$m" --quiet &&
    cmp -s "j1/members/$m/column.csv" "single_$m/column.csv" &&
    cmp -s "j1/members/$m/segregation.csv" "single_$m/segregation.csv" && same=$((same + 1))
done
check "members bit-identical to single runs ($same of 3)" '[ $same -eq 3 ]'

# ---- -j 2 writes what -j 1 writes ----
# compare_dirs A B: every member's files and sweep.csv apart from wall_s
compare_dirs() {
  local a=$1 b=$2 n=0 m f
  for m in $(cd "$a/members" && ls); do
    for f in column.csv segregation.csv; do
      cmp -s "$a/members/$m/$f" "$b/members/$m/$f" && n=$((n + 1))
    done
    diff -q <(sed 's#^  dir: .*##' "$a/members/$m/scene.resolved.yaml") \
            <(sed 's#^  dir: .*##' "$b/members/$m/scene.resolved.yaml") > /dev/null && n=$((n + 1))
  done
  py '
import csv, sys
a, b = (list(csv.DictReader(open(p + "/sweep.csv"))) for p in sys.argv[1:3])
for r in a + b: r.pop("wall_s")
sys.exit(0 if a == b else 1)' "$a" "$b" && n=$((n + 1))
  echo $n
}
# ---- MPI: 3 ranks write what -j 1 writes ----
if [ -n "$MPIEXEC" ]; then
  "$MPIEXEC" --allow-run-as-root --oversubscribe -n 3 "$SEGCRUSH" sweep cases/grid.yaml --out mpi --quiet 2> mpi.stderr
  rc=$?
  check "mpirun -n 3 exits 1 for the failing member (got $rc: $(head -3 mpi.stderr))" '[ $rc -eq 1 ]'
  n=$(compare_dirs j1 mpi)
  check "MPI, 3 ranks: the same member files and sweep.csv as -j 1 ($n of 25)" '[ "$n" -eq 25 ]'
  summary
  exit
fi


"$SEGCRUSH" sweep cases/grid.yaml --out j2 -j 2 --quiet 2> j2.stderr
rc=$?
check "-j 2 exits 1 too (got $rc)" '[ $rc -eq 1 ]'
n=$(compare_dirs j1 j2)
check "-j 2: the same member files and sweep.csv as -j 1 ($n of 25)" '[ "$n" -eq 25 ]'

# ---- resume: completed unchanged members are skipped, changed and failed ones rerun ----
stamp() { stat -c %Y.%y "j1/members/$1/column.csv"; }
before_a=$(stamp D=0.1_P0=0.1) before_w=$(stamp wide)
sleep 0.01
sed -i 's/params.C: 4/params.C: 5/' cases/grid.yaml
"$SEGCRUSH" sweep cases/grid.yaml --out j1 2> resume.stderr
rc=$?
check "resume: exit 1 (the failing member reran and failed again; got $rc)" '[ $rc -eq 1 ]'
check "resume: 6 of 8 skipped ($(grep skipped resume.stderr | head -1))" 'grep -q "6 of 8 members completed before" resume.stderr'
check "resume: an unchanged member is not rerun" '[ "$(stamp D=0.1_P0=0.1)" = "$before_a" ]'
check "resume: the changed member is rerun with its new value" \
  '[ "$(stamp wide)" != "$before_w" ] && grep -q "^  C: 5$" j1/members/wide/scene.resolved.yaml'
check "resume: the progress line counts the skipped" 'grep -q "8/8 done, 0 running, 1 failed, 6 skipped" resume.stderr'

# ---- solver.dt: auto (heun): a P0 sweep that a fixed dt of 0.001 cannot run ----
cat > cases/auto.yaml <<'YAML'
name: a
scene: sub/base.yaml
vary: {params.P0: [0.5, 20]}
YAML
"$SEGCRUSH" sweep cases/auto.yaml --out fixed --quiet 2> fixed.stderr
check "fixed dt 0.001 at P0 = 20 is refused before anything runs" \
  '[ $? -eq 2 ] && grep -q "exceeds the explicit diffusion limit" fixed.stderr && [ ! -e fixed ]'
"$SEGCRUSH" sweep cases/auto.yaml --out auto --set solver.dt=auto --quiet 2> auto.stderr
check "--set solver.dt=auto: the sweep completes ($(cat auto.stderr))" '[ $? -eq 0 ]'
py '
import json, re
for m, P0 in [("P0=0.5", 0.5), ("P0=20", 20)]:
    y = open("auto/members/%s/scene.resolved.yaml" % m).read()
    dt = float(re.search(r"^  dt: (\S+)$", y, re.M).group(1))
    s = json.load(open("auto/members/%s/summary.json" % m))
    # the diffusion part of the bound over every state, by hand: B = Bf(1.5) = 0.625, and
    # (B phi)_large <= B on the simplex; the largest load P0 + 1 - dz at the lowest face
    dz, C, D, B = 1 / 20, 2, 0.2, 0.625
    ldiff = dz * dz / (2 * (D / C + (P0 + 1 - dz) * (1 + B) / C))
    k = 0.02 / dt
    assert abs(k - round(k)) < 1e-9, (m, dt, k)              # output_dt a whole number of steps
    assert dt <= 0.9 * ldiff, (m, dt, ldiff)                  # below the bound (convection only lowers it)
    assert dt < s["integrator"]["heun_dt_limit_estimate"], m  # and below the estimate on the initial state
    if P0 == 20:                                              # diffusion-dominated: the largest such step
        assert 0.02 / (round(k) - 2) > 0.9 * ldiff, (m, dt, ldiff)
    assert s["steps"] == round(0.1 / dt), (m, s["steps"], dt)
' 2> py.err
check "dt: auto is the largest step below 0.9 x the bound over all states dividing output_dt ($(tail -1 py.err))" '[ ! -s py.err ]'
"$SEGCRUSH" run auto/members/P0=20/scene.resolved.yaml --out auto_single --quiet
check "dt: auto member bit-identical to segcrush run of its resolved scene" 'cmp -s auto/members/P0=20/column.csv auto_single/column.csv'

# ---- zip ----
cat > cases/zip.yaml <<'YAML'
name: z
scene: sub/base.yaml
vary:
  params.D: [0.1, 0.2, 0.4]
  initial.phi: [[0.5, 0.5], [0.25, 0.75], [0.75, 0.25]]
combine: zip
labels: {initial.phi: [even, small_rich, large_rich]}
YAML
"$SEGCRUSH" sweep cases/zip.yaml --out zip --quiet 2> zip.stderr
rc=$?
members=$(cd zip/members 2>/dev/null && ls | tr '\n' ' ')
check "zip: 3 members named by value and label, exit 0 (rc $rc, got: $members)" \
  '[ $rc -eq 0 ] && [ "$members" = "D=0.1_even D=0.2_small_rich D=0.4_large_rich " ]'
check "zip: member D=0.4_large_rich runs D = 0.4 and phi [0.75, 0.25]" \
  'grep -q "^  D: 0.4$" zip/members/D=0.4_large_rich/scene.resolved.yaml && grep -q "phi: \[0.75, 0.25\]" zip/members/D=0.4_large_rich/scene.resolved.yaml'
py '
import csv, json
rows = {r["member"]: r for r in csv.DictReader(open("zip/sweep.csv"))}
assert rows["D=0.4_large_rich"]["initial.phi"] == "large_rich" and rows["D=0.4_large_rich"]["params.D"] == "0.4", rows
j = {m["member"]: m for m in json.load(open("zip/sweep.json"))["members"]}
m = j["D=0.4_large_rich"]
assert m["labels"] == {"initial.phi": "large_rich"} and m["values"]["initial.phi"] == "[0.75, 0.25]", m
' 2> py.err
check "zip: a labelled key shows its label in sweep.csv, its value and label in sweep.json ($(tail -1 py.err))" '[ ! -s py.err ]'

# ---- pictures: the distance of every member, the small multiples of one species ----
# (and the final distance against a key whose values are lists: side by side, named by their labels)
cat >> cases/zip.yaml <<'YAML'
plot: {species: small, columns: initial.phi, y: segregation_distance, x: initial.phi}
YAML
SEGCRUSH_PLOT_TEXT_LOG=$work/zip_text.log "$SEGCRUSH" sweep cases/zip.yaml --out zip --plot --quiet 2> plot.stderr
rc=$?
check "plot.x of list values: the places named by the labels in order ($(grep xtick zip_text.log | cut -f4 | tr '\n' ' '))" \
  '[ "$(grep "	xtick	" zip_text.log | cut -f4 | tr "\n" " ")" = "even small_rich large_rich " ]'
pngs=0
for f in zip/plots/segregation_distance.png zip/plots/small_multiples_small.png zip/plots/segregation_distance_vs_initial.phi.png; do
  [ "$(head -c 4 "$f" 2> /dev/null | od -An -c | tr -d ' ')" = "211PNG" ] && pngs=$((pngs + 1))
done
check "--plot: segregation_distance.png, small_multiples_small.png, segregation_distance_vs_initial.phi.png (rc $rc, $pngs of 3; $(cat plot.stderr))" \
  '[ $rc -eq 0 ] && [ $pngs -eq 3 ]'
cat > cases/plot_bad.yaml <<'YAML'
name: p
scene: sub/base.yaml
vary: {params.D: [0.1]}
plot: {rows: params.C}
YAML
"$SEGCRUSH" sweep cases/plot_bad.yaml --out plot_bad 2> plot_bad.stderr
check "plot.rows must be a varied key" \
  '[ $? -eq 2 ] && grep -q "cases/plot_bad.yaml:4:14: error: plot.rows must be one of the varied keys" plot_bad.stderr'

# ---- bad sweep files: exit 2, file:line:col, nothing written ----
# expect_bad NAME 'file:line:col: error: substring' < sweep
expect_bad() {
  cat > "cases/$1.yaml"
  "$SEGCRUSH" sweep "cases/$1.yaml" --out "out_$1" > /dev/null 2> "$1.stderr"
  local rc=$?
  if [ $rc -eq 2 ] && grep -qF -- "$2" "$1.stderr" && [ ! -e "out_$1" ]; then ok
  else bad "$1: exit $rc, wanted 2 and '$2' and no output; got: $(cat "$1.stderr")"; fi
}
expect_bad member_typo "cases/member_typo.yaml:6:31: error: in params: unknown key 'Cx' (allowed: C, D, P0)" <<'YAML'
name: t
scene: sub/base.yaml
vary: {params.D: [0.1, 0.2]}
members:
  - {name: fine, set: {params.C: 4}}
  - {name: typo, set: {params.Cx: 4}}
YAML
check "the refused member is named in a note" 'grep -q "cases/member_typo.yaml:6:12: note: in sweep member .typo." member_typo.stderr'
expect_bad vary_range "cases/vary_range.yaml:3:24: error: params.D must be >= 0 (got -1)" <<'YAML'
name: r
scene: sub/base.yaml
vary: {params.D: [0.1, -1]}
YAML
expect_bad zip_lengths "cases/zip_lengths.yaml:3:36: error: combine: zip takes lists of equal length" <<'YAML'
name: r
scene: sub/base.yaml
vary: {params.D: [0.1], params.P0: [1, 2]}
combine: zip
YAML
expect_bad top_key "cases/top_key.yaml:3:1: error: unknown key 'vari'" <<'YAML'
name: r
scene: sub/base.yaml
vari: {params.D: [0.1]}
YAML
expect_bad no_scene "cases/no_scene.yaml:2:8: error: scene: cannot open 'cases/nothere.yaml'" <<'YAML'
name: r
scene: nothere.yaml
vary: {params.D: [0.1]}
YAML
expect_bad heun_limit "cases/heun_limit.yaml:4:19: note: in sweep member 'D=50'" <<'YAML'
name: r
scene: sub/base.yaml
vary:
  params.D: [0.1, 50]
YAML
expect_bad dup_name "cases/dup_name.yaml:5:12: error: member name 'a' is used twice" <<'YAML'
name: r
scene: sub/base.yaml
members:
  - {name: a, set: {params.C: 3}}
  - {name: a, set: {params.C: 4}}
YAML
expect_bad plot_y_alone "cases/plot_y_alone.yaml:4:11: error: plot.y needs plot.x" <<'YAML'
name: r
scene: sub/base.yaml
vary: {params.D: [0.1]}
plot: {y: dust}
YAML
expect_bad plot_x_key "cases/plot_x_key.yaml:4:20: error: plot.x must be one of the varied keys" <<'YAML'
name: r
scene: sub/base.yaml
vary: {params.D: [0.1]}
plot: {y: dust, x: params.C}
YAML
expect_bad plot_series_alone "cases/plot_series_alone.yaml:4:7: error: plot.x and plot.series go with plot.y" <<'YAML'
name: r
scene: sub/base.yaml
vary: {params.D: [0.1]}
plot: {series: params.D}
YAML

# ---- observables in sweep.csv: each member's summary.json reductions, as columns ----
# The members' summary.json are given observables by hand (as a run that observes writes them):
# the columns NAME, NAME.min, NAME.max, NAME.t_min, NAME.t_max, NAME.t90 per name, in the order
# listed, in shortest round-trip text (Python's repr is an independent oracle of it); a member
# without observables leaves its cells empty. Completed members are not rerun, so the tables are
# made again from the edited files.
cat > cases/obs.yaml <<'YAML'
name: o
scene: sub/base.yaml
vary:
  params.D: [0.1, 0.3]
  params.P0: [0.1, 0.5]
labels: {params.D: [low, high]}
plot: {y: dust, x: params.P0, series: params.D}
YAML
"$SEGCRUSH" sweep cases/obs.yaml --out obs --quiet 2> obs.stderr
rc=$?
check "observables sweep runs without observables (rc $rc: $(cat obs.stderr))" '[ $rc -eq 0 ] && [ ! -e obs/plots ]'
py '
import json
red = ["final", "min", "max", "t_min", "t_max", "t90"]
vals = {"low_P0=0.1": (0.1, 1 / 3), "low_P0=0.5": (0.2, 2 / 3), "high_P0=0.1": (1e-300, -0.7)}
for m, (a, b) in vals.items():
    p = "obs/members/%s/summary.json" % m
    s = json.load(open(p))
    s["observables"] = {"dust": {r: a * (k + 1) for k, r in enumerate(red)},
                        "seg": {r: b + k for k, r in enumerate(red)}}
    json.dump(s, open(p, "w"), indent=2)
' || bad "writing the observables into summary.json"
SEGCRUSH_PLOT_TEXT_LOG=$work/obs_text.log "$SEGCRUSH" sweep cases/obs.yaml --out obs --plot --quiet 2> obs2.stderr
rc=$?
check "observables sweep: the tables and the plot again (rc $rc: $(cat obs2.stderr))" '[ $rc -eq 0 ]'
py '
import csv, json
red = ["final", "min", "max", "t_min", "t_max", "t90"]
lines = open("obs/sweep.csv").read().splitlines()
head = lines[0].split(",")
want = ["dust", "dust.min", "dust.max", "dust.t_min", "dust.t_max", "dust.t90",
        "seg", "seg.min", "seg.max", "seg.t_min", "seg.t_max", "seg.t90"]
assert head[:3] == ["member", "params.D", "params.P0"] and head[-12:] == want and head[-13] == "events", head
rows = {r["member"]: r for r in csv.DictReader(open("obs/sweep.csv"))}
assert sorted(rows) == ["high_P0=0.1", "high_P0=0.5", "low_P0=0.1", "low_P0=0.5"], sorted(rows)
assert rows["low_P0=0.5"]["params.D"] == "low" and rows["low_P0=0.5"]["params.P0"] == "0.5"
vals = {"low_P0=0.1": (0.1, 1 / 3), "low_P0=0.5": (0.2, 2 / 3), "high_P0=0.1": (1e-300, -0.7)}
def shortest(text, v):  # reads back to v, and no longer than the shortest repr of Python (1.0 written 1)
    r = repr(v)
    return float(text) == v and len(text) <= len(r[:-2] if r.endswith(".0") else r)
for m, (a, b) in vals.items():
    for k, r in enumerate(red):
        d, s = ("dust" if k == 0 else "dust." + r), ("seg" if k == 0 else "seg." + r)
        assert shortest(rows[m][d], a * (k + 1)), (m, d, rows[m][d], repr(a * (k + 1)))
        assert shortest(rows[m][s], b + k), (m, s, rows[m][s], repr(b + k))
assert all(rows["high_P0=0.5"][c] == "" for c in want), rows["high_P0=0.5"]
j = {m["member"]: m for m in json.load(open("obs/sweep.json"))["members"]}
assert list(j["low_P0=0.1"]["observables"]) == ["dust", "seg"] and j["low_P0=0.1"]["observables"]["seg"]["t90"] == 1 / 3 + 5
assert "observables" not in j["high_P0=0.5"] and j["low_P0=0.1"]["labels"] == {"params.D": "low"}
' 2> py.err
check "observables: sweep.csv columns per name and reduction, shortest round-trip numbers ($(tail -1 py.err))" '[ ! -s py.err ]'
# the plot: dust against P0, a line per D (the member without dust is left out)
check "plot.y: obs/plots/dust_vs_params.P0.png" \
  '[ "$(head -c 4 obs/plots/dust_vs_params.P0.png 2> /dev/null | od -An -c | tr -d " ")" = "211PNG" ]'
check "plot.y: a legend entry per value of plot.series, titled by y and x ($(grep -c . obs_text.log) texts)" \
  'grep -q "legend	low$" obs_text.log && grep -q "legend	high$" obs_text.log &&
   grep -q "title	sweep o: dust against params.P0, a line per params.D$" obs_text.log && grep -q "xlabel	params.P0$" obs_text.log'
# y observed by no member: the tables are written, the picture is refused with the reason
sed 's/y: dust/y: dusty/' cases/obs.yaml > cases/obs_bad.yaml
"$SEGCRUSH" sweep cases/obs_bad.yaml --out obs --plot --quiet 2> obs3.stderr
rc=$?
check "plot.y observed by no member: exit 3, says so (rc $rc: $(cat obs3.stderr))" \
  '[ $rc -eq 3 ] && grep -q "plot.y: no completed member has dusty among its observables" obs3.stderr'

"$SEGCRUSH" sweep cases/grid.yaml --out bad_j -j 0 2> /dev/null
check "-j 0 is refused with exit 2" '[ $? -eq 2 ] && [ ! -e bad_j ]'

summary
