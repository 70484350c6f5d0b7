#!/usr/bin/env bash
# Load and soak figures of the node (README, "Reliability"): programs that
# print figures, not tests.
#   bash scripts/reliability.sh load   # wrk against the API while a 30 Hz replay runs
#   bash scripts/reliability.sh soak   # 32 min of flight at 20x: RSS and open files sampled
# Both use the demo dataset (build/demo/dataset, rendered if missing) on DDS
# domain 91 and write build/reliability/<mode>.txt (and soak.csv, soak.svg).
set -euo pipefail
cd "$(dirname "$0")/.."
MODE="${1:-}"
[ "$MODE" = load ] || [ "$MODE" = soak ] || { echo "usage: reliability.sh load|soak" >&2; exit 2; }
OUT=build/reliability
DATA=build/demo/dataset
DOMAIN=91
mkdir -p "$OUT"
[ -f "$DATA/meta.json" ] || ./build/bin/hop-sim config/scenarios/demo.json "$DATA" > /dev/null
command -v wrk > /dev/null || { echo "reliability: wrk is missing (scripts/setup.sh installs it)" >&2; exit 1; }

NODE_PID=""
cleanup() { [ -n "$NODE_PID" ] && kill "$NODE_PID" 2>/dev/null || true; }
trap cleanup EXIT

# Starts a node on a free HTTP port; sets NODE_PID and PORT.
start_node() {
  local log="$1"
  ./build/bin/hopnav-node --domain "$DOMAIN" --http-port 0 --flight-log "$OUT/flights" --quiet > "$log" 2>&1 &
  NODE_PID=$!
  PORT=""
  for _ in $(seq 100); do
    PORT=$(grep -o -m1 'HTTP on http://127.0.0.1:[0-9]*' "$log" | grep -o '[0-9]*$' || true)
    [ -n "$PORT" ] && break
    sleep 0.1
  done
  [ -n "$PORT" ] || { cat "$log"; echo "reliability: the node did not start" >&2; exit 1; }
}
stop_node() { kill -INT "$NODE_PID"; wait "$NODE_PID"; NODE_PID=""; }
# "N received, N dropped by the queue, latency p99 X ms" of the running node.
frame_figures() {
  echo "$(status_field counts.frames_received) received, $(status_field counts.frames_dropped_queue) dropped by the queue," \
       "latency p99 $(status_field latency_ms.p99) ms"
}
status_field() {  # a number from /api/v1/status, by a jq-like dotted path
  curl -s "http://127.0.0.1:$PORT/api/v1/status" |
    python3 -c "import json,sys; d=json.load(sys.stdin)
for k in '$1'.split('.'): d=d[k]
print(d)"
}

