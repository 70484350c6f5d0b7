#!/usr/bin/env bash
# Renders a standard scenario and evaluates every method on it side by side:
#   scripts/evaluate.sh turku-single [hop-eval options...]
#   scripts/evaluate.sh clean/turku-single   (the clean-profile twin)
# writes build/eval/<scenario>/{dataset/,report.json,plots/} and prints the table.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
if [ $# -lt 1 ]; then echo "usage: $0 SCENARIO [hop-eval options]   (scenarios: $(cd "$here/config/scenarios" && ls *.json clean/*.json | sed 's/.json//' | tr '\n' ' '))" >&2; exit 1; fi
name="$1"; shift
scenario="$here/config/scenarios/$name.json"
[ -f "$scenario" ] || { echo "no scenario $scenario" >&2; exit 1; }
[ -x "$here/build/bin/hop-eval" ] || bash "$here/scripts/build.sh"
out="$here/build/eval/$name"
rm -rf "$out/dataset"
mkdir -p "$out"
"$here/build/bin/hop-sim" "$scenario" "$out/dataset"
"$here/build/bin/hop-sim-preview" "$out/dataset" "$out/dataset-preview.png"
"$here/build/bin/hop-eval" "$out/dataset" --json "$out/report.json" --plots "$out/plots" "$@"
