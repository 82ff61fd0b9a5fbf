#!/usr/bin/env bash
# The Python module unsat_fe2 from Debian's python3: tests/unit/python_module.py
# (every check states its reference and tolerance there). The module is built
# into BIN_DIR/../python by coupling/python/CMakeLists.txt.
# Usage: python_module.sh BIN_DIR SOURCE_DIR WORK_DIR
set -u
bin=$(cd "$1" && pwd); src=$(cd "$2" && pwd); work=$3
rm -rf "$work"; mkdir -p "$work"; cd "$work" || exit 1
mod=$(cd "$bin/../python" 2> /dev/null && pwd)
if ! ls "$mod"/unsat_fe2*.so > /dev/null 2>&1; then
  echo "FAIL: no unsat_fe2 module in $bin/../python (build the target unsat_fe2)"; exit 1
fi
PYTHONPATH=$mod /usr/bin/python3 "$src/tests/unit/python_module.py" "$bin" "$src" "$work"
