#!/usr/bin/env bash
# `rve bridge` (coupling/rve/bridge_command.h) against stated references:
# - s = 0, theta = 0, equal spheres: the catenoid y = c cosh(x/c),
#   c = R sin^2(delta): F = 2 pi gamma c and
#   D = 2 c asinh(cot delta) - 2 R (1 - cos delta) from the printed delta1
#   (docs/physics.md §2 closed form), 1e-8 relative;
# - vanishing-volume limit at contact, s R / gamma = 1e5: F / (2 pi gamma R)
#   in [0.997, 0.999] (docs/physics.md §2: about 0.998);
# - first integral at sphere 1 from the printed delta1 (unequal spheres,
#   theta = 20 deg, s > 0): F = 2 pi gamma R1 sin d1 sin(d1 + theta)
#   + pi s R1^2 sin^2 d1, 1e-8;
# - R1 <-> R2 symmetry; beyond the printed rupture gap force = volume = 0;
# - table model within 1e-3 of exact, cached in WORK_DIR and reused;
# - bad input: exit code 2 and a message naming the problem.
# Usage: rve_bridge_cli.sh BIN_DIR SOURCE_DIR WORK_DIR
set -u
bin=$1; work=$3
mkdir -p "$work"; cd "$work" || exit 1
rve="$bin/rve"
fail=0
ok() { echo "ok   $1"; }
bad() { echo "FAIL $1"; fail=1; }
# value NAME: column NAME of the last run's CSV line
value() { awk -F, -v n="$1" 'NR==1{for(i=1;i<=NF;i++) if($i==n) c=i} NR==2{print $c}' out.csv; }
run() { "$rve" bridge "$@" >out.csv 2>err.txt || { bad "run $*: exit $?"; cat err.txt; return 1; }; }
near() { # name a b reltol
  if awk -v a="$2" -v b="$3" -v t="$4" 'BEGIN{d=a-b; if(d<0)d=-d; s=b<0?-b:b; exit !(d<=t*s)}'; then
    ok "$1 ($2 vs $3)"; else bad "$1: $2 vs $3 (tol $4)"; fi
}

# 1. catenoid
R=1e-3; G=0.0728
run --r1 $R --r2 $R --gap 1e-4 --suction 0 --gamma $G --theta 0
d=$(value delta1); f=$(value force)
refs=$(awk -v d="$d" -v R=$R -v G=$G 'BEGIN{pi=atan2(0,-1); r=d*pi/180; c=R*sin(r)^2;
  x=cos(r)/sin(r); D=2*c*log(x+sqrt(x*x+1))-2*R*(1-cos(r)); printf "%.15g %.15g", 2*pi*G*c, D}')
near "catenoid force" "$f" "${refs% *}" 1e-8
near "catenoid gap" "${refs#* }" 1e-4 1e-8

# 2. vanishing-volume limit
run --r1 $R --r2 $R --gap 0 --suction 7.28e6 --gamma $G --theta 0
ratio=$(awk -v f="$(value force)" -v R=$R -v G=$G 'BEGIN{print f/(2*atan2(0,-1)*G*R)}')
if awk -v r="$ratio" 'BEGIN{exit !(r>0.997 && r<0.999)}'; then ok "vanishing volume F/(2 pi gamma R) = $ratio"
else bad "vanishing volume F/(2 pi gamma R) = $ratio, expected about 0.998"; fi

# 3. first integral, unequal spheres
S=5e3; T=20
run --r1 1e-3 --r2 1.5e-3 --gap 1e-5 --suction $S --gamma $G --theta $T
f1=$(value force); v1=$(value volume); d1=$(value delta1); d2=$(value delta2); dr=$(value rupture_gap)
fi_ref=$(awk -v d="$d1" -v t=$T -v R=1e-3 -v G=$G -v S=$S 'BEGIN{pi=atan2(0,-1); a=d*pi/180; b=t*pi/180;
  printf "%.15g", 2*pi*G*R*sin(a)*sin(a+b)+pi*S*R*R*sin(a)^2}')
near "first integral at sphere 1" "$f1" "$fi_ref" 1e-8

# 4. symmetry
run --r1 1.5e-3 --r2 1e-3 --gap 1e-5 --suction $S --gamma $G --theta $T
near "symmetry force" "$(value force)" "$f1" 1e-9
near "symmetry volume" "$(value volume)" "$v1" 1e-9
near "symmetry delta" "$(value delta2)" "$d1" 1e-8

# 5. beyond rupture
beyond=$(awk -v d="$dr" 'BEGIN{printf "%.12g", 1.01*d}')
run --r1 1e-3 --r2 1.5e-3 --gap "$beyond" --suction $S --gamma $G --theta $T
if [ "$(value force)" = "0" ] && [ "$(value volume)" = "0" ]; then ok "no bridge beyond rupture"
else bad "beyond rupture: force $(value force) volume $(value volume)"; fi

# 6. table model (cached)
run --r1 1e-3 --r2 1.5e-3 --gap 1e-5 --suction $S --gamma $G --theta $T --model table --table-cache tables
near "table force vs exact" "$(value force)" "$f1" 1e-3
near "table volume vs exact" "$(value volume)" "$v1" 1e-3
if ls tables/*.h5 >/dev/null 2>&1; then ok "table cached"; else bad "no cached table file"; fi
run --r1 1e-3 --r2 1.5e-3 --gap 1e-5 --suction $S --gamma $G --theta $T --model table --table-cache tables
near "cached table gives the same force" "$(value force)" "$f1" 1e-3

# 7. bad input
check() { # name pattern args...
  local name=$1 pat=$2; shift 2
  "$rve" bridge "$@" >out.txt 2>err.txt; local rc=$?
  if [ $rc -ne 2 ]; then bad "$name: exit $rc, expected 2"; cat err.txt; return; fi
  if ! grep -qi -- "$pat" err.txt; then bad "$name: message lacks '$pat'"; cat err.txt; return; fi
  ok "$name"
}
A="--r1 1e-3 --r2 1e-3 --gap 1e-5"
check "negative suction" "suction" $A --suction -1 --gamma $G --theta 0
check "zero surface tension" "surface tension" $A --suction 1e3 --gamma 0 --theta 0
check "negative surface tension" "surface tension" $A --suction 1e3 --gamma -0.07 --theta 0
check "contact angle 90" "contact angle" $A --suction 1e3 --gamma $G --theta 90
check "negative contact angle" "contact angle" $A --suction 1e3 --gamma $G --theta -5
check "missing gap" "--gap" --r1 1e-3 --r2 1e-3 --suction 1e3 --gamma $G --theta 0
check "not a number" "not a number" $A --suction 1e3x --gamma $G --theta 0
check "unknown model" "model" $A --suction 1e3 --gamma $G --theta 0 --model toroidal
check "table ratio out of range" "outside the table" --r1 1e-3 --r2 1e-2 --gap 0 --suction 1e3 --gamma $G --theta 0 --model table --table-cache tables
check "table suction out of range" "outside the table" $A --suction 0 --gamma $G --theta 0 --model table --table-cache tables
check "negative radius" "r1" --r1 -1e-3 --r2 1e-3 --gap 0 --suction 1e3 --gamma $G --theta 0
check "unknown option" "--frobnicate" $A --suction 1e3 --gamma $G --theta 0 --frobnicate 1
exit $fail
