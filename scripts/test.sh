#!/usr/bin/env bash
# Installs what is missing, builds, and runs the whole test suite with CTest,
# then every fuzz target for 10 s under libFuzzer (clang, ASan, UBSan; its own
# build in build-fuzz/; HOPNAV_FUZZ_SMOKE=0 leaves it out, e.g. while
# iterating). Tests on ../shared/data skip with a message when it is absent.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
(cd build && ctest --output-on-failure -j"$(nproc)" "$@")
if [ "${HOPNAV_FUZZ_SMOKE:-1}" != 0 ]; then
  bash scripts/fuzz.sh --seconds 10
fi
