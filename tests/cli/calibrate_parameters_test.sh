#!/usr/bin/env bash
# docs/parameters-calibrate.txt is what `gouge calibrate --print-parameters` prints: the
# calibrated parameters, their gouge fe entries and their default bounds.
# usage: calibrate_parameters_test.sh GOUGE SOURCE_DIR
set -euo pipefail
"$1" calibrate --print-parameters | diff -u "$2/docs/parameters-calibrate.txt" - ||
  { echo "regenerate: build/apps/gouge calibrate --print-parameters > docs/parameters-calibrate.txt"; exit 1; }
