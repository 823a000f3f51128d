#!/usr/bin/env bash
# The CAN backend's soak run (not in CI; docs/CAN.md "Soak"): walk-server with the `can` motors on
# the real-time clock, candump logging with size rotation, walking back and forth for DURATION_S
# seconds; the log folder's size is sampled every 10 s against the configured disk budget, and at
# the end every kept log file is read back with can-utils' log2asc and python-can's
# CanutilsLogReader (Debian's python3-can).
#
#   clients/can_tools/can_soak.sh [DURATION_S=3600] [BUILD_DIR=build] [OUT_DIR=/tmp/walk_can_soak]
#   environment: MODEL=small, MAX_BYTES=20000000 (per file), KEEP=4 (rotated files kept),
#                WALKING_ONLY=0 (1: --can-log-walking-only)
# Prints the server's loop summary (cycles, overruns, work p50 / p99 / max), the largest log
# folder size seen against the budget (KEEP + 1) x MAX_BYTES, and the read-back frame counts.
# Exit code 0 only when the folder stayed within the budget and every file read back.
set -uo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
DURATION_S=${1:-3600}
BUILD_DIR=${2:-build}
OUT_DIR=${3:-/tmp/walk_can_soak}
MODEL=${MODEL:-small}
MAX_BYTES=${MAX_BYTES:-20000000}
KEEP=${KEEP:-4}
WALKING_ONLY=${WALKING_ONLY:-0}
SERVER="$BUILD_DIR/server/walk-server"
CLI="$BUILD_DIR/clients/walk_cli/walk-cli"
for exe in "$SERVER" "$CLI"; do
  [ -x "$exe" ] || { echo "can_soak: $exe not built (cmake --build $BUILD_DIR --target walk-server walk-cli)" >&2; exit 2; }
done
command -v log2asc >/dev/null || { echo "can_soak: log2asc missing (Debian package can-utils)" >&2; exit 2; }
/usr/bin/python3 -c 'import can' 2>/dev/null || { echo "can_soak: python-can missing (Debian package python3-can)" >&2; exit 2; }

export CYCLONEDDS_URI="file://$PWD/server/config/cyclonedds-loopback.xml"  # loopback only
DOMAIN=$(( (RANDOM % 150) + 50 ))
ROBOT="soak$$"
rm -rf "$OUT_DIR"
mkdir -p "$OUT_DIR"
LOG="$OUT_DIR/bus.log"
BUDGET=$(( (KEEP + 1) * MAX_BYTES ))
extra=()
[ "$WALKING_ONLY" = 1 ] && extra+=(--can-log-walking-only)

"$SERVER" --robot "$ROBOT" --domain "$DOMAIN" --model "$MODEL" --clock realtime --motors can \
  --can-log "$LOG" --can-log-max-bytes "$MAX_BYTES" --can-log-keep "$KEEP" "${extra[@]}" \
  --duration "$DURATION_S" > "$OUT_DIR/server.out" 2>&1 &
server_pid=$!
trap 'kill "$server_pid" 2>/dev/null' EXIT
sleep 5

# Walks: 0.5 m ahead and back to the start, again and again, until the server stops.
(
  while kill -0 "$server_pid" 2>/dev/null; do
    "$CLI" --robot "$ROBOT" --domain "$DOMAIN" --timeout 10 route 0.5,0,0 --watch >> "$OUT_DIR/walks.out" 2>&1
    "$CLI" --robot "$ROBOT" --domain "$DOMAIN" --timeout 10 route 0,0,0 --watch >> "$OUT_DIR/walks.out" 2>&1
  done
) &
walker_pid=$!

max_bytes_seen=0
echo "t_s,log_dir_bytes" > "$OUT_DIR/disk.csv"
t0=$(date +%s)
while kill -0 "$server_pid" 2>/dev/null; do
  b=$(du -sb --exclude=server.out --exclude=walks.out --exclude=disk.csv "$OUT_DIR" | cut -f1)
  echo "$(( $(date +%s) - t0 )),$b" >> "$OUT_DIR/disk.csv"
  [ "$b" -gt "$max_bytes_seen" ] && max_bytes_seen=$b
  sleep 10
done
wait "$server_pid"
server_rc=$?
kill "$walker_pid" 2>/dev/null
wait "$walker_pid" 2>/dev/null
trap - EXIT

echo "can_soak: $(( $(date +%s) - t0 )) s, server exit code $server_rc"
grep "walk-server: .*cycles" "$OUT_DIR/server.out" || tail -5 "$OUT_DIR/server.out"
echo "can_soak: walks completed: $(grep -c -i 'completed' "$OUT_DIR/walks.out" || true)"
echo "can_soak: largest log folder $max_bytes_seen bytes, budget $BUDGET bytes ((KEEP + 1) x MAX_BYTES)"
ok=1
[ "$max_bytes_seen" -le "$BUDGET" ] || { echo "can_soak: over the disk budget" >&2; ok=0; }
buses=$(/usr/bin/python3 - "$LOG" <<'EOF'
import sys
names = set()
with open(sys.argv[1]) as f:
    for line in f:
        parts = line.split()
        if len(parts) >= 2:
            names.add(parts[1])
print(" ".join(sorted(names)))
EOF
)
for f in "$LOG".* "$LOG"; do
  [ -f "$f" ] || continue
  lines=$(wc -l < "$f")
  asc=$(log2asc -I "$f" $buses | grep -c " Rx ")
  py=$(/usr/bin/python3 -c "import sys, can; print(sum(1 for _ in can.CanutilsLogReader(sys.argv[1])))" "$f")
  echo "can_soak: $f: $(stat -c %s "$f") bytes, $lines lines, log2asc $asc frames, CanutilsLogReader $py frames"
  { [ "$asc" -eq "$lines" ] && [ "$py" -eq "$lines" ]; } || { echo "can_soak: $f did not read back whole" >&2; ok=0; }
done
[ "$ok" = 1 ] && echo "can_soak: PASS" || echo "can_soak: FAIL"
[ "$ok" = 1 ]
