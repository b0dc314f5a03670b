#!/bin/bash
# Builds fmusim, the Modelica Reference FMUs' simulator (no package registry
# carries it), for tests/python/test_fmusim.py:
#
#   bash tests/fmusim/build.sh REFERENCE_FMUS_CHECKOUT OUT
#   FMUSIM=OUT .venv/bin/python -m pytest tests/python/test_fmusim.py
#
# The checkout (github.com/modelica/Reference-FMUs) must hold fmusim/, src/
# and include/; tried at upstream b20ed8c (2024-06-10). Needs Debian's gcc,
# flex, libxml2-dev, libminizip-dev and libsundials-dev (CVODE 6.4.1, the
# version fmusim's own build fetches).
set -euo pipefail
[[ $# -eq 2 ]] || { echo "usage: $0 REFERENCE_FMUS_CHECKOUT OUT" >&2; exit 2; }
src=$(realpath "$1")
out=$(realpath -m "$2")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cp -r "$src/fmusim" "$src/src" "$src/include" "$work/"
flex -o "$work/src/structured_variable_name.yy.c" "$work/src/structured_variable_name.l"
cd "$work/fmusim"
gcc -O2 -o "$out.part" -I. -I../include -I/usr/include/libxml2 -I/usr/include/minizip \
  "-DFMUSIM_VERSION=\"$(basename "$src")\"" ./*.c ../src/FMI.c ../src/FMI1.c ../src/FMI2.c \
  ../src/FMI3.c ../src/structured_variable_name.yy.c ../src/structured_variable_name.tab.c \
  -lxml2 -lminizip -lz -lsundials_cvode -lsundials_nvecserial -ldl -lm
mv "$out.part" "$out"
"$out" --version
