#!/usr/bin/env bash
# Set up, build, and run the whole test suite (CTest over every GoogleTest binary).
# First it checks that no file of the repository points outside it (scripts/check_standalone.sh).
# With CI=true it then also (docs/errors.md "Sanitizers and fuzzing"):
#  - configures build-sanitize/ with AddressSanitizer + UndefinedBehaviorSanitizer
#    (MVNPLAN_SANITIZE=ON, no benchmarks), builds it and runs the same suite there;
#  - builds the libFuzzer targets with clang (build-fuzz/), runs every regression input of
#    tests/corpus/fuzz/ and fuzzes each parser for MVNPLAN_FUZZ_SECONDS (default 15) s.
# MVNPLAN_SANITIZE_RUN=0 or MVNPLAN_FUZZ_RUN=0 skips a stage; =1 runs it outside CI too.
set -euo pipefail
# The clone is the whole project: no file may refer to a folder beside the repository.
bash "$(dirname "${BASH_SOURCE[0]}")/check_standalone.sh"
source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"
ci="${CI:-}"
sanitize="${MVNPLAN_SANITIZE_RUN:-$([ "$ci" = "true" ] && echo 1 || echo 0)}"
fuzz="${MVNPLAN_FUZZ_RUN:-$([ "$ci" = "true" ] && echo 1 || echo 0)}"
stamp() { echo "test.sh: $1 at $(date -u +%H:%M:%S), ${SECONDS} s since start" >&2; }
# Each suite's CTest summary is kept and repeated at the end, so the counts stay the last lines.
summaries="$(mktemp)"
trap 'rm -f "$summaries"' EXIT
run_suite() {  # label, build folder, ctest arguments...
  local label="$1" dir="$2" log
  shift 2
  log="$(mktemp)"
  local rc=0
  (cd "$dir" && ctest --output-on-failure --parallel "$(nproc)" "$@") 2>&1 | tee "$log" || rc=$?
  local line skipped
  line="$(grep -E '^[0-9]+% tests passed' "$log" | tail -n 1)"
  skipped="$(grep -cE '^[[:space:]]+[0-9]+ - .*\(Skipped\)' "$log" || true)"
  echo "$label: ${line:-no CTest summary (exit $rc)}${skipped:+, $skipped skipped}" >>"$summaries"
  rm -f "$log"
  return "$rc"
}
recap() {  # every suite's line, then one closing line over all of them
  local passed=0 failed=0 skipped=0 f t k l
  while IFS= read -r l; do
    if [[ "$l" =~ ([0-9]+)\ tests\ failed\ out\ of\ ([0-9]+)(,\ ([0-9]+)\ skipped)? ]]; then
      f="${BASH_REMATCH[1]}" t="${BASH_REMATCH[2]}" k="${BASH_REMATCH[4]:-0}"
      failed=$((failed + f)) skipped=$((skipped + k)) passed=$((passed + t - f - k))
    fi
  done <"$summaries"
  echo "test.sh: summary"
  cat "$summaries"
  echo "tests: $passed passed, $failed failed, $skipped skipped"
}

run_suite "Release suite" "$MVNPLAN_BUILD" "$@" || { recap; exit 1; }
stamp "Release suite done"

if [ "$sanitize" = "1" ]; then
  san_build="${MVNPLAN_SANITIZE_BUILD:-$MVNPLAN_ROOT/build-sanitize}"
  # Without -Werror: GCC's warnings are false positives under sanitizer instrumentation (e.g.
  # -Warray-bounds inside std::sort of a std::array), and the Release build above already
  # holds the code to zero warnings.
  # -O1 (as the sanitizers' documentation advises): compiles about twice as fast as -O3
  # (37 s -> 20 s of CPU for a CGAL translation unit), -g1 for line numbers in reports.
  cmake -S "$MVNPLAN_ROOT" -B "$san_build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS=-g1 \
    -DCMAKE_CXX_FLAGS_RELEASE="-O1 -DNDEBUG" \
    -DMVNPLAN_SANITIZE=ON -DMVNPLAN_BUILD_BENCH=OFF -DMVNPLAN_WERROR=OFF >/dev/null
  cmake --build "$san_build" --parallel "$(nproc)"
  stamp "sanitizer build done"
  # Any report fails the test (the build uses -fno-sanitize-recover=all). handle_segv=0: a
  # segfault stays a SIGSEGV (the isolation tests of baselines/ check that a crashing child
  # is reported as signal 11; ASan would turn it into exit 1); it still fails any test.
  export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:strict_string_checks=1:handle_segv=0}"
  export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
  # Left out: the OMPL planning tests (Apartment.* in tests/baselines/ompl_test.cpp). They
  # give OMPL's planners wall-clock budgets (0.2 to 2 s) and expect exact solutions within
  # them; at the sanitizers' 2-5x slowdown they return "approximate" instead. OMPL itself
  # is not instrumented; the project code they call is covered by the other baselines tests.
  run_suite "Sanitizer suite" "$san_build" -E '^Apartment\.' "$@" || { recap; exit 1; }
  stamp "sanitizer suite done"
fi

if [ "$fuzz" = "1" ]; then
  bash "$MVNPLAN_ROOT/scripts/fuzz.sh" "${MVNPLAN_FUZZ_SECONDS:-15}" || { echo "Fuzzing: a target found a problem" >>"$summaries"; recap; exit 1; }
  echo "Fuzzing: no target found anything" >>"$summaries"
  stamp "fuzzing done"
fi
recap
