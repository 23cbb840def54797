#!/usr/bin/env bash
# A run removes only what segcrush wrote (its manifest), never a user's
# file or an input, and a new run's pictures replace an earlier run's.
set -u
. "$(dirname "$0")/shlib.sh" "$1"

# the scene reads field.csv from the directory it writes into
cat > s.yaml <<'YAML'
name: files
species: {sizes: [1.5, 1.0]}
params: {C: 2, D: 0.1}
grid: {nz: 4, nx: 2}
initial: {field: field.csv}
time: {t_end: 0.1, output_dt: 0.05}
solver: {method: erk}
output: {dir: .}
YAML
{ echo column,cell,s1,s2; for j in 0 1; do for i in 0 1 2 3; do echo "$j,$i,0.5,0.5"; done; done; } > field.csv
echo "my notes" > notes.txt
cp field.csv field.keep
"$bin" run s.yaml --quiet && ok || bad "first run failed"
"$bin" run s.yaml --quiet && ok || bad "second run failed"
cmp -s field.csv field.keep && ok || bad "the run changed or removed its own input field.csv"
[ "$(cat notes.txt 2>/dev/null)" = "my notes" ] && ok || bad "the run removed a file it did not write"
grep -qx column.csv segcrush.manifest && ! grep -qx field.csv segcrush.manifest && ok || bad "manifest: $(tr '\n' ' ' < segcrush.manifest)"

# a run that would write over its input is refused at the key, nothing written
rm -f column.csv
out=$("$bin" run s.yaml --quiet --set output.field=true 2>&1)
rc=$?
[ "$rc" = 2 ] && ok || bad "output over the input: exit $rc"
case "$out" in "s.yaml:5:18: error: initial.field is ./field.csv, which this run writes"*) ok ;; *) bad "message: $out" ;; esac
[ ! -e column.csv ] && cmp -s field.csv field.keep && ok || bad "the refused run wrote or changed files"

# pictures: a 3-species run's, then a 2-species run's in the same directory
cat > t.yaml <<'YAML'
name: pics
species: {sizes: [1.5, 1.2, 1.0], names: [a, b, c]}
grid: {nz: 6}
initial: {phi: [0.3, 0.3, 0.4]}
time: {t_end: 0.2, output_dt: 0.1}
solver: {method: erk}
YAML
echo keep > mine.png
mkdir -p pics/plots && cp mine.png pics/plots/mine.png
"$bin" run t.yaml --out pics --plot --quiet && [ -f pics/plots/phi_c.png ] && ok || bad "3-species pictures missing"
"$bin" run t.yaml --out pics --plot --quiet --set 'species.sizes=[1.5, 1.0]' --set 'species.names=[a, b]' \
  --set 'initial.phi=[0.5, 0.5]' && ok || bad "2-species run failed"
[ ! -e pics/plots/phi_c.png ] && ok || bad "the earlier run's phi_c.png is still beside the new pictures"
[ -f pics/plots/phi_a.png ] && [ -f pics/plots/all_species.png ] && ok || bad "the new pictures are missing"
cmp -s pics/plots/mine.png mine.png && ok || bad "a picture the user put into plots/ was removed"

# inputs that never end: a FIFO (no writer) or a device, as every file a
# command reads, is refused at once with exit 2 (timeout: it must not hang)
mkfifo fifo
never() { # what, expected words, command...
  local what="$1" words="$2"
  shift 2
  local out rc
  out=$(timeout 20 "$@" 2>&1 < /dev/null)
  rc=$?
  [ "$rc" = 2 ] && ok || bad "$what: exit $rc, not 2 (124: it hung) ($out)"
  case "$out" in *"$words"*) ok ;; *) bad "$what: message lacks '$words': $out" ;; esac
}
never "FIFO as the scene" "is a FIFO" "$bin" run fifo --quiet
never "FIFO as initial.field" "is a FIFO" "$bin" run s.yaml --out ff --set initial.field="$work/fifo" --quiet
never "/dev/zero as initial.field" "is a device" "$bin" run s.yaml --out ff --set initial.field=/dev/zero --quiet
never "FIFO as velocity.file" "is a FIFO" "$bin" run t.yaml --out ff --set velocity.profile=table \
  --set velocity.file="$work/fifo" --quiet
