#!/usr/bin/env bash
# Configures and builds hopnav (Release) into build/. Used by demo.sh and test.sh.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE="${BUILD_TYPE:-Release}" > build.log 2>&1 || { cat build.log; exit 1; }
# Warnings and errors shown, everything in build.log; with pipefail the
# pipeline fails when the build does, whatever grep found.
if ! cmake --build build -j"$(nproc)" 2>&1 | tee -a build.log | { grep -E "warning|error|FAILED" || true; }; then
  echo "build: failed (the whole log: build.log)" >&2
  exit 1
fi
