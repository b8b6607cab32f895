#!/usr/bin/env bash
# Set up, build, and run the whole test suite (CTest over every GoogleTest binary).
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"
cd "$MVNPLAN_BUILD"
ctest --output-on-failure --parallel "$(nproc)" "$@"
