#!/usr/bin/env bash
# The installed package (issue #22, "An installable package"; docs/install.md):
# `cmake --install BUILD --prefix TMP` of a built tree, then a downstream CMake
# project (tests/support/consumer: find_package(unsat_fe2 0.1), one program on
# unsat_fe2::micro) is configured and built against TMP alone and run.
# Guards:
#  - the install holds the programs, headers, libraries, package files and the
#    Python module, and the installed rve prints the build's --version;
#  - the consumer's compile lines name TMP's headers, never the source tree;
#  - the consumer's bridge (exact Young-Laplace, micro) equals what the
#    installed `rve bridge` prints for the same pair (both print %.12g of the
#    same function, so the text is equal), and its 100-sphere packing has the
#    porosity and coordination the installed Python module computes with the
#    same parameters (the same C++ code: equal to the 12 digits printed);
#  - find_package(unsat_fe2 0.2) is refused (version file: same minor
#    version), an unknown component is refused naming it, COMPONENTS micro
#    resolves without deal.II.
# The consumer's configure + build is timed (docs/install.md: < 1 min).
# Needs every installed target built (cmake --build BUILD): a missing one is
# reported as such.
# Usage: install_consumer.sh BIN_DIR SOURCE_DIR WORK_DIR
set -u
bin=$1; src=$2; work=$3
build=$(cd "$bin/.." && pwd)
rm -rf "$work"; mkdir -p "$work"; cd "$work" || exit 1
prefix="$work/prefix"
fail=0
ok()  { echo "ok   $*"; }
bad() { echo "FAIL $*"; fail=1; }

if ! cmake --install "$build" --prefix "$prefix" > install.log 2>&1; then
  echo "FAIL cmake --install $build (every installed target must be built:" \
       "cmake --build $build):"; tail -5 install.log; exit 1
fi
ok "cmake --install ($(grep -c 'Installing:' install.log) files)"

pydir=$(sed -n 's/^UNSAT_INSTALL_PYTHONDIR:STRING=//p' "$build/CMakeCache.txt")
for f in bin/rve bin/fe2 bin/dem_bench include/unsat_fe2/micro/cell.h \
         include/unsat_fe2/micro/capillary/young_laplace.h include/unsat_fe2/macro/problem.h \
         include/unsat_fe2/coupling/point/dem_material_point.h include/unsat_fe2/unsat_fe2_version.h \
         lib/libmicro.a lib/libmacro.a lib/libcoupling.a \
         lib/cmake/unsat_fe2/unsat_fe2Config.cmake lib/cmake/unsat_fe2/unsat_fe2ConfigVersion.cmake \
         lib/cmake/unsat_fe2/unsat_fe2Targets.cmake lib/cmake/unsat_fe2/unsat_fe2MicroTargets.cmake \
         share/unsat_fe2/plot/plot_rve.py; do
  [ -e "$prefix/$f" ] || bad "not installed: $f"
done
ls "$prefix/$pydir"/unsat_fe2*.so > /dev/null 2>&1 || bad "no Python module in $prefix/$pydir"
if [ -d "$prefix/include/unsat_fe2/coupling/apps" ] || [ -d "$prefix/include/unsat_fe2/coupling/python" ]; then
  bad "apps/ or python/ headers installed"
fi
want=$("$bin/rve" --version); got=$("$prefix/bin/rve" --version)
[ "$want" = "$got" ] && ok "installed rve --version: $got" || bad "installed rve --version '$got', build '$want'"

# --- the consumer --------------------------------------------------------
configure() { # build-dir [cmake args...]
  local dir=$1; shift
  cmake -S "$src/tests/support/consumer" -B "$dir" -DCMAKE_PREFIX_PATH="$prefix" \
    -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF -DCMAKE_EXPORT_COMPILE_COMMANDS=ON \
    -DCMAKE_BUILD_TYPE=Release "$@"
}
t0=$(date +%s.%N)
if configure consumer > consumer_configure.log 2>&1 &&
   cmake --build consumer > consumer_build.log 2>&1; then
  t1=$(date +%s.%N)
  ok "consumer configured and built in $(python3 -c "print(f'{$t1 - $t0:.1f}')") s"
else
  bad "consumer configure/build:"
  for f in consumer_configure.log consumer_build.log; do [ -e $f ] && tail -15 $f; done
  exit 1
