#!/usr/bin/env bash
# Analytic verification (docs/numerics.md has the derivations): the logistic
# steady state (D > 0, no pressure), the shock solution without diffusion,
# and the steady state with the pressure term against a quadrature. Each is
# a ctest test that asserts its order; this collects their tables.
set -euo pipefail
cd "$(dirname "$0")/.."
[ -x build/tests/test_logistic ] || scripts/build
out=validation/out/analytic
rm -rf "$out"
mkdir -p "$out"
{
  echo "# Analytic verification: error against nz, observed order"
  for t in logistic shock pressure_steady; do
    echo
    echo "## $t"
    echo
    echo '```'
    (cd "$out" && "$OLDPWD/build/tests/test_$t")
    echo '```'
  done
} > "$out/RESULT.md"
cat "$out/RESULT.md"
