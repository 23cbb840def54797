#!/usr/bin/env bash
# libsegcrush.so: its dynamic symbol table defines exactly the functions the
# public header marks SC_API (nothing of the core, of libstdc++ or of the
# libraries linked in), its SONAME carries major.minor of the header's
# SC_VERSION, and `segcrush --version` says the same version.
set -uo pipefail
lib=$1 header=$2 cli=$3
fail=0
want=$(grep -oE '^SC_API [^(]*\(' "$header" | sed -E 's/.*[ *]([a-z_0-9]+)\($/\1/' | sort -u)
have=$(nm -D --defined-only "$lib" | awk '$2 ~ /^[TDBRVW]$/ { print $3 }' | sort -u)
if [ -z "$want" ] || [ "$want" != "$have" ]; then
  echo "FAIL: exported symbols differ from segcrush.h's SC_API functions:"
  diff <(echo "$want") <(echo "$have")
  fail=1
fi
version=$(sed -nE 's/^#define SC_VERSION "([0-9.]+)"/\1/p' "$header")
soname=$(readelf -d "$lib" | sed -nE 's/.*Library soname: \[(.*)\]/\1/p')
[ "$soname" = "libsegcrush.so.${version%.*}" ] || { echo "FAIL: SONAME '$soname' for version $version"; fail=1; }
[ "$("$cli" --version)" = "segcrush $version" ] || { echo "FAIL: segcrush --version says '$("$cli" --version)', not $version"; fail=1; }
echo "exports: $(wc -w <<< "$have") symbols, SONAME $soname"
[ "$fail" -eq 0 ] && echo PASS
exit "$fail"
