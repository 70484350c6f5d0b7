#!/usr/bin/env bash
# Map size against memory, first fix and per-frame time (README "Large maps").
# usage: scripts/bench-scale.sh [MEGAPIXELS...]   (default: 1 4 16 64 250)
#        scripts/bench-scale.sh --table            (only remake the table)
# Makes each mosaic once in build/large/N/ (hop-make-large-map, from
# ../shared/data), runs hop-bench-scale on it at 30 frames/s and writes
# build/large/N/result.json, then build/large/scale.md: a table of every size
# measured so far.
set -euo pipefail
cd "$(dirname "$0")/.."
sizes=("$@")
[ ${#sizes[@]} -gt 0 ] || sizes=(1 4 16 64 250)
[ "${sizes[0]}" = "--table" ] && sizes=()
[ ${#sizes[@]} -eq 0 ] || bash scripts/build.sh >/dev/null
frames=${HOPNAV_SCALE_FRAMES:-1500}
out=build/large
mkdir -p "$out"
for n in "${sizes[@]+"${sizes[@]}"}"; do
  dir="$out/$n"
  if [ ! -f "$dir/map.hopmap" ] || [ ! -f "$dir/world.hopmap" ]; then
    echo "== making the $n Mpx mosaic"
    build/bin/hop-make-large-map --out "$dir" --megapixels "$n"
  fi
  echo "== $n Mpx: $frames frames at 30 Hz"
  /usr/bin/time -f "%M" -o "$dir/time.txt" \
    build/bin/hop-bench-scale --dir "$dir" --frames "$frames" --rate-hz 30 --json "$dir/result.json" >/dev/null
done
{
  echo "| map | load | first fix (load + global) | first fix right | global hits | global median | per-frame median | p99 | max | correct fixes | HOG tiles built / prefetched | peak RSS |"
  echo "|---|---|---|---|---|---|---|---|---|---|---|---|"
  # Every size measured so far, smallest first.
  python3 - "$out" <<'PY'
import glob, json, os, sys
results = [json.load(open(f)) for f in glob.glob(os.path.join(sys.argv[1], "*", "result.json"))]
for r in sorted(results, key=lambda r: r["megapixels"]):
  print(f"| {r['megapixels']:.0f} Mpx ({r['width']} px) | {r['load_s']*1000:.0f} ms | {r['first_fix_s']:.2f} s | "
      f"{'yes' if r['first_fix_accepted'] and r['first_fix_error_px'] <= 5 else 'no'} ({r['first_fix_error_px']:.0f} px) | "
      f"{r['global_within_5px']}/{r['global_trials']} | {r['global_ms_median']:.0f} ms | {r['frame_ms_median']:.2f} ms | "
      f"{r['frame_ms_p99']:.2f} ms | {r['frame_ms_max']:.0f} ms | {100*r['correct']:.1f} % | "
      f"{r['hog_tiles_built']} / {r['hog_tiles_prefetched']} | {r['peak_rss_mib']:.0f} MiB |")
PY
} > "$out/scale.md"
cat "$out/scale.md"