fi
if grep -q -- "$prefix/include/unsat_fe2" consumer/compile_commands.json &&
   ! grep -q -- "$src/micro\|$src\"\|-I$src " consumer/compile_commands.json; then
  ok "consumer compiles with the installed headers only"
else
  bad "consumer's include paths:"; grep -o -- '-I[^ ]*\|-isystem [^ ]*' consumer/compile_commands.json
fi
# the installed header's version (it is written at configure time: a build
# tree configured after its last build installs a newer git describe than its
# programs print, so the consumer is compared with the header, not with rve)
hdr="$prefix/include/unsat_fe2/unsat_fe2_version.h"
hv=$(sed -n 's/.*version *= "\([^"]*\)".*/\1/p' "$hdr"); hg=$(sed -n 's/.*git_describe *= "\([^"]*\)".*/\1/p' "$hdr")
got=$(consumer/consumer --version)
[ -n "$hv" ] && [ "$got" = "consumer $hv (git $hg)" ] && ok "consumer --version: $got" ||
  bad "consumer --version '$got', installed header: $hv, $hg"

# bridge: the consumer (installed libmicro) against the installed rve bridge
args=(1e-4 1e-4 1e-6 1e4)
out=$(consumer/consumer "${args[@]}") || bad "consumer failed: $out"
line1=$(sed -n 1p <<< "$out")
ref=$("$prefix/bin/rve" bridge --r1 1e-4 --r2 1e-4 --gap 1e-6 --suction 1e4 --gamma 0.0728 \
      --theta 0 | sed -n 2p | awk -F, '{print "force=" $1 " volume=" $2}')
[ -n "$line1" ] && [ "$line1" = "$ref" ] && ok "bridge $line1 = rve bridge" || bad "bridge '$line1', rve bridge '$ref'"
# a bridge that exists and attracts: not the zeros of a failed solve
python3 -c "
f = dict(kv.split('=') for kv in '$line1'.split()); F = float(f['force'])
# 2 pi gamma R is the contact force of the limit s* -> 0 (docs/capillary.md);
# at s* = s R / gamma = 0.0137 and a gap of 1 % of R the force is below it
import math; assert 0.5 * 2 * math.pi * 0.0728 * 1e-4 < F < 2 * math.pi * 0.0728 * 1e-4, F
" && ok "bridge force within (0.5, 1) x 2 pi gamma R" || bad "bridge force out of range"

# packing: the consumer against the installed Python module
line2=$(sed -n 2p <<< "$out")
pyref=$(PYTHONPATH="$prefix/$pydir" /usr/bin/python3 -c "
import unsat_fe2 as uf
p, r = uf.generate_packing(n_spheres=100, d50=1e-3, size_ratio=2, seed=7, pressure=10e3,
                           contact=uf.Contact(), damping=0.2)
assert uf.__file__.startswith('$prefix/'), uf.__file__
print('spheres=%d porosity=%.12g coordination=%.12g' % (len(p), r['porosity'], r['coordination']))
") || bad "installed Python module: $pyref"
[ -n "$line2" ] && [ "$line2" = "$pyref" ] && ok "packing $line2 = installed unsat_fe2" || bad "packing '$line2', Python '$pyref'"

# --- what find_package refuses and what it needs -------------------------
if configure v02 -DCONSUMER_VERSION=0.2 > v02.log 2>&1; then
  bad "find_package(unsat_fe2 0.2) accepted version 0.1"
else
  grep -q "version: 0.1" v02.log && ok "find_package(unsat_fe2 0.2) refused (found 0.1)" ||
    { bad "0.2 refused without naming the version:"; tail -8 v02.log; }
fi
if configure comp -DCONSUMER_COMPONENTS=grains > comp.log 2>&1; then
  bad "find_package(unsat_fe2 COMPONENTS grains) accepted"
else
  grep -q "unknown component 'grains'" comp.log && ok "unknown component refused, named" ||
    { bad "unknown component refused without naming it:"; tail -8 comp.log; }
fi
if configure micro -DCONSUMER_COMPONENTS=micro -DCMAKE_DISABLE_FIND_PACKAGE_deal.II=ON > micro.log 2>&1 &&
   cmake --build micro > micro_build.log 2>&1; then
  ok "COMPONENTS micro: configured and built without deal.II"
else
  bad "COMPONENTS micro:"
  for f in micro.log micro_build.log; do [ -e $f ] && tail -8 $f; done
fi

[ $fail -eq 0 ] && echo "install_consumer: all checks passed"
exit $fail
