#!/usr/bin/env bash
# The main job on the embedded demo: installs what is missing, builds, renders
# the demo flight (second-date Sentinel-2 frames over the first-date map),
# and flies it through the product: hopnav-replay publishes the frames,
# attitude and altitude over DDS, hopnav-node localises them, hopnav-echo
# prints the geo-poses with their error against ground truth.
# Everything lands in build/demo/ (dataset, node.log, echo.log). While it
# runs, the dashboard is at http://127.0.0.1:8080/ (the node's HTTP port).
# Options: --rate R (replay speed, default 20x real time), --domain N (default 0),
# --watch (replay at 2x and keep the node and its dashboard up until Ctrl-C).
set -euo pipefail
cd "$(dirname "$0")/.."
RATE=""
DOMAIN=0
WATCH=0
while [ $# -gt 0 ]; do
  case "$1" in
    --rate) RATE="$2"; shift 2 ;;
    --domain) DOMAIN="$2"; shift 2 ;;
    --watch) WATCH=1; shift ;;
    *) echo "demo.sh: unknown option $1 (--rate R, --domain N, --watch)" >&2; exit 1 ;;
  esac
done
if [ -z "$RATE" ]; then RATE=$([ "$WATCH" = 1 ] && echo 2 || echo 20); fi

bash scripts/setup.sh
bash scripts/build.sh
OUT=build/demo
mkdir -p "$OUT"
echo "demo: rendering the demo flight into $OUT/dataset"
./build/bin/hop-sim config/scenarios/demo.json "$OUT/dataset" > "$OUT/sim.log"

NODE_PID=""
ECHO_PID=""
cleanup() {
  [ -n "$ECHO_PID" ] && kill "$ECHO_PID" 2>/dev/null || true
  [ -n "$NODE_PID" ] && kill "$NODE_PID" 2>/dev/null || true
}
trap cleanup EXIT

./build/bin/hopnav-node --config config/default.json --domain "$DOMAIN" > "$OUT/node.log" 2>&1 &
NODE_PID=$!
./build/bin/hopnav-echo --domain "$DOMAIN" --truth "$OUT/dataset" > "$OUT/echo.log" 2>&1 &
ECHO_PID=$!
# The echo must hear every pose: the flight starts once it has matched the
# node's outputs (their transient-local history would also cover a late match).
for _ in $(seq 1 300); do
  grep -q "^hopnav-echo: matched" "$OUT/echo.log" 2>/dev/null && break
  kill -0 "$ECHO_PID" 2>/dev/null || { cat "$OUT/echo.log"; echo "demo: hopnav-echo exited" >&2; exit 1; }
  sleep 0.1
done
grep -q "^hopnav-echo: matched" "$OUT/echo.log" || { echo "demo: hopnav-echo did not match the node in 30 s" >&2; exit 1; }
echo "demo: hopnav-node (pid $NODE_PID) and hopnav-echo matched; replaying at ${RATE}x"
echo "demo: dashboard at http://127.0.0.1:8080/ while the node runs (--watch keeps it up)"
./build/bin/hopnav-replay "$OUT/dataset" --rate "$RATE" --domain "$DOMAIN"
if [ "$WATCH" = 1 ]; then
  echo "demo: flight replayed; the node keeps serving its dashboard until Ctrl-C"
  trap 'echo; echo "demo: stopping"' INT
  wait "$NODE_PID" || true  # returns on Ctrl-C
  trap - INT
fi
kill -INT "$NODE_PID" 2>/dev/null || true
wait "$NODE_PID"
NODE_PID=""
# The node waits for its last outputs to be acknowledged before it exits, so
# the echo has heard everything by now.
kill -INT "$ECHO_PID" 2>/dev/null || true  # gone already if Ctrl-C reached it
wait "$ECHO_PID" || true
ECHO_PID=""
echo "demo: the node said:"
grep -E "frames|stopped" "$OUT/node.log" | tail -2
echo "demo: the first and last poses heard (all in $OUT/echo.log):"
grep -m 3 "^pose" "$OUT/echo.log"  # -m, not | head: under pipefail head closing early fails grep with SIGPIPE
echo "   ..."
grep "^pose" "$OUT/echo.log" | tail -3
tail -1 "$OUT/echo.log"
