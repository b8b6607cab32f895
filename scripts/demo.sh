#!/usr/bin/env bash
# The main job: set up, build, and run mvnplan on the embedded default (map and robot in data/).
set -euo pipefail
MVNPLAN_TARGETS="${MVNPLAN_TARGETS:-mvnplan mvnplan_python}"  # the program and the Python module; test.sh builds everything
source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"
out="${MVNPLAN_OUT:-$MVNPLAN_ROOT/out}"
mkdir -p "$out"
"$MVNPLAN_BUILD/app/mvnplan" demo --data "$MVNPLAN_ROOT/data" --out-dir "$out" "$@"