never "FIFO as the sweep file" "is a FIFO" "$bin" sweep fifo --out ff --quiet
printf 'name: fs\nscene: fifo\nvary:\n  params.D: [0.2, 0.3]\n' > fs.yaml
never "FIFO as a sweep's base scene" "is a FIFO" "$bin" sweep fs.yaml --out ff --quiet
"$bin" run t.yaml --out ck --checkpoint-every 0.1 --set time.t_end=0.3 --quiet || bad "checkpointed run failed"
mv ck/segregation.csv ck/seg.keep && mkfifo ck/segregation.csv
never "FIFO as a resumed table" "is a FIFO" "$bin" resume ck --set time.t_end=0.5 --quiet
rm ck/segregation.csv && mv ck/seg.keep ck/segregation.csv
mv ck/checkpoint.nc ck/ck.keep && mkfifo ck/checkpoint.nc
never "FIFO as the checkpoint" "not a regular file" "$bin" resume ck --set time.t_end=0.5 --quiet
# a CSV larger than the 16 MiB cap, and one of random bytes: refused, the bytes shown escaped
head -c 17000000 /dev/zero | tr '\0' '0' > big.csv
never "17 MB initial.field" "larger than 16 MiB" "$bin" run s.yaml --out ff --set initial.field="$work/big.csv" --quiet
{ echo column,cell,s1,s2; printf '0,0,\x01\x9b\xff\xfe\x1b[31m,0.5\n'; } > raw.csv
out=$("$bin" run s.yaml --out ff --set initial.field="$work/raw.csv" --quiet 2>&1)
case "$out" in *'\x01\x9b\xff\xfe\x1b[31m'*) ok ;; *) bad "random bytes not shown escaped: $out" ;; esac
printf '%s' "$out" | LC_ALL=C grep -q "[^[:print:][:space:]]" && bad "the message holds raw non-text bytes" || ok

# directories a run's files must not be spread into: the root, the home
# directory and those above it (exit 2, nothing written)
mkdir -p h/me
for d in / "$work/h/me" "$work/h" "$work"; do
  out=$(HOME="$work/h/me" "$bin" run t.yaml --out "$d" --quiet 2>&1)
  rc=$?
  [ "$rc" = 2 ] && ok || bad "--out $d (HOME $work/h/me): exit $rc, not 2 ($out)"
  case "$out" in *"output.dir $d is "*) ok ;; *) bad "--out $d: message: $out" ;; esac
done
[ -z "$(ls h/me)" ] && [ ! -e column.csv ] && [ ! -e /segregation.csv ] && ok || bad "a refused --out wrote files"
# a file of the user's named as one of a run's, in a directory segcrush has
# not written (or whose manifest does not list it), is never written over
for f in column.csv summary.json segregation.csv segcrush.lock; do
  rm -rf u && mkdir u && echo "mine" > "u/$f"
  out=$("$bin" run t.yaml --out u --quiet 2>&1)
  rc=$?
  [ "$rc" = 2 ] && ok || bad "user's $f: exit $rc, not 2 ($out)"
  case "$out" in *"u/$f"*) ok ;; *) bad "user's $f: the message does not name it: $out" ;; esac
  [ "$(cat "u/$f")" = mine ] && [ "$(ls u)" = "$f" ] && ok || bad "user's $f: the directory changed: $(ls u)"
done
"$bin" run t.yaml --out u2 --quiet && echo mine > u2/events.csv
out=$("$bin" run t.yaml --out u2 --quiet --set 'breakage={fragments: {to: c}, events: [{at: [0.1], from: [a], fraction: 0.1}]}' 2>&1)
[ $? = 2 ] && [ "$(cat u2/events.csv)" = mine ] && ok || bad "a user's events.csv beside an earlier run's files was written over: $out"

# an output directory whose files' paths would not fit: refused at the key, by its length
long=$($py -c "print('/'.join(['d' * 200] * 20) + '/' + 'e' * 60)")
out=$("$bin" run t.yaml --out "$long" --quiet 2>&1)
rc=$?
[ "$rc" = 2 ] && ok || bad "a 4,080-character output.dir: exit $rc, not 2"
case "$out" in *"is 4080 characters long; at most"*) ok ;; *) bad "a 4,080-character output.dir: message: ${out: -300}" ;; esac
[ ! -e "${long%%/*}" ] && ok || bad "a 4,080-character output.dir: directories made"

