#!/usr/bin/env bash
# One writer per output directory, and no member without its sweep:
#  - a second `segcrush run` (or resume) into a directory a running one
#    writes exits 2 naming the first's pid and changes nothing there;
#  - a second sweep into a running sweep's directory exits 2 the same way;
#  - a -j 2 sweep manager killed with SIGKILL takes its running members with
#    it (they stop at a checkpoint), and the sweep run again completes.
set -u
. "$(dirname "$0")/shlib.sh" "$1"
scene="$cases/thesis/parity_bi.yaml"
long=(--set time.t_end=2000 --set output.checkpoint_every=50 --quiet)
sums() { (cd "$1" && find . -type f ! -name segcrush.lock | sort | xargs sha256sum); }
# the pid of a process's children (members of a sweep), from /proc
children() { for s in /proc/[0-9]*/stat; do read -r p _ _ pp _ 2> /dev/null < "$s" && [ "$pp" = "$1" ] && echo "$p"; done; }

"$bin" run "$scene" --out two "${long[@]}" 2> first.log &
first=$!
for _ in $(seq 1 500); do [ -f two/checkpoint.nc ] && break; sleep 0.02; done
kill -STOP "$first" # nothing changes while the second tries
before=$(sums two)
out=$("$bin" run "$scene" --out two --set time.t_end=1 --quiet 2>&1)
rc=$?
[ "$rc" = 2 ] && ok || bad "second run: exit $rc, not 2 ($out)"
case "$out" in *"pid $first"*) ok ;; *) bad "second run: the message does not name pid $first: $out" ;; esac
out=$("$bin" resume two --quiet 2>&1)
rc=$?
[ "$rc" = 2 ] && ok || bad "resume beside a running run: exit $rc, not 2 ($out)"
[ "$before" = "$(sums two)" ] && ok || bad "the refused writers changed the directory"
kill -CONT "$first"
kill -TERM "$first"
wait "$first"
rc=$?
[ "$rc" = 143 ] && ok || bad "the first run: exit $rc, not 143"
[ ! -e two/segcrush.lock ] && ok || bad "the lock file outlived its run"
"$bin" run "$scene" --out two --set time.t_end=1 --quiet && ok || bad "a run after the first ended was refused"

cp "$scene" base.yaml
printf 'name: locksweep\nscene: base.yaml\nvary:\n  params.D: [0.2, 0.3, 0.4]\n' > sw.yaml
"$bin" sweep sw.yaml --out sw -j 2 "${long[@]}" &
manager=$!
for _ in $(seq 1 500); do [ "$(ls sw/members/*/checkpoint.nc 2> /dev/null | wc -l)" = 2 ] && break; sleep 0.02; done
out=$("$bin" sweep sw.yaml --out sw -j 2 "${long[@]}" 2>&1)
rc=$?
[ "$rc" = 2 ] && ok || bad "second sweep: exit $rc, not 2 ($out)"
case "$out" in *"pid $manager"*) ok ;; *) bad "second sweep: the message does not name pid $manager: $out" ;; esac
members=$(children "$manager")
[ "$(echo "$members" | wc -w)" = 2 ] && ok || bad "expected 2 running members, found: $members"
kill -KILL "$manager"
wait "$manager" 2> /dev/null
gone=0
for _ in $(seq 1 250); do
  alive=0
  for m in $members; do kill -0 "$m" 2> /dev/null && alive=1; done
  [ "$alive" = 0 ] && gone=1 && break
  sleep 0.02
done
[ "$gone" = 1 ] && ok || bad "members $members still run after their manager was killed"
for m in $members; do kill -KILL "$m" 2> /dev/null; done
n=$(grep -l '"status": "interrupted"' sw/members/*/summary.json 2> /dev/null | wc -l)
[ "$n" = 2 ] && ok || bad "$n members say interrupted, not 2"
"$bin" sweep sw.yaml --out sw -j 2 --set time.t_end=60 --quiet > /dev/null 2>&1
# t_end 60 is before the members' checkpoints: they are refused to resume and run afresh; the sweep completes
[ "$(grep -c ',completed,0,' sw/sweep.csv)" = 3 ] && ok || bad "the sweep run again did not complete: $(cat sw/sweep.csv)"
# a member killed by a signal is reported so, not as a run that exited 1
printf 'name: killsweep\nscene: base.yaml\nvary:\n  params.D: [0.2, 0.3]\n' > ks.yaml
"$bin" sweep ks.yaml --out ks -j 2 --set time.t_end=150 --quiet 2> ks.log &
manager=$!
for _ in $(seq 1 500); do [ "$(children "$manager" | wc -w)" = 2 ] && break; sleep 0.02; done
victim=$(children "$manager" | head -1)
kill -KILL "$victim"
wait "$manager"
grep -q ',failed,137,"\?killed by signal 9' ks/sweep.csv && ok || bad "the killed member's row: $(cat ks/sweep.csv)"
[ "$(grep -c ',completed,0,' ks/sweep.csv)" = 1 ] && ok || bad "the other member did not complete: $(cat ks/sweep.csv)"
finish lock_test
