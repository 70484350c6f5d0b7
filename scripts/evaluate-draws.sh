#!/usr/bin/env bash
# Renders one standard scenario with several seeds (other draws of every
# random error source and of the synthetic relief) and evaluates each:
#   scripts/evaluate-draws.sh levir-2date 1,2,3 [hop-eval options...]
#   scripts/evaluate-draws.sh levir-low 2,3 --methods of_only,hop,hop_dem
#   scripts/evaluate-draws.sh levir-low 1,2,3 --label variant --config my.json
# writes build/eval/<scenario>/draws[/<label>]/seed-<N>/{dataset/,report.json,eval.txt}
# and prints, per seed, hop-eval's table, its first fixes and its rejections,
# then every method's figures side by side over the seeds with their median
# and worst (scripts/summarise-draws.py): where most frames fail, one seed's
# figures are one draw (evaluation.md, "How much one run says"), so a change
# is judged on the draws together. --label keeps a variant's draws apart from
# another's (the datasets are rendered again per label).
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
if [ $# -lt 2 ]; then
  echo "usage: $0 SCENARIO SEED[,SEED...] [--label NAME] [hop-eval options]   (scenarios: $(cd "$here/config/scenarios" && ls *.json | sed 's/.json//' | tr '\n' ' '))" >&2
  exit 1
fi
name="$1"; seeds="$2"; shift 2
scenario="$here/config/scenarios/$name.json"
[ -f "$scenario" ] || { echo "no scenario $scenario" >&2; exit 1; }
[[ "$seeds" =~ ^[0-9]+(,[0-9]+)*$ ]] || { echo "seeds must be numbers separated by commas, not '$seeds'" >&2; exit 1; }
draws="$here/build/eval/$name/draws"
if [ "${1:-}" = "--label" ]; then
  label="${2:-}"
  [[ "$label" =~ ^[A-Za-z0-9._-]+$ ]] || { echo "--label needs a name of letters, digits, '.', '_' or '-', not '$label'" >&2; exit 1; }
  draws="$draws/$label"
  shift 2
fi
[ -x "$here/build/bin/hop-eval" ] || bash "$here/scripts/build.sh"

IFS=',' read -r -a seed_list <<< "$seeds"
for seed in "${seed_list[@]}"; do
  out="$draws/seed-$seed"
  rm -rf "$out/dataset"
  mkdir -p "$out"
  echo "== $name, seed $seed: rendering" >&2
  "$here/build/bin/hop-sim" "$scenario" "$out/dataset" --seed "$seed" > "$out/render.txt"
  echo "== $name, seed $seed: evaluating" >&2
  "$here/build/bin/hop-eval" "$out/dataset" --json "$out/report.json" "$@" > "$out/eval.txt"
done

reports=()
for seed in "${seed_list[@]}"; do
  out="$draws/seed-$seed"
  reports+=("$out/report.json")
  echo
  echo "## $name, seed $seed ($out)"
  # The table (from its header to the blank line after it), the first fixes
  # and the counted rejections.
  sed -n '/^method /,/^$/p' "$out/eval.txt"
  grep -E '^first fix|rejected|: counted' "$out/eval.txt" || true
done

echo
echo "## $name over the draws"
python3 "$here/scripts/summarise-draws.py" "${reports[@]}"
