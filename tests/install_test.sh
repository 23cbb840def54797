#!/usr/bin/env bash
# cmake --install into a scratch prefix, then use the installed tree only:
# a C program built through pkg-config and another through
# find_package(segcrush), the installed command line and the installed
# Python module, each loading its dlopen'ed modules (segcrush_netcdf.so) from
# PREFIX/lib/segcrush (LD_DEBUG says which file was loaded). Prints the size
# of the installed tree.
set -uo pipefail
BUILD=$(cd "$1" && pwd)
SRC=$(cd "$2" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work" || exit 1
fail=0
bad() { echo "FAIL: $*"; fail=1; }
P=$work/prefix
cmake --install "$BUILD" --prefix "$P" > install.log 2>&1 || { cat install.log; echo "FAIL: cmake --install"; exit 1; }
libdir=$(sed -n 's/^libdir=\${prefix}\///p' "$(find "$P" -name segcrush.pc)")
pydir=$(find "$P" -type d -name dist-packages)
for f in bin/segcrush "$libdir"/libsegcrush.so "$libdir"/segcrush/segcrush_netcdf.so "$libdir"/segcrush/segcrush_plot.so \
         include/segcrush/segcrush.h "$libdir"/pkgconfig/segcrush.pc "$libdir"/cmake/segcrush/segcrushConfig.cmake \
         share/doc/segcrush/python.md share/doc/segcrush/README.md share/doc/segcrush/LICENSE; do
  [ -e "$P/$f" ] || bad "not installed: $f"
done
[ -f "$pydir/segcrush/__init__.py" ] || bad "the Python module is not installed ($pydir)"
# the environment a user of the installed tree has: nothing of the build tree
unset SEGCRUSH_MODULE_DIR PYTHONPATH SEGCRUSH_LIBRARY
export LD_LIBRARY_PATH="$P/$libdir"
loaded_from_prefix() { # the log of LD_DEBUG=files: the NetCDF module came from the prefix (and nowhere else)
  local files
  files=$(sed -n 's/.*file=\([^ ]*segcrush_netcdf\.so\) .*dynamically loaded.*/\1/p' "$1" | xargs -r -n1 realpath | sort -u)
  [ "$files" = "$(realpath "$P/$libdir/segcrush/segcrush_netcdf.so")" ]
}

# pkg-config
flags=$(PKG_CONFIG_PATH="$P/$libdir/pkgconfig" pkg-config --cflags --libs segcrush) || bad "pkg-config segcrush"
[ "$(PKG_CONFIG_PATH="$P/$libdir/pkgconfig" pkg-config --modversion segcrush)" = "$("$P/bin/segcrush" --version | cut -d' ' -f2)" ] ||
  bad "segcrush.pc's version is not segcrush --version's"
cc -std=c11 -Wall -Werror "$SRC/tests/install/hello.c" $flags -o hello_pc || bad "cc with pkg-config's flags"
LD_DEBUG=files ./hello_pc "$work/pc_out" > hello_pc.out 2> hello_pc.ld || bad "hello_pc: $(grep -v '^ *[0-9]*:' hello_pc.ld)"
grep -q "6 outputs in memory, 6 with files, last t = 0.05" hello_pc.out || bad "hello_pc printed: $(cat hello_pc.out)"
[ -s pc_out/run.nc ] || bad "hello_pc wrote no run.nc"
loaded_from_prefix hello_pc.ld || bad "hello_pc did not load the installed segcrush_netcdf.so"
ldd ./hello_pc | grep "libsegcrush.so.* => $P/$libdir/libsegcrush.so" > /dev/null || bad "hello_pc is not linked to the installed library"

# find_package(segcrush) -> segcrush::segcrush, from C and from C++
cmake -S "$SRC/tests/install" -B proj -DCMAKE_PREFIX_PATH="$P" > proj.log 2>&1 && cmake --build proj >> proj.log 2>&1 ||
  bad "find_package(segcrush) project: $(tail -5 proj.log)"
./proj/hello "$work/cm_out" > hello_cm.out 2>&1 && grep -q "6 outputs in memory, 6 with files" hello_cm.out || bad "find_package hello: $(cat hello_cm.out)"
./proj/hello_cxx > hello_cxx.out 2>&1 && grep -q "from C++" hello_cxx.out || bad "the header from C++: $(cat hello_cxx.out)"

# the installed command line
LD_DEBUG=files "$P/bin/segcrush" run --quiet --out cli_out --set time.t_end=0.05 --set output.format=netcdf 2> cli.ld ||
  bad "installed segcrush run"
loaded_from_prefix cli.ld || bad "the installed segcrush did not load its segcrush_netcdf.so"

# the installed Python module, plain import from the prefix's site directory
cd / && LD_DEBUG=files PYTHONPATH="$pydir" /usr/bin/python3 -c "
import segcrush
assert segcrush._capi.library_path.startswith('$P/'), segcrush._capi.library_path
ds = segcrush.run(set={'time.t_end': 0.05, 'output.format': 'netcdf'}, out='$work/py_out')
assert ds.sizes['t'] == 6, ds.sizes
print('python', segcrush.__version__, ds.sizes['t'])
" > "$work/py.out" 2> "$work/py.ld" || bad "installed python module: $(grep -v '^ *[0-9]*:' "$work/py.ld" | tail -5)"
cd "$work" || exit 1
loaded_from_prefix py.ld || bad "the installed Python module did not load the installed segcrush_netcdf.so"

echo "installed tree: $(du -sk "$P" | cut -f1) KiB ($(find "$P" -type f | wc -l) files)"
[ "$fail" -eq 0 ] && echo PASS
exit "$fail"
