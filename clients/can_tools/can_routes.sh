#!/usr/bin/env bash
# Repeated routes with the `can` motors (docs/CAN.md, "Repeated routes"): walk-server on the chosen
# clock with candump logging, walk-cli routes to x = 0.5 m and back to the start, one after the
# other, until ROUTES routes are walked or the first alarm (a safe stop) or refusal. The walks'
# status lines go to OUT_DIR/walks.out, the CAN traffic to OUT_DIR/bus.log (RPDO1 targets and TPDO1
# encoders of every joint, candump -l format), the server's output to OUT_DIR/server.out.
#
#   clients/can_tools/can_routes.sh [ROUTES=6] [CLOCK=lockstep] [BUILD_DIR=build] [OUT_DIR=/tmp/walk_can_routes] [walk-server options...]
#   e.g. clients/can_tools/can_routes.sh 6 lockstep build /tmp/r1 --can-config my.yaml
# Exit code 0 when every route completed without an alarm.
set -uo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
ROUTES=${1:-6}
CLOCK=${2:-lockstep}
BUILD_DIR=${3:-build}
OUT_DIR=${4:-/tmp/walk_can_routes}
shift $(( $# < 4 ? $# : 4 ))
MODEL=${MODEL:-small}
SERVER="$BUILD_DIR/server/walk-server"
CLI="$BUILD_DIR/clients/walk_cli/walk-cli"
for exe in "$SERVER" "$CLI"; do
  [ -x "$exe" ] || { echo "can_routes: $exe not built (cmake --build $BUILD_DIR --target walk-server walk-cli)" >&2; exit 2; }
done
export CYCLONEDDS_URI="file://$PWD/server/config/cyclonedds-loopback.xml"  # loopback only
DOMAIN=$(( (RANDOM % 150) + 50 ))
ROBOT="routes$$"
rm -rf "$OUT_DIR"
mkdir -p "$OUT_DIR"
"$SERVER" --robot "$ROBOT" --domain "$DOMAIN" --model "$MODEL" --clock "$CLOCK" --motors can \
  --can-log "$OUT_DIR/bus.log" --can-log-max-bytes 50000000 --can-log-keep 10 "$@" > "$OUT_DIR/server.out" 2>&1 &
server_pid=$!
trap 'kill "$server_pid" 2>/dev/null' EXIT
sleep 4
ok=1
for i in $(seq 1 "$ROUTES"); do
  x=0.5
  [ $(( i % 2 )) = 0 ] && x=0
  # The last route's walk-cli held control until the server saw its writers go (the liveliness
  # lease, docs/DDS.md): a refusal "not in control" is sent again, at most 10 times a second apart.
  for try in $(seq 1 10); do
    out=$("$CLI" --robot "$ROBOT" --domain "$DOMAIN" --client-id "router-$$" --timeout 30 route "$x,0,0" --watch 2>&1 | tr '\r' '\n' | grep -v '^t ' | grep -v '^$')
    if ! grep -q 'is not in control' <<< "$out"; then break; fi
    sleep 1
  done
  echo "$out" >> "$OUT_DIR/walks.out"
  if grep -q -E 'ALARM|rejected|failed|fell' "$OUT_DIR/walks.out"; then ok=0; break; fi
done
echo "can_routes: $(grep -c '^completed' "$OUT_DIR/walks.out") of $ROUTES routes completed ($CLOCK clock)"
grep -m1 'ALARM' "$OUT_DIR/walks.out"
[ "$ok" = 1 ]