# names and paths cut short in a message, or quoted a character at a time,
# stay UTF-8 text: an output.dir with an 'é' across the cut at 60 bytes, a
# member name with an 'é' that a name may not have, a species name with a
# CJK character, a member name of 400 'é' (800 bytes) cut at 599 to name it
utf8() { $py -c 'import sys; sys.stdin.buffer.read().decode("utf-8")' 2> /dev/null; }
long=$($py -c "print('d' * 59 + '\u00e9' + '/'.join(['e' * 200] * 21))")
out=$("$bin" run t.yaml --out "$long" --quiet 2>&1)
case "$out" in *"output.dir 'ddd"*"...' is "*" characters long"*) ok ;; *) bad "an output.dir with an é at the cut: message: ${out:0:300}" ;; esac
printf '%s' "$out" | utf8 && ok || bad "an output.dir with an é at the cut: not UTF-8 text: $(printf '%s' "$out" | head -c 200 | od -c | head -5)"
cat > sw_base.yaml <<'YAML'
name: swbase
species: {sizes: [1.5, 1.0]}
params: {C: 2, D: 0.2, P0: 0.5}
grid: {nz: 8}
initial: {phi: [0.5, 0.5]}
time: {t_end: 0.01, output_dt: 0.01}
solver: {method: heun, dt: 0.001}
YAML
printf 'scene: sw_base.yaml\nmembers:\n  - {name: caf\xc3\xa9, set: {params.C: 3}}\n' > sw_u.yaml
out=$("$bin" sweep sw_u.yaml --out swu --quiet 2>&1)
case "$out" in *"name 'café' has 'é'; a name may contain"*) ok ;; *) bad "a member named café: message: $out" ;; esac
out=$("$bin" run t.yaml --out cjk --quiet --set 'species.names=[a, "b\u6c34", c]' 2>&1)
case "$out" in *"species name 'b水' has '水'"*) ok ;; *) bad "a species named with 水: message: $out" ;; esac
name=$($py -c "print('\u00e9' * 400)")
printf 'scene: sw_base.yaml\nmembers:\n  - {name: %s, set: {params.C: 3}}\n' "$name" > sw_long.yaml
out=$("$bin" sweep sw_long.yaml --out swl --quiet 2>&1)
case "$out" in *"note: in sweep member '"*) ok ;; *) bad "a member of 400 é: message: ${out:0:300}" ;; esac
printf '%s' "$out" | utf8 && ok || bad "a member of 400 é: not UTF-8 text: $(printf '%s' "$out" | tail -c 100 | od -c | head -5)"
[ ! -e swu ] && [ ! -e swl ] && [ ! -e cjk ] && ok || bad "a refused name left a directory"

# a sweep's own files (sweep.csv, sweep.json, its pictures) are guarded as a
# run's are: a file of the user's of the same name stops it before anything
# is written; its own, from an earlier run of it, are written over
printf 'name: gs\nscene: sw_base.yaml\nvary: {params.D: [0.1, 0.2]}\n' > sw_g.yaml
for f in sweep.csv sweep.json plots/segregation_distance.png; do
  rm -rf gs && mkdir -p gs/plots && echo mine > "gs/$f"
  out=$("$bin" sweep sw_g.yaml --out gs --plot --quiet 2>&1)
  rc=$?
  [ "$rc" = 2 ] && ok || bad "a user's $f in a sweep's directory: exit $rc, not 2 ($out)"
  case "$out" in *"gs/$f is not a file segcrush wrote"*) ok ;; *) bad "a user's $f: the message does not name it: $out" ;; esac
  [ "$(cat "gs/$f")" = mine ] && [ ! -e gs/members ] && [ ! -e gs/segcrush.manifest ] && ok ||
    bad "a user's $f: the sweep wrote into its directory: $(ls -R gs)"
done
rm -rf gs
"$bin" sweep sw_g.yaml --out gs --plot --quiet && ok || bad "a sweep into a fresh directory failed"
"$bin" sweep sw_g.yaml --out gs --plot --quiet --set params.C=3 && grep -q '^D=0.1,' gs/sweep.csv && ok ||
  bad "a sweep run again over its own files failed"
# pictures likewise: segcrush plot (into RUN_DIR/plots or --out) and run --plot
"$bin" run t.yaml --out pg --quiet && mkdir -p pg/plots && echo mine > pg/plots/phi_a.png
out=$("$bin" plot pg 2>&1)
rc=$?
[ "$rc" = 2 ] && ok || bad "plot over a user's plots/phi_a.png: exit $rc, not 2 ($out)"
case "$out" in *"pg/plots/phi_a.png is not a file segcrush wrote"*) ok ;; *) bad "plot over a user's picture: message: $out" ;; esac
[ "$(cat pg/plots/phi_a.png)" = mine ] && [ "$(ls -A pg/plots)" = phi_a.png ] && [ -z "$(ls -A pg | grep pictures)" ] && ok ||
  bad "plot over a user's picture: wrote into the directory: $(ls -A pg pg/plots)"
out=$("$bin" run t.yaml --out pg --plot --quiet 2>&1)
rc=$?
[ "$rc" = 3 ] && [ "$(cat pg/plots/phi_a.png)" = mine ] && [ "$(ls -A pg/plots)" = phi_a.png ] && ok ||
  bad "run --plot over a user's plots/phi_a.png: exit $rc, $(ls -A pg/plots): $out"
rm pg/plots/phi_a.png
"$bin" plot pg 2> /dev/null && "$bin" plot pg 2> /dev/null && [ -s pg/plots/phi_a.png ] && grep -qx plots/phi_a.png pg/segcrush.manifest &&
  ok || bad "segcrush plot twice into RUN_DIR/plots failed"
