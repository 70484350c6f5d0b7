#!/usr/bin/env bash
# The main job on the embedded demo: installs what is missing, builds, and runs
# the offline registration demo (frames of one date registered on another).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
./build/bin/hop-demo --out build/demo "$@"
