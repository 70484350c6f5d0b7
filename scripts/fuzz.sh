#!/usr/bin/env bash
# The fuzz targets (tests/fuzz/): builds them with clang, libFuzzer,
# AddressSanitizer and UndefinedBehaviorSanitizer into build-fuzz/, then runs
# each for --seconds S (default 60) on a working copy of its seed corpus
# (tests/fuzz/corpus/<target>/, never modified). Stops with exit code 1 at
# the first crash, leak or timeout; the input that caused it is kept in
# build-fuzz/findings/<target>/. Prints one line per target with the
# executions done.
#   bash scripts/fuzz.sh [--seconds S] [--smoke] [--write-seeds] [TARGET...]
# CI's smoke run (scripts/test.sh) is `--smoke --seconds 6` over every target.
set -euo pipefail
cd "$(dirname "$0")/.."
SECONDS_EACH=60
WRITE_SEEDS=0
SMOKE=0
TARGETS=()
while [ $# -gt 0 ]; do
  case "$1" in
    --seconds) SECONDS_EACH="$2"; shift 2 ;;
    --write-seeds) WRITE_SEEDS=1; shift ;;
    --smoke) SMOKE=1; shift ;;
    -*) echo "fuzz.sh: unknown option $1" >&2; exit 2 ;;
    *) TARGETS+=("$1"); shift ;;
  esac
done
ALL=(fuzz_image_message fuzz_sensor_messages fuzz_config_json fuzz_scenario_json fuzz_dataset
     fuzz_georeference fuzz_http_requests fuzz_flight_log fuzz_map_cache)
[ ${#TARGETS[@]} -eq 0 ] && TARGETS=("${ALL[@]}")

bash scripts/setup.sh > /dev/null
# -O1 with line tables: libFuzzer's usual build (readable stacks, half the
# compile time of -O2 -g). --smoke (CI's few seconds a target, built from
# scratch every time) compiles at -O0 in its own folder: 2.6 instead of 4 min
# on two cores, for fewer executions a second, which a smoke run can spare.
OUT=build-fuzz
OPT=-O1
if [ "$SMOKE" = 1 ]; then OUT=build-fuzz-smoke; OPT=-O0; fi
CC=clang CXX=clang++ cmake -S . -B "$OUT" -G Ninja -DCMAKE_BUILD_TYPE=Fuzz \
  -DCMAKE_C_FLAGS_FUZZ="$OPT -gline-tables-only" -DCMAKE_CXX_FLAGS_FUZZ="$OPT -gline-tables-only" -DHOPNAV_FUZZ=ON \
  -DHOPNAV_SANITIZE=address,undefined -DHOPNAV_BUILD_TESTS=OFF -DHOPNAV_BUILD_BENCHMARKS=OFF > "$OUT.log" 2>&1 \
  || { cat "$OUT.log"; exit 1; }
echo "fuzz: building ${TARGETS[*]} (clang, ASan, UBSan)"
cmake --build "$OUT" -j"$(nproc)" --target "${TARGETS[@]}" fuzz_write_seeds >> "$OUT.log" 2>&1 \
  || { grep -E "error|FAILED" "$OUT.log" | head -30; echo "fuzz: build failed ($OUT.log)" >&2; exit 1; }
if [ "$WRITE_SEEDS" = 1 ]; then
  "$OUT/bin/fuzz_write_seeds" tests/fuzz/corpus
  echo "fuzz: binary seeds written into tests/fuzz/corpus/"
fi

# Leaks are reported by ASan at exit; GDAL and Fast DDS keep process-wide
# caches on purpose, which tests/sanitizers/lsan.supp names.
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1"
export LSAN_OPTIONS="suppressions=$PWD/tests/sanitizers/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
for t in "${TARGETS[@]}"; do
  work="$OUT/corpus/$t"
  findings="$OUT/findings/$t"
  mkdir -p "$work" "$findings"
  cp -n tests/fuzz/corpus/"$t"/* "$work"/ 2>/dev/null || true
  log="$OUT/$t.log"
  echo "fuzz: $t for ${SECONDS_EACH} s ..."
  if ! "$OUT/bin/$t" "$work" -max_total_time="$SECONDS_EACH" -timeout=10 -rss_limit_mb=2048 -max_len=65536 \
      -artifact_prefix="$findings/" -print_final_stats=1 > "$log" 2>&1; then
    tail -40 "$log"
    echo "fuzz: $t FAILED: reproducer in $findings/ (log $log)" >&2
    exit 1
  fi
  runs=$(grep -Eo "stat::number_of_executed_units: *[0-9]+" "$log" | grep -Eo "[0-9]+$" || echo "?")
  files=$(find "$work" -type f | wc -l)
  echo "fuzz: $t ok: $runs runs in ${SECONDS_EACH} s, corpus $files inputs, no crash, leak or timeout"
done