"$bin" plot pg --out pgfigs 2> /dev/null && "$bin" plot pg --out pgfigs 2> /dev/null && grep -qx "kept	phi_a.png" pgfigs/segcrush.manifest &&
  ok || bad "segcrush plot twice into --out failed"
out=$("$bin" plot nosuch --out new/figs 2>&1)
[ $? = 2 ] && [ ! -e new ] && ok || bad "plot of a missing run left its --out directory: $out"
rm gs/segcrush.manifest # as a sweep directory written before sweeps kept one
"$bin" sweep sw_g.yaml --out gs --quiet && ok || bad "a sweep run again over its tables of before the manifest failed"

# plot --out into the run directory or under it goes through the run's own
# manifest (names relative to it), not a manifest of its own
"$bin" run t.yaml --out r1 --plot --quiet || bad "run --plot into r1 failed"
out=$("$bin" plot r1 --out r1/plots 2>&1)
[ $? = 0 ] && [ ! -e r1/plots/segcrush.manifest ] && grep -qx plots/phi_a.png r1/segcrush.manifest && ok ||
  bad "plot r1 --out r1/plots after run --plot: $out"
out=$("$bin" plot r1 --out "$PWD/r1/figs/" 2>&1)
[ $? = 0 ] && [ -s r1/figs/phi_b.png ] && [ ! -e r1/figs/segcrush.manifest ] && grep -qx figs/phi_b.png r1/segcrush.manifest &&
  ok || bad "plot r1 --out r1/figs (absolute): $out"
"$bin" plot r1 --out r1 2> /dev/null && grep -qx all_species.png r1/segcrush.manifest && ok || bad "plot r1 --out r1 failed"
"$bin" run t.yaml --out r1 --quiet && [ ! -e r1/figs/phi_b.png ] && [ ! -e r1/all_species.png ] && ok ||
  bad "a new run in r1 left pictures that plot --out drew into r1: $(ls r1 r1/figs 2>&1 | tr '\n' ' ')"

# a directory of the version before pictures were listed: its pictures are
# its own. A run directory whose manifest lists the run but nothing under
# plots/ (not even plots/ itself), with pictures at the names segcrush draws:
"$bin" run t.yaml --out r2 --quiet && mkdir -p r2/plots && for s in a b c; do echo old > "r2/plots/phi_$s.png"; done
sed -i '/^plots\//d' r2/segcrush.manifest
echo mine > r2/plots/notes.png
out=$("$bin" plot r2 2>&1)
[ $? = 0 ] && [ "$(wc -c < r2/plots/phi_a.png)" -gt 4 ] && [ "$(cat r2/plots/notes.png)" = mine ] && ok ||
  bad "plot into the plots/ of a run directory of before: $out"
"$bin" run t.yaml --out r2 --quiet && [ ! -e r2/plots/phi_a.png ] && [ "$(cat r2/plots/notes.png)" = mine ] && ok ||
  bad "a new run did not replace the pictures of before: $(ls r2/plots | tr '\n' ' ')"
# ... while a run of this version lists plots/, so a user's file there stays the user's
echo mine > r2/plots/phi_a.png
"$bin" plot r2 > /dev/null 2>&1
[ $? = 2 ] && [ "$(cat r2/plots/phi_a.png)" = mine ] && ok || bad "plot over a user's phi_a.png in a run directory of this version"
# a sweep directory of before: its tables and pictures without a manifest
"$bin" sweep sw_g.yaml --out gp --plot --quiet && rm gp/segcrush.manifest &&
  "$bin" sweep sw_g.yaml --out gp --plot --quiet --set params.C=3 && ok ||
  bad "a sweep run again with --plot over its tables and pictures of before the manifest failed"

# pictures that plot --out drew are segcrush's (drawn over again), but a run
# in that directory later does not remove them
"$bin" plot r1 --out figs 2> /dev/null && [ -s figs/phi_a.png ] && ok || bad "plot r1 --out figs failed"
"$bin" run t.yaml --out figs --quiet && "$bin" run t.yaml --out figs --quiet && [ -s figs/column.csv ] && [ -s figs/phi_a.png ] && [ -s figs/all_species.png ] && ok ||
  bad "a run in figs removed the pictures plot --out drew there: $(ls figs | tr '\n' ' ')"
"$bin" plot r1 --out figs 2> /dev/null && [ -s figs/phi_a.png ] && ok || bad "plot r1 --out figs again, after a run there, failed"
grep -q "^kept	phi_a.png$" figs/segcrush.manifest && ok ||
  bad "figs' manifest: $(tr '\n' ' ' < figs/segcrush.manifest)"

finish files_test
