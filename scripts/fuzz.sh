#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/) with clang in build-fuzz/ and runs each one.
#   scripts/fuzz.sh [SECONDS] [TARGET...]
# SECONDS per target (default 15). Each run starts from fuzz/seeds/NAME/ and the regression
# inputs tests/corpus/fuzz/NAME/ (every one of which is first run once on its own); new
# interesting inputs go to a scratch folder, crashes to build-fuzz/findings/NAME/.
# Exit status: 0 when no target found anything.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
seconds="${1:-15}"
shift || true
all=(map_json map_ros image movingai_map scen robot path)
targets=("${@:-${all[@]}}")
build="${MVNPLAN_FUZZ_BUILD:-$root/build-fuzz}"
export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$root}"
export CCACHE_NOHASHDIR="${CCACHE_NOHASHDIR:-true}"
# The targets write each input to a scratch file: in memory it is ~20 times faster.
if [ -z "${TMPDIR:-}" ] && [ -d /dev/shm ] && [ -w /dev/shm ]; then export TMPDIR=/dev/shm; fi

if [ -z "${MVNPLAN_FUZZ_NO_BUILD:-}" ]; then
  CXX=clang++ CC=clang cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DMVNPLAN_FUZZ=ON -DMVNPLAN_BUILD_TESTS=OFF -DMVNPLAN_BUILD_BENCH=OFF >/dev/null
  cmake --build "$build" --parallel "$(nproc)" --target "${targets[@]/#/fuzz_}"
fi

# The malformed-input corpus's files, by the parser that reads them: run through the fuzz
# targets too, so they are also checked under clang's sanitizers.
corpus_inputs() {
  local c="$root/tests/corpus"
  case "$1" in
    map_json) ls "$c"/maps/json/*.json ;;
    image) ls "$c"/maps/ros/*.pgm "$c"/maps/ros/*.png "$c"/maps/ros/*.img ;;
    movingai_map) ls "$c"/maps/movingai/*.map ;;
    robot) ls "$c"/robots/*.json ;;
    path) ls "$c"/paths/*.json ;;
  esac 2>/dev/null || true
}

status=0
for t in "${targets[@]}"; do
  bin="$build/fuzz/fuzz_$t"
  regress="$root/tests/corpus/fuzz/$t"
  findings="$build/findings/$t"
  scratch="$(mktemp -d)"
  mkdir -p "$findings"
  inputs=()
  [ -d "$regress" ] && for f in "$regress"/*; do [ -f "$f" ] && inputs+=("$f"); done
  while IFS= read -r f; do [ -n "$f" ] && inputs+=("$f"); done < <(corpus_inputs "$t")
  if ((${#inputs[@]})); then
    echo "fuzz_$t: ${#inputs[@]} regression and corpus inputs, one by one" >&2
    "$bin" -rss_limit_mb=2048 -timeout=30 "${inputs[@]}" >"$findings/regress.log" 2>&1 ||
      { echo "fuzz_$t: an input fails, see $findings/regress.log" >&2; tail -n 30 "$findings/regress.log" >&2; status=1; }
  fi
  dirs=("$root/fuzz/seeds/$t")
  [ -d "$regress" ] && dirs+=("$regress")
  echo "fuzz_$t: fuzzing for $seconds s" >&2
  if ! "$bin" -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=30 -max_len=65536 \
      -artifact_prefix="$findings/" -print_final_stats=1 "$scratch" "${dirs[@]}" >"$findings/fuzz.log" 2>&1; then
    echo "fuzz_$t: FOUND a problem, see $findings/fuzz.log and the crash-* file there" >&2
    tail -n 40 "$findings/fuzz.log" >&2
    status=1
  else
    grep -E "stat::number_of_executed_units|cov:" "$findings/fuzz.log" | tail -n 2 >&2 || true
  fi
  rm -rf "$scratch"
done
exit "$status"
