#!/usr/bin/env bash
# The test suite under sanitizers, in its own build folder:
#   bash scripts/sanitize.sh address [CTEST ARGS]   # ASan + UBSan, the whole suite (build-asan/)
#   bash scripts/sanitize.sh thread  [CTEST ARGS]   # TSan, the threaded parts: pipeline, search workers, map-cube maker, node, HTTP (build-tsan/)
# Extra arguments go to ctest (e.g. -R Localizer). Exit code: ctest's.
# Fast DDS, GDAL and OpenCV come from Debian uninstrumented: ASan still sees
# every access hopnav makes; TSan cannot see their internal locking, so
# tests/sanitizers/tsan.supp names their internals.
set -euo pipefail
cd "$(dirname "$0")/.."
KIND="${1:-}"
shift || true
case "$KIND" in
  address) FLAGS=address,undefined; OUT=build-asan; SUBSET=(); SCALE=3 ;;
  thread) FLAGS=thread; OUT=build-tsan; SUBSET=(-R "LocalizerPipeline|SearchWorker|CfogMapCache|InputQueue|Node|Dashboard|FlightLog"); SCALE=10 ;;
  *) echo "usage: sanitize.sh address|thread [ctest args]" >&2; exit 2 ;;
esac
export HOPNAV_TEST_TIME_SCALE="${HOPNAV_TEST_TIME_SCALE:-$SCALE}"
# The tests read a bad value as 1 (tests/support/time_scale.hpp); here it also
# sets ctest's limit, so it is refused before the build instead.
if ! [[ "$HOPNAV_TEST_TIME_SCALE" =~ ^[0-9]+(\.[0-9]+)?$ ]] ||
   ! awk -v v="$HOPNAV_TEST_TIME_SCALE" 'BEGIN { exit !(v >= 1 && v <= 100) }'; then
  echo "sanitize: HOPNAV_TEST_TIME_SCALE='$HOPNAV_TEST_TIME_SCALE' is not a number from 1 to 100" >&2
  exit 2
fi
TIMEOUT_S=$(awk -v v="$HOPNAV_TEST_TIME_SCALE" 'BEGIN { printf "%d", 600 * v }')
bash scripts/setup.sh > /dev/null
cmake -S . -B "$OUT" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHOPNAV_SANITIZE="$FLAGS" \
  -DHOPNAV_BUILD_BENCHMARKS=OFF > "$OUT.log" 2>&1 || { cat "$OUT.log"; exit 1; }
echo "sanitize: building with -fsanitize=$FLAGS into $OUT/"
cmake --build "$OUT" -j"$(nproc)" >> "$OUT.log" 2>&1 \
  || { grep -E "error|FAILED" "$OUT.log" | head -30; echo "sanitize: build failed ($OUT.log)" >&2; exit 1; }
# new_delete_type_mismatch: Fast DDS 2.9's own RTPSReader/RTPSWriter
# destructors delete their statistics implementation through another type
# (seen on every reader and writer hopnav deletes); off, or no DDS test passes.
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:detect_stack_use_after_return=0:new_delete_type_mismatch=0"
export LSAN_OPTIONS="suppressions=$PWD/tests/sanitizers/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export TSAN_OPTIONS="suppressions=$PWD/tests/sanitizers/tsan.supp:halt_on_error=1:second_deadlock_stack=1"
cd "$OUT"
if [ $# -gt 0 ]; then SUBSET=("$@"); fi
# Sanitized programs run 3-15x slower (ASan ~3x, TSan 5-15x): the real-time
# tests stretch their waits and slow their replays by HOPNAV_TEST_TIME_SCALE
# (tests/support/time_scale.hpp), so they test the node and not the slowdown;
# ctest's per-test limit grows with it. One test at a time per core.
echo "sanitize: real-time tests slowed ${HOPNAV_TEST_TIME_SCALE}x (HOPNAV_TEST_TIME_SCALE)"
ctest --output-on-failure -j"$(nproc)" --timeout "$TIMEOUT_S" "${SUBSET[@]}"