if [ "$MODE" = load ]; then
  # The demo camera runs at 0.5 Hz: at 60x real time the replay delivers 30 frames/s.
  RATE=60
  LAPS=12
  echo "load: 1) the replay alone (30 frames/s, ${LAPS} laps of the demo flight)"
  start_node "$OUT/load_node_alone.log"
  ./build/bin/hopnav-replay "$DATA" --domain "$DOMAIN" --rate "$RATE" --loop "$LAPS" > "$OUT/load_replay_alone.log"
  sleep 1
  alone=$(frame_figures)
  stop_node

  echo "load: 2) the same replay with wrk on /api/v1/status, /api/v1/trajectory and a tile"
  start_node "$OUT/load_node_wrk.log"
  TILE=$(curl -s "http://127.0.0.1:$PORT/api/v1/map" | python3 -c "
import json,math,sys
m=json.load(sys.stdin); b=m['bounds']; z=m['tiles']['native_zoom']
lat=(b['south']+b['north'])/2; lon=(b['west']+b['east'])/2; n=2**z
x=int((lon+180)/360*n); y=int((1-math.asinh(math.tan(math.radians(lat)))/math.pi)/2*n)
print(f'/tiles/{z}/{x}/{y}.png')")
  ./build/bin/hopnav-replay "$DATA" --domain "$DOMAIN" --rate "$RATE" --loop "$LAPS" > "$OUT/load_replay_wrk.log" &
  REPLAY_PID=$!
  sleep 3  # the first fix and some track
  : > "$OUT/load.txt"
  for path in /api/v1/status "/api/v1/trajectory?limit=100" "$TILE"; do
    # The load generator shares this machine's two cores with the node: it runs
    # at the HTTP workers' nice level (10), so that it competes with them,
    # not with the localiser it is meant to disturb only through the server.
    nice -n 10 wrk -t2 -c16 -d8s --latency "http://127.0.0.1:$PORT$path" > "$OUT/wrk.txt" 2>&1
    rps=$(awk '/Requests\/sec/ {print $2}' "$OUT/wrk.txt")
    p99=$(awk '$1 == "99%" {print $2}' "$OUT/wrk.txt")
    p50=$(awk '$1 == "50%" {print $2}' "$OUT/wrk.txt")
    errors=$(awk '/Non-2xx|Socket errors/ {print}' "$OUT/wrk.txt" | tr '\n' ' ')
    printf "%-32s %10s req/s   p50 %8s   p99 %8s   %s\n" "$path" "$rps" "$p50" "$p99" "${errors:-no errors}" | tee -a "$OUT/load.txt"
  done
  wait "$REPLAY_PID"
  sleep 1
  with_wrk=$(frame_figures)
  stop_node
  printf "frames: replay alone %s\nframes: with wrk     %s\n" "$alone" "$with_wrk" | tee -a "$OUT/load.txt"
  echo "load: figures in $OUT/load.txt"
  exit 0
fi

# Soak: 8 laps of the 4-minute demo flight (32 min of flight time) at 20x.
RATE=20
LAPS=8
echo "soak: ${LAPS} laps of the demo flight at ${RATE}x, RSS and open files every 2 s"
start_node "$OUT/soak_node.log"
./build/bin/hopnav-replay "$DATA" --domain "$DOMAIN" --rate "$RATE" --loop "$LAPS" > "$OUT/soak_replay.log" &
REPLAY_PID=$!
echo "t_s,rss_kib,open_fds,frames_received" > "$OUT/soak.csv"
start_s=$(date +%s.%N)
while kill -0 "$REPLAY_PID" 2>/dev/null; do
  rss=$(awk '/VmRSS/ {print $2}' "/proc/$NODE_PID/status")
  fds=$(ls "/proc/$NODE_PID/fd" | wc -l)
  frames=$(status_field counts.frames_received 2>/dev/null || echo 0)
  t=$(echo "$(date +%s.%N) - $start_s" | bc)
  echo "$t,$rss,$fds,$frames" >> "$OUT/soak.csv"
  printf "\rsoak: %6.0f s  RSS %7d KiB  fds %4d  frames %6d" "$t" "$rss" "$fds" "$frames"
  sleep 2
done
echo
wait "$REPLAY_PID"
sleep 1
received=$(status_field counts.frames_received)
localised=$(status_field counts.frames_localised)
dropped=$(status_field counts.frames_dropped_queue)
stop_node
# Warm-up: the first lap. Growth: the mean of the last tenth of the run
# against the sample at the end of the first lap.
python3 - "$OUT" "$LAPS" "$received" "$localised" "$dropped" <<'PY' | tee "$OUT/soak.txt"
import csv, sys
out, laps, received, localised, dropped = sys.argv[1], int(sys.argv[2]), sys.argv[3], sys.argv[4], sys.argv[5]
rows = [r for r in csv.DictReader(open(f"{out}/soak.csv"))]
rows = [r for r in rows if int(r["frames_received"]) > 0]
total = int(rows[-1]["frames_received"])
warm = next(r for r in rows if int(r["frames_received"]) >= total / laps)
tail = rows[-max(1, len(rows) // 10):]
for key, name in (("rss_kib", "RSS"), ("open_fds", "open files")):
    base = float(warm[key]); end = sum(float(r[key]) for r in tail) / len(tail)
    peak = max(float(r[key]) for r in rows)
    print(f"{name:10s}: after the first lap {base:.0f}, at the end {end:.0f} ({100 * (end - base) / base:+.1f} %), peak {peak:.0f}")
print(f"frames: {received} received, {localised} localised, {dropped} dropped by the queue, over {float(rows[-1]['t_s']):.0f} s")
# A small SVG of RSS over time.
w, h = 640, 240
ts = [float(r["t_s"]) for r in rows]; rss = [float(r["rss_kib"]) / 1024 for r in rows]
lo, hi = 0.0, max(rss) * 1.1
pts = " ".join(f"{40 + (t - ts[0]) / (ts[-1] - ts[0] + 1e-9) * (w - 60):.1f},{h - 30 - (v - lo) / (hi - lo) * (h - 50):.1f}" for t, v in zip(ts, rss))
svg = f'''<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" font-family="sans-serif" font-size="11">
<rect width="{w}" height="{h}" fill="white"/><polyline fill="none" stroke="#1565c0" stroke-width="1.5" points="{pts}"/>
<line x1="40" y1="{h-30}" x2="{w-20}" y2="{h-30}" stroke="#999"/><line x1="40" y1="20" x2="40" y2="{h-30}" stroke="#999"/>
<text x="44" y="16">hopnav-node RSS (MiB) over a {laps}-lap soak, {ts[-1]-ts[0]:.0f} s; max {max(rss):.0f} MiB</text>
<text x="4" y="24">{hi:.0f}</text><text x="4" y="{h-30}">0</text><text x="{w-60}" y="{h-12}">time (s)</text></svg>'''
open(f"{out}/soak.svg", "w").write(svg)
PY
echo "soak: figures in $OUT/soak.txt, samples in $OUT/soak.csv, plot $OUT/soak.svg"
