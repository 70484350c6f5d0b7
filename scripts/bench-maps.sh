#!/usr/bin/env bash
# Map ingestion against time and memory (docs/maps.md "Measured").
# usage: scripts/bench-maps.sh [MEGAPIXELS...]   (default: 250)
#   HOPNAV_MAP_FORMATS="vrt mbtiles xyz"          the sources to ingest (default all three)
# For each size: the real-imagery mosaic of hop-make-large-map (build/large/N/,
# shared with bench-scale.sh) cut into 4 x 4 GeoTIFFs and gathered by a VRT;
# from the VRT an MBTiles file (gdal_translate) and an XYZ folder
# (gdal2tiles.py, the zoom just finer than the map). Each is ingested by
# `hopnav-map ingest` and the map file's first global fix found cold (page
# cache dropped where allowed) by hop-locate on a 208-px crop of the mosaic
# itself (this measures loading and searching a map this size, not matching
# across dates: evaluation.md does that). Peak RSS is the whole process's (GNU time). Prints a table of every
# size and format measured so far and writes it to build/large/maps.md.
# Sources are made once; maps are ingested anew.
set -euo pipefail
cd "$(dirname "$0")/.."
sizes=("$@")
[ ${#sizes[@]} -gt 0 ] || sizes=(250)
formats=${HOPNAV_MAP_FORMATS:-vrt mbtiles xyz}
px_per_m=3.15
bash scripts/build.sh >/dev/null
out=build/large
mkdir -p "$out"
table="$out/maps.md"

drop_caches() { sync; (echo 3 > /proc/sys/vm/drop_caches) 2>/dev/null || true; }

# The web-Mercator zoom just finer than px_per_m at the mosaic's latitude.
zoom_for() {
  python3 -c "import math,sys; lat=float(sys.argv[1]); ppm=float(sys.argv[2])
z=0
while 1/(2*20037508.342789244/(256*2**z)*math.cos(math.radians(lat)))<ppm: z+=1
print(z)" "$1" "$px_per_m"
}

for n in "${sizes[@]}"; do
  dir="$out/$n"
  src="$dir/sources"
  if [ ! -f "$dir/map.tif" ]; then
    echo "== making the $n Mpx mosaic"
    build/bin/hop-make-large-map --out "$dir" --megapixels "$n"
  fi
  mkdir -p "$src"
  side=$(gdalinfo "$dir/map.tif" | sed -n 's/^Size is \([0-9]*\), .*/\1/p')
  if [ ! -f "$src/map.vrt" ]; then
    echo "== cutting the mosaic into 16 GeoTIFFs and a VRT"
    step=$(( (side + 3) / 4 ))
    for i in 0 1 2 3; do for j in 0 1 2 3; do
      gdal_translate -q -srcwin $((i * step)) $((j * step)) $step $step -co TILED=YES \
        "$dir/map.tif" "$src/part_${i}_${j}.tif" &
    done; wait; done
    gdalbuildvrt -q "$src/map.vrt" "$src"/part_*.tif
  fi
  lat=$(gdalinfo -json "$src/map.vrt" | python3 -c "import json,sys; print(json.load(sys.stdin)['wgs84Extent']['coordinates'][0][0][1])")
  zoom=$(zoom_for "$lat")
  if [[ " $formats " == *" mbtiles "* ]] && [ ! -f "$src/map.mbtiles" ]; then
    echo "== MBTiles (gdal_translate)"
    gdal_translate -q -of MBTiles -co ZOOM_LEVEL_STRATEGY=UPPER "$src/map.vrt" "$src/map.mbtiles.tmp"
    mv "$src/map.mbtiles.tmp" "$src/map.mbtiles"
  fi
  if [[ " $formats " == *" xyz "* ]] && [ ! -f "$src/xyz.done" ]; then
    echo "== XYZ tiles at zoom $zoom (gdal2tiles.py; minutes)"
    rm -rf "$src/xyz"
    gdal2tiles.py -q -z "$zoom" --xyz --processes=2 "$src/map.vrt" "$src/xyz" >/dev/null
    touch "$src/xyz.done"
  fi
  # A 208-px crop of the mosaic, centred at a known map pixel.
  cx=$(( side * 3 / 5 )); cy=$(( side * 2 / 5 ))
  gdal_translate -q -of PNG -srcwin $((cx - 104)) $((cy - 104)) 208 208 "$dir/map.tif" "$dir/crop.png"
  for f in $formats; do
    case $f in
      vrt) source="$src/map.vrt" ;;
      mbtiles) source="$src/map.mbtiles" ;;
      xyz) source="$src/xyz" ;;
      *) echo "unknown format $f" >&2; exit 2 ;;
    esac
    map="$src/$f.hopmap"
    rm -f "$map"
    drop_caches
    echo "== $n Mpx from $f: ingest"
    /usr/bin/time -f "%e %M" -o "$src/$f.ingest.time" \
      build/bin/hopnav-map ingest "$source" --px-per-m "$px_per_m" --out "$map" | tail -1
    drop_caches
    echo "== $n Mpx from $f: first global fix, cold"
    /usr/bin/time -f "%e %M" -o "$src/$f.fix.time" \
      build/bin/hop-locate --map "$map" --image "$dir/crop.png" > "$src/$f.fix.txt" || true
    read -r ingest_s ingest_kb < "$src/$f.ingest.time"
    fix_s=$(tail -1 "$src/$f.fix.time" | cut -d' ' -f1); fix_kb=$(tail -1 "$src/$f.fix.time" | cut -d' ' -f2)
    # The crop's centre on the map file's grid (the VRT's grid is the mosaic's own).
    error=$(python3 - "$src/$f.fix.txt" "$map" "$dir/map.tif" "$cx" "$cy" <<'PY'
import subprocess, sys
fix = dict(l.split(": ", 1) for l in open(sys.argv[1]).read().split("\n") if ": " in l)
if fix.get("status") != "fixed":
    print("no fix (" + fix.get("status", "error") + ")"); sys.exit()
# Where the crop centre is in lat/lon (map.tif's georeference).
info = subprocess.run(["gdaltransform", "-t_srs", "EPSG:4326", sys.argv[3]], input=f"{sys.argv[4]} {sys.argv[5]}\n",
                      capture_output=True, text=True).stdout.split()
lon, lat = float(info[0]), float(info[1])
import math
dlat = (float(fix["lat"]) - lat) * 111320.0
dlon = (float(fix["lon"]) - lon) * 111320.0 * math.cos(math.radians(lat))
print(f"{math.hypot(dlat, dlon):.1f} m")
PY
)
    mpx=$(build/bin/hopnav-map info "$map" | sed -n 's/^size .*(\([0-9.]*\) Mpx).*/\1/p')
    echo "| $n | $mpx Mpx from $f | $ingest_s s | $((ingest_kb / 1024)) MiB | $fix_s s | $((fix_kb / 1024)) MiB | $error |" \
      > "$src/$f.row"
  done
done
# Every size and format measured so far, smallest first.
{
  echo "| map | ingest | ingest peak RSS | first global fix, cold | its peak RSS | fix error |"
  echo "|---|---|---|---|---|---|"
  cat "$out"/*/sources/*.row 2>/dev/null | sort -t'|' -k2,2n -s | cut -d'|' -f1,3-
} | tee "$table"
