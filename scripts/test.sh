#!/usr/bin/env bash
# Installs what is missing, builds, and runs the whole test suite with CTest,
# then every fuzz target for 6 s (HOPNAV_FUZZ_SECONDS) under libFuzzer
# (clang, ASan, UBSan; its own build in build-fuzz-smoke/; HOPNAV_FUZZ_SMOKE=0
# leaves it out, e.g. while iterating). Arguments go to ctest: `-L unit` runs
# the quick suite only (labels: unit, integration, node, browser, fuzz).
# Tests on ../shared/data skip with a message when it is absent (fail with
# HOPNAV_REQUIRE_SHARED_DATA=1, as .ci/run sets it).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
(cd build && ctest --output-on-failure -j"$(nproc)" "$@")
if [ "${HOPNAV_FUZZ_SMOKE:-1}" != 0 ]; then
  bash scripts/fuzz.sh --smoke --seconds "${HOPNAV_FUZZ_SECONDS:-6}"
fi
