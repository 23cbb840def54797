# What the shell tests share: the segcrush binary as an absolute path (the
# first argument), a scratch directory removed at exit, and a pass/fail
# tally closed by a ctest-friendly line. Sourced, not run.
bin="$(cd "$(dirname "$1")" && pwd)/$(basename "$1")"
cases="$(cd "$(dirname "${BASH_SOURCE[1]}")/../cases" && pwd)"
py=/usr/bin/python3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work" || exit 1
pass=0 fail=0
ok() { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); printf 'FAIL: %s\n' "$*"; }
# the closing line; the exit status says whether anything failed
finish() {
  echo "$1: $pass passed, $fail failed"
  [ "$fail" -eq 0 ]
}
