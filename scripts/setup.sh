#!/usr/bin/env bash
# Installs the Debian packages mvnplan needs (only the missing ones), then configures and
# builds in Release. Sourced by demo.sh and test.sh; safe to run again (quick when all is there).
set -euo pipefail
MVNPLAN_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
MVNPLAN_BUILD="${MVNPLAN_BUILD:-$MVNPLAN_ROOT/build}"
# ccache hashes paths under the source tree relative to it, so clones share one cache.
export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$MVNPLAN_ROOT}"
# Debug-info builds (the sanitizer tree, -g1) would otherwise hash the build folder, so a new
# clone folder would miss every object; the recorded compile folder is then the first clone's.
export CCACHE_NOHASHDIR="${CCACHE_NOHASHDIR:-true}"

packages=(
  g++ cmake ninja-build ccache pkg-config
  libgtest-dev libgmock-dev libbenchmark-dev
  libcgal-dev libgmp-dev libmpfr-dev libeigen3-dev
  libboost-dev libboost-graph-dev libboost-math-dev
  libompl-dev nlohmann-json3-dev libyaml-cpp-dev libcli11-dev libpng-dev libsqlite3-dev
  python3 python3-shapely python3-numpy python3-yaml python3-pil
  python3-dev pybind11-dev python3-pytest python3-matplotlib  # the Python module (python/) and its tests
  clang libclang-rt-dev  # libFuzzer and the sanitizer runtimes for scripts/fuzz.sh
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}" >&2
  sudo_cmd=()
  [ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
  "${sudo_cmd[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
echo "setup: packages ready at $(date -u +%H:%M:%S), ${SECONDS} s since start" >&2

werror=OFF
[ "${CI:-}" = "true" ] && werror=ON
cmake -S "$MVNPLAN_ROOT" -B "$MVNPLAN_BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DMVNPLAN_WERROR="${MVNPLAN_WERROR:-$werror}" ${MVNPLAN_CMAKE_ARGS:-} >/dev/null
cmake --build "$MVNPLAN_BUILD" --parallel "$(nproc)" ${MVNPLAN_TARGETS:+--target $MVNPLAN_TARGETS}
echo "setup: build done at $(date -u +%H:%M:%S), ${SECONDS} s since start" >&2
