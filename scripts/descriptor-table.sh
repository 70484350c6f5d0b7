#!/usr/bin/env bash
# The crop benchmark behind docs/evaluation.md's descriptor table: second-date
# crops of every LEVIR-CD pair, Sentinel-2 and Puerto Rico registered on the
# first date's map by each descriptor, at two window sizes, +-15 px prediction
# error (a +-20 px search). Prints one markdown row per pair, window and
# descriptor: within 1 / 1.5 px and the median, against the georeference and
# after the pair's own smooth displacement (hop-bench-accuracy's "table" line).
#   bash scripts/descriptor-table.sh [CROPS]      (default 100 crops per row)
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
data="${HOPNAV_SHARED_DATA:-$here/../shared/data}"
crops="${1:-100}"
bench="$here/build/bin/hop-bench-accuracy"
[ -x "$bench" ] || bash "$here/scripts/build.sh"
pairs=()
for k in 1 2 3 4 5; do pairs+=("levir test_$k|levir-buda/A/test_$k.png|levir-buda/B/test_$k.png|2"); done
pairs+=("sentinel-2|sentinel2-pair/ref_S2A_20160608T153121_T33UUU_sub.jp2|sentinel2-pair/tgt_S2A_20160529T153631_T33UUU_sub.jp2|0.1")
pairs+=("puerto rico|puerto-rico/pre/tile_0_107.tif|puerto-rico/post/tile_0_107.tif|3.28")
own_pixel="$(mktemp)"
trap 'rm -f "$own_pixel"' EXIT
echo '{"preset": "hopnav", "localizer": {"cfog": {"min_matched_window_px": 0}}}' > "$own_pixel"
echo "| pair | window | descriptor | within 1 px | within 1.5 px | median px | after displacement: within 1 px | within 1.5 px | median px |"
echo "|---|---|---|---|---|---|---|---|---|"
for p in "${pairs[@]}"; do
  IFS='|' read -r name map world ppm <<<"$p"
  for window in 96 192; do
    descriptors=("HOG 16-px cells|--matcher hop --cell 16" "HOG 8-px cells|--matcher hop --cell 8" "NCC|--matcher ncc"
                 "gradient NCC|--matcher gradient_ncc" "CFOG|--matcher cfog")
    # The default matches a 192-px window on the map halved where its pixel
    # stays within 1 m (cfog.min_matched_window_px): the same at the map's own pixel.
    [ "$window" -ge 192 ] && descriptors+=("CFOG, map's own pixel|--matcher cfog --config $own_pixel")
    for d in "${descriptors[@]}"; do
      IFS='|' read -r label opts <<<"$d"
      # shellcheck disable=SC2086
      line=$("$bench" --map "$data/$map" --world "$data/$world" --px-per-m "$ppm" --window "$window" $opts \
             --count "$crops" --seed 3 2>/dev/null | grep '^table:' || true)
      if [ -z "$line" ]; then echo "| $name | $window | $label | (no crops) | | | | | |"; continue; fi
      # "table: ... georeference: A % / B % / C px; after ...: D % / E % / F px"
      read -r a b c d2 e f < <(echo "$line" | sed -E 's/[^0-9.-]+/ /g' | awk '{print $(NF-5), $(NF-4), $(NF-3), $(NF-2), $(NF-1), $NF}')
      echo "| $name | $window | $label | $a % | $b % | $c | $d2 % | $e % | $f |"
    done
  done
done
