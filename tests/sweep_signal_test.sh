#!/usr/bin/env bash
# A sweep stopped by SIGTERM (-j 2): exit 143, the running members
# checkpointed and interrupted, the rest not run; the same command again
# resumes them and completes, every member's outputs equal to an
# uninterrupted sweep's bytes (heun).
set -u
. "$(dirname "$0")/shlib.sh" "$1"
cp "$cases/thesis/parity_bi.yaml" base.yaml
printf 'name: sigsweep\nscene: base.yaml\nvary:\n  params.D: [0.2, 0.3, 0.4]\n' > sw.yaml
args=(-j 2 --quiet --set time.t_end=80 --set output.checkpoint_every=5)
"$bin" sweep sw.yaml --out ref "${args[@]}" && ok || bad "the uninterrupted sweep failed"
"$bin" sweep sw.yaml --out run "${args[@]}" &
pid=$!
for _ in $(seq 1 500); do ls run/members/*/checkpoint.nc > /dev/null 2>&1 && break; sleep 0.02; done
kill -TERM "$pid"
wait "$pid"
rc=$?
[ "$rc" = 143 ] && ok || bad "SIGTERM: the sweep exited $rc, not 143"
grep -q ',interrupted,143,' run/sweep.csv && ok || bad "no member recorded as interrupted: $(cat run/sweep.csv)"
! grep -q ',completed,0,' run/sweep.csv && ok || bad "a member completed despite the signal (the runs are too short)"
"$bin" sweep sw.yaml --out run "${args[@]}" && ok || bad "the second run of the sweep failed"
[ "$(grep -c ',completed,0,' run/sweep.csv)" = 3 ] && ok || bad "not every member completed: $(cat run/sweep.csv)"
for m in D=0.2 D=0.3 D=0.4; do
  for f in column.csv segregation.csv; do
    cmp -s "ref/members/$m/$f" "run/members/$m/$f" && ok || bad "$m/$f differs from the uninterrupted sweep's"
  done
done
finish sweep_signal_test
