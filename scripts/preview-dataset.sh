#!/usr/bin/env bash
# A picture of a dataset folder made by hop-sim: the map with the ground-truth
# path and frame footprints, and a strip of sample frames.
#   scripts/preview-dataset.sh DATASET [OUT.png]   (default DATASET/preview.png)
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
if [ $# -lt 1 ]; then echo "usage: $0 DATASET [OUT.png]" >&2; exit 1; fi
[ -x "$here/build/bin/hop-sim-preview" ] || bash "$here/scripts/build.sh"
"$here/build/bin/hop-sim-preview" "$1" "${2:-$1/preview.png}"
