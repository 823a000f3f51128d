#!/usr/bin/env bash
# Runs a command against a lockstep walk-server of the small robot:
#   with_server.sh WALK_SERVER [SERVER ARGS...] -- COMMAND [ARGS...]
# The server gets a robot namespace and a DDS domain of this process (walker_<pid>, 1 + pid % 200,
# like the C++ tests) and the command gets `--robot NAME --domain ID` appended (also exported as
# WALK_ROBOT and WALK_DOMAIN). The server is started, waited for (its start-up line), and stopped
# with SIGTERM afterwards; the exit status is the command's. The server's output is printed.
set -uo pipefail
server=$1
shift
server_args=()
while [ $# -gt 0 ] && [ "$1" != "--" ]; do server_args+=("$1"); shift; done
[ "${1:-}" = "--" ] || { echo "with_server.sh: usage: with_server.sh WALK_SERVER [ARGS] -- COMMAND..." >&2; exit 2; }
shift
export WALK_ROBOT="walker_$$" WALK_DOMAIN=$((1 + $$ % 200))
log=$(mktemp)
"$server" --clock lockstep --model small --robot "$WALK_ROBOT" --domain "$WALK_DOMAIN" "${server_args[@]}" >"$log" 2>&1 &
pid=$!
stop_server() {
  kill -TERM "$pid" 2>/dev/null && wait "$pid" 2>/dev/null
  echo "---- walk-server output"
  cat "$log"
  rm -f "$log"
}
trap stop_server EXIT
for _ in $(seq 1 600); do
  grep -q "^walk-server: robot" "$log" && break
  kill -0 "$pid" 2>/dev/null || { echo "with_server.sh: walk-server exited before it started" >&2; exit 1; }
  sleep 0.1
done
grep -q "^walk-server: robot" "$log" || { echo "with_server.sh: walk-server did not start within 60 s" >&2; exit 1; }
head -1 "$log"
"$@" --robot "$WALK_ROBOT" --domain "$WALK_DOMAIN"
